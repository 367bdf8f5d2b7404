// A run is fixed by its seed: the same archive for 1 or 2 threads, and a run interrupted and
// resumed from its checkpoint ends with the same archive as an uninterrupted one.
#include "evolver/evolver_run.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "core/archive/archive_file.h"
#include "core/srbd/srbd_config.h"
#include "evolver/make_evaluator.h"
#include "evolver/scalar_evaluator.h"
#include "tests/support/subprocess.h"

namespace evoloco {
namespace {

SrbdSetup short_setup() {
  SrbdSetup s;
  s.robot_file = resolve_project_path("config/robots/anymal.ini").string();
  s.gait = Gait::trot();
  s.mapping = {.residual = 0.5,
               .tangential_ratio = 0.15,
               .attitude_kp = 300,
               .attitude_kd = 50,
               .attitude_vertical = true,
               .yaw_kd = 20,
               .height_kp = 25,
               .height_kd = 10};
  s.rules.steps = 150;  // short episodes keep the test fast
  s.rules.on_fall = ViolationRule::terminate;
  return s;
}

MapElitesSettings small_settings() {
  MapElitesSettings m;
  m.num_cells = 36;
  m.batch = 64;
  return m;
}

archive_t run_to_end(const SrbdWorld& world, int threads, int64_t budget_evals,
                     const std::filesystem::path& checkpoint = {}, bool resume = false,
                     RunCounters* counters = nullptr, const std::string& evaluator = "scalar") {
  MapElites me(small_settings(), world.runner().shape().num_params());
  const auto evp = make_evaluator(evaluator, world, me.settings().num_cells, threads);
  BatchEvaluator& ev = *evp;
  RunOptions o;
  o.seed = 42;
  o.budget_evals = budget_evals;
  o.checkpoint = checkpoint;
  o.resume = resume;
  o.config_text = "test";
  EvolverRun run(me, ev, o);
  const RunCounters c = run.run();
  if (counters) *counters = c;
  ArchiveInfo info;
  info.gait = "trot";
  info.num_inputs = 26;
  info.num_hidden = 5;
  info.num_outputs = 12;
  info.evaluations = c.evaluations;
  info.steps = c.steps;
  return to_archive(me, info, 0, 0);
}

TEST(EvolverRun, SameArchiveForOneOrTwoThreads) {
  const SrbdWorld world(short_setup());
  RunCounters c1, c2;
  const archive_t a1 = run_to_end(world, 1, 640, {}, false, &c1);
  const archive_t a2 = run_to_end(world, 2, 640, {}, false, &c2);
  EXPECT_EQ(c1.evaluations, 640);
  EXPECT_GT(a1.cells.size(), 0u);
  int filled = 0;
  for (const auto& c : a1.cells) filled += c.filled ? 1 : 0;
  EXPECT_GT(filled, 5);
  EXPECT_EQ(a1.archive_id, a2.archive_id);
  EXPECT_EQ(c1.steps, c2.steps);
  EXPECT_EQ(encode_archive(a1), encode_archive(a2));
}

// The batched evaluator (the evolver's default) keeps the run independent of the thread count.
TEST(EvolverRun, SameArchiveForOneOrTwoThreadsBatched) {
  const SrbdWorld world(short_setup());
  RunCounters c1, c2;
  const archive_t a1 = run_to_end(world, 1, 1280, {}, false, &c1, "batched");
  const archive_t a2 = run_to_end(world, 2, 1280, {}, false, &c2, "batched");
  int filled = 0;
  for (const auto& c : a1.cells) filled += c.filled ? 1 : 0;
  EXPECT_GT(filled, 5);
  EXPECT_EQ(c1.steps, c2.steps);
  EXPECT_EQ(encode_archive(a1), encode_archive(a2));
}

// A pause (the kernel probe's slot, --bench-kernel) after every 256th episode: the evaluator is
// idle in it (nothing was queued ahead), the run's result is the one without pauses, and the
// pause's time is counted apart.
TEST(EvolverRun, PausesChangeNoResult) {
  const SrbdWorld world(short_setup());
  RunCounters plain;
  const archive_t a = run_to_end(world, 2, 1280, {}, false, &plain, "batched");

  MapElites me(small_settings(), world.runner().shape().num_params());
  const auto ev = make_evaluator("batched", world, me.settings().num_cells, 2);
  RunOptions o;
  o.seed = 42;
  o.budget_evals = 1280;
  o.config_text = "test";
  EvolverRun run(me, *ev, o);
  const size_t P = static_cast<size_t>(me.num_params());
  const std::vector<float> probe_genomes(4 * P, 0.05f);
  std::vector<Evaluation> probe_before(4), probe_in(4);
  ev->evaluate(probe_genomes, probe_before);
  std::vector<int64_t> at;
  run.set_pause(256, [&] {
    at.push_back(run.counters().evaluations);
    ev->evaluate(probe_genomes, probe_in);  // the evaluator is idle: this is allowed
    EXPECT_EQ(probe_in[3].fitness, probe_before[3].fitness);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  });
  const RunCounters c = run.run();
  // After the batches that reach 256, 512, 768 and 1024 episodes; not after the last one.
  EXPECT_EQ(at, (std::vector<int64_t>{256, 512, 768, 1024}));
  EXPECT_EQ(c.pauses, 4);
  EXPECT_GE(c.paused_s, 0.08);
  EXPECT_EQ(c.session_steps, c.steps);
  EXPECT_GT(c.cpu_s, 0);
  EXPECT_EQ(c.steps, plain.steps);
  ArchiveInfo info;
  info.gait = "trot";
  info.num_inputs = 26;
  info.num_hidden = 5;
  info.num_outputs = 12;
  info.evaluations = c.evaluations;
  info.steps = c.steps;
  EXPECT_EQ(encode_archive(to_archive(me, info, 0, 0)), encode_archive(a));
}

TEST(EvolverRun, ResumeEqualsUninterruptedBatched) {
  const SrbdWorld world(short_setup());
  testing::ScratchDir dir("evolver_resume_batched");
  const auto ckpt = dir.path() / "checkpoint.bin";
  const archive_t whole = run_to_end(world, 2, 1024, {}, false, nullptr, "batched");
  const archive_t half = run_to_end(world, 2, 512, ckpt, true, nullptr, "batched");
  EXPECT_NE(half.archive_id, whole.archive_id);
  const archive_t resumed = run_to_end(world, 1, 1024, ckpt, true, nullptr, "batched");
  EXPECT_EQ(encode_archive(resumed), encode_archive(whole));
}

TEST(EvolverRun, ResumeEqualsUninterrupted) {
  const SrbdWorld world(short_setup());
  testing::ScratchDir dir("evolver_resume");
  const auto ckpt = dir.path() / "checkpoint.bin";
  const archive_t whole = run_to_end(world, 2, 1024);
  RunCounters first, second;
  const archive_t half = run_to_end(world, 2, 512, ckpt, true, &first);
  EXPECT_EQ(first.evaluations, 512);
  ASSERT_TRUE(std::filesystem::exists(ckpt));
  EXPECT_NE(half.archive_id, whole.archive_id);
  const archive_t resumed = run_to_end(world, 1, 1024, ckpt, true, &second);
  EXPECT_EQ(second.evaluations, 1024);
  EXPECT_EQ(second.generation, 16);
  EXPECT_EQ(resumed.archive_id, whole.archive_id);
  EXPECT_EQ(encode_archive(resumed), encode_archive(whole));
}

// Checkpoints of the evolver before the pipeline (format 1) hold no pending candidates: refused
// by name instead of resumed into another archive.
TEST(EvolverRun, RefusesAFormat1CheckpointByName) {
  const SrbdWorld world(short_setup());
  testing::ScratchDir dir("evolver_resume_v1");
  const auto ckpt = dir.path() / "checkpoint.bin";
  {
    std::ofstream out(ckpt);
    out << "EVOLOCO-CHECKPOINT 1\nseed 42\n";
  }
  MapElites me(small_settings(), world.runner().shape().num_params());
  ScalarEvaluator ev(world, 36, 1);
  RunOptions o;
  o.seed = 42;
  o.budget_evals = 128;
  o.checkpoint = ckpt;
  o.resume = true;
  o.config_text = "test";
  try {
    EvolverRun run(me, ev, o);
    FAIL() << "a format-1 checkpoint was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("format 1"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(ckpt.string()), std::string::npos) << e.what();
  }
}

// A checkpoint written mid-run (every batch) resumes to the uninterrupted archive too: the
// pending candidates of the last batch are part of it.
TEST(EvolverRun, ResumeFromAMidRunCheckpointEqualsUninterrupted) {
  const SrbdWorld world(short_setup());
  testing::ScratchDir dir("evolver_resume_mid");
  const auto ckpt = dir.path() / "checkpoint.bin";
  const archive_t whole = run_to_end(world, 2, 1024, {}, false, nullptr, "batched");
  {
    MapElites me(small_settings(), world.runner().shape().num_params());
    const auto ev = make_evaluator("batched", world, me.settings().num_cells, 2);
    RunOptions o;
    o.seed = 42;
    o.budget_evals = 1024;
    o.checkpoint = ckpt;
    o.checkpoint_interval_s = 0;  // after every batch
    o.config_text = "test";
    EvolverRun run(me, *ev, o);
    // Stop after 6 of 16 batches: the last checkpoint is the one after batch 6.
    int batches = 0;
    run.run([&](const RunCounters&, int) { ++batches; }, [&] { return batches >= 6; });
  }
  const archive_t resumed = run_to_end(world, 1, 1024, ckpt, true, nullptr, "batched");
  EXPECT_EQ(encode_archive(resumed), encode_archive(whole));
}

TEST(EvolverRun, RefusesACheckpointOfAnotherSeed) {
  const SrbdWorld world(short_setup());
  testing::ScratchDir dir("evolver_resume_seed");
  const auto ckpt = dir.path() / "checkpoint.bin";
  run_to_end(world, 1, 64, ckpt, true);
  MapElites me(small_settings(), world.runner().shape().num_params());
  ScalarEvaluator ev(world, 36, 1);
  RunOptions o;
  o.seed = 43;
  o.budget_evals = 128;
  o.checkpoint = ckpt;
  o.resume = true;
  o.config_text = "test";
  EXPECT_THROW(EvolverRun(me, ev, o), std::runtime_error);
}

TEST(EvolverRun, ReadsItsCheckpointAndRefusesALyingSize) {
  const SrbdWorld world(short_setup());
  testing::ScratchDir dir("evolver_checkpoint_size");
  const auto ckpt = dir.path() / "checkpoint.bin";
  run_to_end(world, 1, 64, ckpt, true);
  std::ifstream in(ckpt, std::ios::binary);
  const std::string text{std::istreambuf_iterator<char>(in), {}};
  std::istringstream good(text);
  const Checkpoint ck = read_checkpoint(good, "good");
  EXPECT_EQ(ck.counters.evaluations, 64);
  EXPECT_EQ(ck.cells.num_cells, small_settings().num_cells);
  // archive_bytes comes from the file: a huge one used to be allocated before any check
  // (found while writing the fuzz targets); now it is compared with the bytes that follow.
  const auto at = text.find("archive_bytes ");
  ASSERT_NE(at, std::string::npos);
  const std::string lying =
      text.substr(0, at) + "archive_bytes 999999999999" + text.substr(text.find('\n', at));
  std::istringstream bad(lying);
  try {
    read_checkpoint(bad, "lying.bin");
    ADD_FAILURE() << "a checkpoint with a wrong archive_bytes was read";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("archive_bytes 999999999999"), std::string::npos)
        << e.what();
  }
  // A repeated key (so another one is missing) is refused too.
  const auto seed_at = text.find("seed ");
  std::istringstream repeated(text.substr(0, seed_at) + "seed 1\n" + text.substr(seed_at));
  EXPECT_THROW(read_checkpoint(repeated, "repeated.bin"), std::runtime_error);
}

// With the reference as verifier, the batched run's archive holds reference results only:
// every elite re-evaluated by the scalar evaluator gives its stored fitness and cell exactly.
// Without it, float rounding lets some elites keep results the reference does not reproduce.
TEST(EvolverRun, VerifiedBatchedArchiveHoldsReferenceResults) {
  SrbdSetup setup = short_setup();
  setup.rules.steps = 400;  // long enough for float and double to part on some elites
  const SrbdWorld world(setup);
  const auto mismatches = [&](bool verify, int64_t* verified) {
    MapElites me(small_settings(), world.runner().shape().num_params());
    const auto batched = make_evaluator("batched", world, me.settings().num_cells, 2);
    ScalarEvaluator reference(world, me.settings().num_cells, 2);
    RunOptions o;
    o.seed = 7;
    o.budget_evals = 3200;
    EvolverRun run(me, *batched, o);
    if (verify) run.set_verifier(&reference);
    *verified = run.run().verified;
    int differ = 0, filled = 0;
    for (const Elite& e : me.cells()) {
      if (!e.filled) continue;
      ++filled;
      const Evaluation r = reference.evaluate_one(e.params);
      if (!(r.fitness == e.fitness && r.cell == static_cast<int>(&e - me.cells().data()))) ++differ;
    }
    EXPECT_GT(filled, 20);
    return differ;
  };
  int64_t verified = 0, unverified = 0;
  EXPECT_EQ(mismatches(true, &verified), 0);
  EXPECT_GT(verified, 0);
  EXPECT_GT(mismatches(false, &unverified), 0);
  EXPECT_EQ(unverified, 0);
}

}  // namespace
}  // namespace evoloco
