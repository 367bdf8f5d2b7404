#include "core/config/option_error_text.h"

#include <gtest/gtest.h>

#include <boost/program_options.hpp>
#include <functional>
#include <sstream>
#include <vector>

namespace evoloco {
namespace {
namespace po = boost::program_options;

// The error Boost throws when parsing `ini` against one double option "control.rate".
template <typename Parse>
std::string text_of_first_error(Parse parse, std::string* boost_what = nullptr) {
  try {
    parse();
  } catch (const po::error& e) {
    if (boost_what) *boost_what = e.what();
    return option_error_text(e);
  }
  return "";
}

po::options_description rate_option() {
  po::options_description desc;
  desc.add_options()("control.rate", po::value<double>()->required(), "Hz");
  return desc;
}

void parse_ini(const std::string& ini) {
  std::istringstream in(ini);
  po::variables_map vm;
  po::store(po::parse_config_file(in, rate_option(), false), vm);
  po::notify(vm);
}

void parse_args(std::vector<const char*> argv) {
  argv.insert(argv.begin(), "prog");
  po::variables_map vm;
  po::store(po::parse_command_line(static_cast<int>(argv.size()), argv.data(), rate_option()), vm);
  po::notify(vm);
}

TEST(OptionErrorText, MatchesBoostOnOrdinaryErrors) {
  int n = 0;
  for (const auto& parse : std::vector<std::function<void()>>{
           [] { parse_ini("[control]\nrat = 3\n"); },             // unknown option
           [] { parse_ini("[control]\nrate = fast\n"); },         // invalid value
           [] { parse_ini("[control]\n"); },                      // required, missing
           [] { parse_ini("[control]\nrate = 1\nrate = 2\n"); },  // given twice
           [] { parse_ini("[control]\nrate\n"); },                // syntax
           [] {
             parse_args({"--control.rate", "x"});
           },  // command line value
           [] {
             parse_args({"--control.speed", "1"});
           },                                          // command line unknown
           [] { parse_args({"--control.rate"}); }}) {  // argument missing
    std::string boost_text;
    const std::string ours = text_of_first_error(parse, &boost_text);
    EXPECT_FALSE(ours.empty()) << "case " << n;
    EXPECT_EQ(ours, boost_text) << "case " << n;
    ++n;
  }
}

TEST(OptionErrorText, TokensHoldingTheirOwnPlaceholderEnd) {
  // Boost's what() never returns on these (it replaces "%original_token%" by itself forever).
  const std::string section = text_of_first_error([] { parse_ini("[%original_token%]\nx=1\n"); });
  EXPECT_NE(section.find("%original_token%.x"), std::string::npos) << section;
  const std::string value = text_of_first_error([] { parse_ini("[control]\nrate = %value%\n"); });
  EXPECT_NE(value.find("'%value%'"), std::string::npos) << value;
  EXPECT_NE(value.find("control.rate"), std::string::npos) << value;
  const std::string arg = text_of_first_error([] {
    parse_args({"--control.rate", "%canonical_option%"});
  });
  EXPECT_NE(arg.find("'%canonical_option%'"), std::string::npos) << arg;
  EXPECT_NE(arg.find("--control.rate"), std::string::npos) << arg;
}

TEST(OptionErrorText, ControlCharactersAreShownEscaped) {
  const std::string text = text_of_first_error([] { parse_ini("[control]\nra\x1b[2Jte = 1\n"); });
  EXPECT_EQ(text.find('\x1b'), std::string::npos) << text;
  EXPECT_NE(text.find("ra\\x1b[2Jte"), std::string::npos) << text;
}

}  // namespace
}  // namespace evoloco
