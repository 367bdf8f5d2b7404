// evoloco-evolver's `evaluator` key: the batched default writes an archive whose elites the
// controller's double run_episode replays within float tolerance; the scalar reference stays
// selectable; an unknown evaluator is an error naming the key.
#include <gtest/gtest.h>

#include <cmath>

#include "core/archive/archive_file.h"
#include "core/srbd/srbd_config.h"
#include "tests/support/subprocess.h"

namespace evoloco {
namespace {

using testing::bin_path;
using testing::read_text;
using testing::ScratchDir;
using testing::source_path;
using testing::Subprocess;

std::vector<std::string> args(const std::filesystem::path& out, int evals = 5120) {
  return {bin_path("evoloco-evolver").string(),
          "--config",
          source_path("config/evolver/trot.ini").string(),
          "--budget-s",
          "0",
          "--budget-evals",
          std::to_string(evals),
          "--episode.steps",
          "200",
          "--map_elites.cells",
          "36",
          "--out",
          out.string(),
          "--quiet",
          "--no-lcm"};
}

TEST(EvolverEvaluatorOption, BatchedDefaultReplaysWithinTolerance) {
  ScratchDir dir("evolver_batched_default");
  Subprocess p(args(dir.path() / "out"), dir.path() / "log.txt");
  ASSERT_EQ(p.wait_for(std::chrono::seconds(60)), 0) << read_text(dir.path() / "log.txt");
  EXPECT_NE(read_text(dir.path() / "log.txt").find("batched evaluator"), std::string::npos);
  const archive_t a = load_archive(dir.path() / "out" / "archive.lcmbin");
  const SrbdWorld world(srbd_setup_from_text(a.config_text));
  int replayed = 0, close = 0;
  for (const auto& c : a.cells) {
    if (!c.filled) continue;
    const EpisodeResult r = run_episode(world.runner(), c.params, world.setup().rules,
                                        world.setup().weights, a.num_cells);
    ++replayed;
    // 200-step episodes: float rounding stays far below a millimetre (docs/evolver.md).
    close += r.valid && std::hypot(r.final_x - c.final_x, r.final_y - c.final_y) < 1e-3 &&
                     std::abs(r.fitness - c.fitness) < 1e-3
                 ? 1
                 : 0;
  }
  EXPECT_GT(replayed, 20);
  EXPECT_GE(close, replayed - replayed / 20) << close << " of " << replayed;
}

TEST(EvolverEvaluatorOption, ScalarIsSelectableAndUnknownIsNamed) {
  ScratchDir dir("evolver_scalar_option");
  auto a = args(dir.path() / "s", 512);
  a.insert(a.end(), {"--evaluator", "scalar"});
  Subprocess s(a, dir.path() / "s.txt");
  ASSERT_EQ(s.wait_for(std::chrono::seconds(60)), 0) << read_text(dir.path() / "s.txt");
  EXPECT_NE(read_text(dir.path() / "s.txt").find("scalar evaluator"), std::string::npos);
  auto b = args(dir.path() / "x");
  b.insert(b.end(), {"--evaluator", "fast"});
  Subprocess bad(b, dir.path() / "x.txt");
  EXPECT_EQ(bad.wait_for(std::chrono::seconds(30)), 2);
  const std::string log = read_text(dir.path() / "x.txt");
  EXPECT_NE(log.find("evaluator"), std::string::npos) << log;
  EXPECT_NE(log.find("fast"), std::string::npos) << log;
}

}  // namespace
}  // namespace evoloco
