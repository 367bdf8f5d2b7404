#include "viewer/page_builder.h"

#include <gtest/gtest.h>

#include "viewer/page_assets.h"

namespace evoloco {
namespace {

TEST(PageBuilder, InlinesThreeJsTheScriptAndTheConfig) {
  const nlohmann::json config{{"mode", "replay"}, {"title", "a <b> & \"c\""}, {"frames", {1, 2}}};
  const std::string page = build_page(config);
  ASSERT_GT(viewer_asset_three_js().size(), 100'000u);  // the pinned three.module.min.js
  EXPECT_NE(page.find(viewer_asset_three_js()), std::string::npos);
  EXPECT_NE(page.find(viewer_asset_viewer_js()), std::string::npos);
  EXPECT_NE(page.find("<title>a &lt;b&gt; &amp; &quot;c&quot;</title>"), std::string::npos);
  EXPECT_EQ(page.find("{{"), std::string::npos) << "a placeholder is left";
  // Nothing is fetched: no http(s) URL in a src or href of the page.
  EXPECT_EQ(page.find("src=\"http"), std::string::npos);
  EXPECT_EQ(page.find("href=\"http"), std::string::npos);
}

TEST(PageBuilder, ConfigTextCannotEndItsScriptElement) {
  const nlohmann::json config{{"mode", "live"},
                              {"fault_text", "</script><script>alert(1)</script><!--"}};
  const std::string text = script_safe_json(config);
  EXPECT_EQ(text.find('<'), std::string::npos);
  EXPECT_EQ(nlohmann::json::parse(text), config);
  const std::string page = build_page(config);
  // Only the page's own three script elements end there: the config ends none.
  size_t ends = 0;
  for (size_t at = page.find("</script>"); at != std::string::npos;
       at = page.find("</script>", at + 1)) {
    ++ends;
  }
  EXPECT_EQ(ends, 3u);
}

TEST(PageBuilder, InvalidUtf8InLoggedTextIsReplacedNotThrown) {
  const nlohmann::json config{{"mode", "replay"}, {"text", std::string("bad \xff byte")}};
  EXPECT_NO_THROW(build_page(config));
}

}  // namespace
}  // namespace evoloco
