// evoloco-evolver --bench-kernel N: the kernel timed in the evolver's own process before, during
// (the run paused) and after the run; the archive is the one of a run without it, and
// summary.json holds the samples, the kernel's rate and the evolver's share of it. Bad values
// are errors naming the option.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "core/archive/archive_file.h"
#include "tests/support/subprocess.h"

namespace evoloco {
namespace {

using testing::bin_path;
using testing::read_text;
using testing::ScratchDir;
using testing::source_path;
using testing::Subprocess;

std::vector<std::string> args(const std::filesystem::path& out) {
  return {bin_path("evoloco-evolver").string(),
          "--config",
          source_path("config/evolver/trot.ini").string(),
          "--budget-s",
          "0",
          "--budget-evals",
          "3072",
          "--episode.steps",
          "200",
          "--out",
          out.string(),
          "--quiet",
          "--no-lcm"};
}

int run(std::vector<std::string> a, const std::filesystem::path& log) {
  Subprocess p(a, log);
  return p.wait_for(std::chrono::seconds(120)).value_or(-1);  // -1: still running
}

TEST(EvolverBenchKernel, SamplesTheKernelAndChangesNoResult) {
  ScratchDir dir("evolver_bench_kernel");
  ASSERT_EQ(run(args(dir.path() / "plain"), dir.path() / "plain.txt"), 0)
      << read_text(dir.path() / "plain.txt");
  auto a = args(dir.path() / "probed");
  for (const char* extra : {"--bench-kernel", "4", "--bench-kernel-genomes", "512"}) {
    a.push_back(extra);
  }
  ASSERT_EQ(run(a, dir.path() / "probed.txt"), 0) << read_text(dir.path() / "probed.txt");
  EXPECT_EQ(load_archive(dir.path() / "probed" / "archive.lcmbin").archive_id,
            load_archive(dir.path() / "plain" / "archive.lcmbin").archive_id);
  const auto s = nlohmann::json::parse(read_text(dir.path() / "probed" / "summary.json"));
  const auto& k = s.at("kernel");
  EXPECT_EQ(k.at("samples"), 4);  // before, after 1024 and 2048 episodes, after
  EXPECT_EQ(k.at("genomes"), 512);
  EXPECT_EQ(s.at("session").at("pauses"), 2);
  ASSERT_EQ(k.at("series").size(), 4u);
  EXPECT_EQ(k.at("series")[0][0], 0);
  EXPECT_EQ(k.at("series")[1][0], 1024);
  EXPECT_EQ(k.at("series")[3][0], 3072);
  EXPECT_GT(s.at("kernel_steps_per_s").get<double>(), 0);
  EXPECT_GT(s.at("session").at("steps_per_cpu_s").get<double>(), 0);
  EXPECT_DOUBLE_EQ(s.at("kernel_share").get<double>(),
                   s.at("steps_per_s").get<double>() / k.at("steps_per_s").get<double>());
  EXPECT_FALSE(
      nlohmann::json::parse(read_text(dir.path() / "plain" / "summary.json")).contains("kernel"));
}

TEST(EvolverBenchKernel, NamesBadValues) {
  ScratchDir dir("evolver_bench_kernel_bad");
  auto one = args(dir.path() / "one");
  one.insert(one.end(), {"--bench-kernel", "1"});
  EXPECT_NE(run(one, dir.path() / "one.txt"), 0);
  EXPECT_NE(read_text(dir.path() / "one.txt").find("bench-kernel"), std::string::npos);
  auto scalar = args(dir.path() / "scalar");
  scalar.insert(scalar.end(), {"--bench-kernel", "3", "--evaluator", "scalar"});
  EXPECT_NE(run(scalar, dir.path() / "scalar.txt"), 0);
  EXPECT_NE(read_text(dir.path() / "scalar.txt").find("needs --evaluator batched"),
            std::string::npos);
}

}  // namespace
}  // namespace evoloco
