// The evoloco-evolver process end to end over udpm LCM (inside a private network namespace):
// it publishes EVOLOCO_PROGRESS and EVOLOCO_ARCHIVE, the last archive on the bus is byte for
// byte archive.lcmbin, the output folder is complete, --resume continues to the same archive
// as an uninterrupted run, and bad options are named.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <evoloco/archive_t.hpp>
#include <evoloco/evolver_progress_t.hpp>

#include <fstream>
#include <iterator>
#include <mutex>
#include <sstream>

#include "core/archive/archive_file.h"
#include "core/srbd/srbd_config.h"
#include "core/transport/lcm_bus.h"
#include "tests/support/subprocess.h"

namespace evoloco {
namespace {

using testing::bin_path;
using testing::ScratchDir;
using testing::source_path;
using testing::Subprocess;

std::vector<std::string> evolver_args(const std::filesystem::path& out, int64_t evals,
                                      int threads = 2) {
  return {bin_path("evoloco-evolver").string(),
          "--config",
          source_path("config/evolver/trot.ini").string(),
          "--budget-s",
          "0",
          "--budget-evals",
          std::to_string(evals),
          "--threads",
          std::to_string(threads),
          "--episode.steps",
          "200",
          "--map_elites.cells",
          "36",
          "--out",
          out.string(),
          "--quiet",
          // The reference evaluator: its archive replays bit for bit in run_episode (the
          // batched default agrees within float tolerance: tests/unit/evolver).
          "--evaluator",
          "scalar"};
}

std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(EvolverProcess, PublishesAndWritesTheSameArchive) {
  ASSERT_TRUE(testing::udpm_available()) << "run inside scripts/netns-run";
  ScratchDir dir("evolver_process");
  LcmBus bus({});
  std::mutex m;
  int progress = 0;
  std::string last_archive_bytes;
  int64_t last_evaluations = -1;
  auto s1 = bus.subscribe<evolver_progress_t>("EVOLOCO_PROGRESS",
                                              [&](const evolver_progress_t& p, int64_t) {
                                                std::lock_guard l(m);
                                                ++progress;
                                                last_evaluations = p.evaluations;
                                              });
  auto s2 = bus.subscribe_raw("EVOLOCO_ARCHIVE", [&](const lcm::ReceiveBuffer& rb) {
    std::lock_guard l(m);
    last_archive_bytes.assign(static_cast<const char*>(rb.data), rb.data_size);
  });
  Subprocess evolver(evolver_args(dir.path() / "run", 20480), dir.path() / "log.txt");
  std::optional<int> rc;
  ASSERT_TRUE(testing::eventually(
      [&] {
        bus.handle_timeout_ms(5);
        rc = evolver.wait_for(std::chrono::milliseconds(0));
        return rc.has_value();
      },
      std::chrono::seconds(100)))
      << read_file(dir.path() / "log.txt");
  for (int i = 0; i < 50; ++i) bus.handle_timeout_ms(10);  // drain
  EXPECT_EQ(*rc, 0) << read_file(dir.path() / "log.txt");
  const auto out = dir.path() / "run";
  for (const char* f :
       {"archive.lcmbin", "cells.csv", "progress.csv", "summary.json", "checkpoint.bin"}) {
    EXPECT_TRUE(std::filesystem::exists(out / f)) << f;
  }
  std::lock_guard l(m);
  EXPECT_GE(progress, 1);
  EXPECT_EQ(last_evaluations, 20480);
  ASSERT_FALSE(last_archive_bytes.empty());
  EXPECT_EQ(last_archive_bytes, read_file(out / "archive.lcmbin"));
  const archive_t a = load_archive(out / "archive.lcmbin");
  EXPECT_EQ(a.num_cells, 36);
  EXPECT_EQ(a.gait, "trot");
  EXPECT_EQ(a.evaluations, 20480);
  EXPECT_NE(a.config_text.find("[policy]"), std::string::npos);
  // The controller's path: the model from the archive's text replays every elite exactly.
  const SrbdWorld world(srbd_setup_from_text(a.config_text));
  int replayed = 0;
  for (const auto& c : a.cells) {
    if (!c.filled) continue;
    const EpisodeResult r = run_episode(world.runner(), c.params, world.setup().rules,
                                        world.setup().weights, a.num_cells);
    EXPECT_EQ(r.final_x, c.final_x);
    EXPECT_EQ(r.final_y, c.final_y);
    EXPECT_EQ(r.fitness, c.fitness);
    ++replayed;
  }
  EXPECT_GT(replayed, 10);
  const auto summary = nlohmann::json::parse(read_file(out / "summary.json"));
  EXPECT_EQ(summary.at("gait"), a.gait);
  EXPECT_EQ(summary.at("archive_id"), a.archive_id);
  EXPECT_EQ(summary.at("coverage").get<int>(), replayed);
  EXPECT_EQ(summary.at("num_cells").get<int>(), a.num_cells);
  EXPECT_EQ(summary.at("evaluations").get<int64_t>(), a.evaluations);
  EXPECT_EQ(summary.at("steps").get<int64_t>(), a.steps);
  for (const char* key : {"seed", "threads", "wall_s", "steps_per_s", "qd_score", "best_distance",
                          "median_distance"}) {
    EXPECT_TRUE(summary.at(key).is_number()) << key;
  }
}

TEST(EvolverProcess, ResumedRunEndsWithTheSameArchive) {
  ScratchDir dir("evolver_resume_process");
  auto args = evolver_args(dir.path() / "whole", 2048, 2);
  args.push_back("--no-lcm");
  Subprocess whole(args, dir.path() / "whole.txt");
  ASSERT_EQ(whole.wait_for(std::chrono::seconds(60)), 0);
  auto first = evolver_args(dir.path() / "parts", 1024, 1);
  first.push_back("--no-lcm");
  Subprocess a(first, dir.path() / "a.txt");
  ASSERT_EQ(a.wait_for(std::chrono::seconds(60)), 0);
  auto second = evolver_args(dir.path() / "parts", 2048, 2);
  second.push_back("--no-lcm");
  second.push_back("--resume");
  Subprocess b(second, dir.path() / "b.txt");
  ASSERT_EQ(b.wait_for(std::chrono::seconds(60)), 0) << read_file(dir.path() / "b.txt");
  EXPECT_NE(read_file(dir.path() / "b.txt").find("resumed"), std::string::npos);
  // The ids differ (config_text records --threads and the budget); the cells do not.
  const archive_t parts = load_archive(dir.path() / "parts" / "archive.lcmbin");
  const archive_t whole_archive = load_archive(dir.path() / "whole" / "archive.lcmbin");
  ASSERT_EQ(parts.num_cells, whole_archive.num_cells);
  for (int i = 0; i < parts.num_cells; ++i) {
    EXPECT_EQ(parts.cells[i].filled, whole_archive.cells[i].filled) << i;
    EXPECT_EQ(parts.cells[i].params, whole_archive.cells[i].params) << i;
    EXPECT_EQ(parts.cells[i].fitness, whole_archive.cells[i].fitness) << i;
  }
  EXPECT_EQ(parts.evaluations, whole_archive.evaluations);
  EXPECT_EQ(parts.steps, whole_archive.steps);
  EXPECT_EQ(read_file(dir.path() / "parts" / "cells.csv"),
            read_file(dir.path() / "whole" / "cells.csv"));
}

TEST(EvolverProcess, NamesBadOptions) {
  ScratchDir dir("evolver_bad");
  auto args = evolver_args(dir.path() / "x", 256);
  args.push_back("--model.mu");
  args.push_back("-1");
  Subprocess p(args, dir.path() / "log.txt");
  EXPECT_EQ(p.wait_for(std::chrono::seconds(30)), 2);
  EXPECT_NE(read_file(dir.path() / "log.txt").find("model.mu"), std::string::npos);
}

}  // namespace
}  // namespace evoloco
