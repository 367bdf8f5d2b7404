#include "core/config/config.h"

#include <gtest/gtest.h>

#include <fstream>

#include "tests/support/subprocess.h"

namespace evoloco {
namespace {

using evoloco::testing::ScratchDir;

// Builds a Config with a few typical options and parses argv (program name added).
struct Fixture {
  explicit Fixture(std::vector<std::string> args) : cfg("evoloco-test", "a test program") {
    cfg.options().add_options()("control.rate", po::value<double>()->default_value(1000), "Hz")(
        "control.mode", po::value<std::string>()->default_value("real-time"), "mode")(
        "control.ratio", po::value<double>()->default_value(0.5), "ratio")(
        "robot.q", po::value<std::string>()->default_value("0 0.4 -0.8"), "joints")(
        "robot.urdf", po::value<std::string>()->default_value("robot.urdf"), "path")(
        "seed", po::value<int64_t>()->default_value(1), "seed");
    args.insert(args.begin(), "evoloco-test");
    for (auto& a : args) argv.push_back(a.c_str());
    storage = std::move(args);
  }
  bool parse() { return cfg.parse(static_cast<int>(argv.size()), argv.data()); }
  Config cfg;
  std::vector<std::string> storage;
  std::vector<const char*> argv;
};

std::string write(const ScratchDir& dir, const std::string& name, const std::string& text) {
  const auto path = dir.path() / name;
  std::ofstream(path) << text;
  return path.string();
}

std::string error_of(Fixture& f) {
  try {
    f.parse();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Config, DefaultsWithoutAFile) {
  Fixture f({});
  ASSERT_TRUE(f.parse());
  EXPECT_EQ(f.cfg.get<double>("control.rate"), 1000);
  EXPECT_EQ(f.cfg.origin("control.rate"), "default");
}

TEST(Config, FileValuesAndCommandLineWins) {
  ScratchDir dir("config");
  const auto file = write(dir, "a.ini", "# comment\n[control]\nrate = 500\nmode = lockstep\n");
  Fixture f({"--config", file, "--control.rate", "250"});
  ASSERT_TRUE(f.parse());
  EXPECT_EQ(f.cfg.get<double>("control.rate"), 250);
  EXPECT_EQ(f.cfg.origin("control.rate"), "command line");
  EXPECT_EQ(f.cfg.get<std::string>("control.mode"), "lockstep");
  EXPECT_EQ(f.cfg.origin("control.mode"), file + ":4");
}

TEST(Config, UnknownKeyInFileNamesKeyFileAndLine) {
  ScratchDir dir("config");
  const auto file = write(dir, "a.ini", "[control]\nrate = 500\n\nkpp = 3\n");
  Fixture f({"--config", file});
  const std::string e = error_of(f);
  EXPECT_NE(e.find("control.kpp"), std::string::npos) << e;
  EXPECT_NE(e.find(file + ":4"), std::string::npos) << e;
}

TEST(Config, BadValueInFileNamesKeyValueAndFile) {
  ScratchDir dir("config");
  const auto file = write(dir, "a.ini", "[control]\nrate = abc\n");
  Fixture f({"--config", file});
  const std::string e = error_of(f);
  EXPECT_NE(e.find("control.rate"), std::string::npos) << e;
  EXPECT_NE(e.find("abc"), std::string::npos) << e;
  EXPECT_NE(e.find(file + ":2"), std::string::npos) << e;
}

TEST(Config, PlaceholderTokensInAFileAreNamed) {
  // Found by fuzz.config_ini: Boost's own message for this section never finished.
  ScratchDir dir("config");
  const std::string hostile(
      "[%original_token%\x08\x00model\xbc]odel\xbc]\ndt=\x16"
      "00$.21\n",
      44);
  const auto file = write(dir, "a.ini", hostile);
  Fixture f({"--config", file});
  const std::string e = error_of(f);
  EXPECT_NE(e.find("%original_token%\\x08\\x00model"), std::string::npos) << e;
  EXPECT_NE(e.find(file), std::string::npos) << e;
  const auto value = write(dir, "b.ini", "[control]\nrate = %value%\n");
  Fixture g({"--config", value});
  const std::string v = error_of(g);
  EXPECT_NE(v.find("control.rate"), std::string::npos) << v;
  EXPECT_NE(v.find("%value%"), std::string::npos) << v;
  EXPECT_NE(v.find(value + ":2"), std::string::npos) << v;
}

TEST(Config, MissingFileIsNamed) {
  Fixture f({"--config", "/nonexistent/x.ini"});
  const std::string e = error_of(f);
  EXPECT_NE(e.find("/nonexistent/x.ini"), std::string::npos) << e;
}

TEST(Config, AbbreviationsAreNotGuessed) {
  Fixture f({"--control.rat", "5"});
  const std::string e = error_of(f);
  EXPECT_NE(e.find("control.rat"), std::string::npos) << e;
  EXPECT_NE(e.find("command line"), std::string::npos) << e;
}

TEST(Config, BadValueOnTheCommandLine) {
  Fixture f({"--seed", "x1"});
  const std::string e = error_of(f);
  EXPECT_NE(e.find("seed"), std::string::npos) << e;
  EXPECT_NE(e.find("x1"), std::string::npos) << e;
}

TEST(Config, RangeChecksNameKeyValueAndOrigin) {
  ScratchDir dir("config");
  const auto file = write(dir, "a.ini", "[control]\nratio = 1.5\n");
  Fixture f({"--config", file});
  ASSERT_TRUE(f.parse());
  try {
    f.cfg.get_in_range<double>("control.ratio", 0.0, 1.0);
    FAIL();
  } catch (const ConfigError& e) {
    const std::string s = e.what();
    EXPECT_NE(s.find("control.ratio"), std::string::npos) << s;
    EXPECT_NE(s.find("1.5"), std::string::npos) << s;
    EXPECT_NE(s.find(file + ":2"), std::string::npos) << s;
    EXPECT_NE(s.find("[0, 1]"), std::string::npos) << s;
  }
}

TEST(Config, NumberListsAreCheckedForSizeAndContent) {
  Fixture ok({});
  ASSERT_TRUE(ok.parse());
  EXPECT_EQ(ok.cfg.get_numbers("robot.q", 3), (std::vector<double>{0, 0.4, -0.8}));
  EXPECT_THROW(ok.cfg.get_numbers("robot.q", 4), ConfigError);
  Fixture bad({"--robot.q", "0 0.4x -0.8"});
  ASSERT_TRUE(bad.parse());
  try {
    bad.cfg.get_numbers("robot.q");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("0.4x"), std::string::npos) << e.what();
  }
}

TEST(Config, PathsAreRelativeToTheirFile) {
  ScratchDir dir("config");
  const auto file = write(dir, "a.ini", "[robot]\nurdf = sub/r.urdf\n");
  Fixture f({"--config", file});
  ASSERT_TRUE(f.parse());
  EXPECT_EQ(f.cfg.get_path("robot.urdf"), dir.path() / "sub/r.urdf");
}

TEST(Config, HelpReturnsFalse) {
  Fixture f({"--help"});
  ::testing::internal::CaptureStdout();
  EXPECT_FALSE(f.parse());
  const std::string out = ::testing::internal::GetCapturedStdout();
  EXPECT_NE(out.find("control.rate"), std::string::npos);
}

TEST(Config, EffectiveTextRoundTrips) {
  Fixture f({"--control.rate", "333", "--seed", "7"});
  ASSERT_TRUE(f.parse());
  ScratchDir dir("config");
  const auto file = write(dir, "eff.ini", f.cfg.effective_text());
  Fixture g({"--config", file});
  ASSERT_TRUE(g.parse());
  EXPECT_EQ(g.cfg.get<double>("control.rate"), 333);
  EXPECT_EQ(g.cfg.get<int64_t>("seed"), 7);
  EXPECT_EQ(g.cfg.get<std::string>("control.mode"), "real-time");
}

TEST(Config, EffectiveTextKeepsEveryDigitOfADouble) {
  // Archives record the effective text and the controller runs the model it describes: a
  // value printed to 6 digits (0.0123457) would be another model (found by fuzzing).
  Fixture f({"--control.ratio", "0.0123456789", "--control.rate", "0.1"});
  ASSERT_TRUE(f.parse());
  Fixture g({});
  g.cfg.parse_ini_text(f.cfg.effective_text(), "effective text");
  EXPECT_EQ(g.cfg.get<double>("control.ratio"), 0.0123456789);
  EXPECT_EQ(g.cfg.get<double>("control.rate"), 0.1);
  EXPECT_NE(f.cfg.effective_text().find("rate = 0.1\n"), std::string::npos)
      << "shortest form, not 0.10000000000000001: " << f.cfg.effective_text();
}

TEST(Config, IniTextWithOverridesAndUnknownKeys) {
  Fixture f({});
  f.cfg.parse_ini_text("seed = 5\nbudget = 3\n[control]\nrate = 200\nmode = lockstep\n", "archive",
                       {"--control.mode", "real-time"});
  EXPECT_EQ(f.cfg.get<int64_t>("seed"), 5);
  EXPECT_EQ(f.cfg.get<double>("control.rate"), 200);
  EXPECT_EQ(f.cfg.origin("control.rate"), "archive");
  EXPECT_EQ(f.cfg.get<std::string>("control.mode"), "real-time");  // the override wins
  Fixture g({});
  try {
    g.cfg.parse_ini_text("[control]\nrate = fast\n", "archive abc");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("archive abc"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("fast"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace evoloco
