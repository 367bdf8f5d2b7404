// The evolver process's options and the two filtered views of its configuration: what a resume
// must match (search_config_text) and what the archive records (archive_config_text).
#include "evolver/run_config.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace evoloco {
namespace {

constexpr const char* kEffective =
    "budget-s = 60\n"
    "evaluator = batched\n"
    "out = out/evolver\n"
    "seed = 3\n"
    "threads = 2\n"
    "[episode]\n"
    "steps = 200\n"
    "[lcm]\n"
    "url = memq://\n"
    "[map_elites]\n"
    "cells = 36\n"
    "[progress]\n"
    "rate = 4\n";

TEST(RunConfig, SearchTextDropsTopLevelKeysLcmAndProgress) {
  EXPECT_EQ(search_config_text(kEffective), "[episode]\nsteps = 200\n[map_elites]\ncells = 36\n");
}

TEST(RunConfig, ArchiveTextKeepsTheSeedAndBudgetButNotThePlumbing) {
  EXPECT_EQ(archive_config_text(kEffective),
            "budget-s = 60\nevaluator = batched\nseed = 3\n[episode]\nsteps = 200\n"
            "[map_elites]\ncells = 36\n");
}

void parse(Config& cfg, std::vector<std::string> args) {
  args.insert(args.begin(), "test");
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  add_evolver_run_options(cfg.options());
  cfg.parse(static_cast<int>(argv.size()), argv.data());
}

TEST(RunConfig, RunOptionsAreRead) {
  Config cfg("test", "evolver options");
  parse(cfg, {"--seed=9", "--budget-s=0", "--budget-evals=5000", "--resume"});
  const RunOptions ro = evolver_run_options(cfg, "out/x");
  EXPECT_EQ(ro.seed, 9u);
  EXPECT_EQ(ro.budget_s, 0.0);
  EXPECT_EQ(ro.budget_evals, 5000);
  EXPECT_TRUE(ro.resume);
  EXPECT_EQ(ro.checkpoint, std::filesystem::path("out/x") / "checkpoint.bin");
  EXPECT_EQ(ro.config_text, search_config_text(cfg.effective_text()));
}

TEST(RunConfig, ARunWithoutABudgetIsRefused) {
  Config cfg("test", "evolver options");
  parse(cfg, {"--budget-s=0", "--budget-evals=0"});
  try {
    evolver_run_options(cfg, "out/x");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("give the run a budget"), std::string::npos);
  }
}

}  // namespace
}  // namespace evoloco
