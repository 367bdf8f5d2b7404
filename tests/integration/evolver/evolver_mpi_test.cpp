// evoloco-evolver over Open MPI (inside a private network namespace, loopback only): N ranks
// give the single process's archive_id for the same seed and budget; a rank that dies or hangs
// ends the run within a bounded time with a message naming it and the last checkpoint intact;
// --resume then continues, with another N, to the archive of an uninterrupted run.
#include <gtest/gtest.h>
#include <signal.h>

#include <nlohmann/json.hpp>

#include <cstdlib>
#include <fstream>
#include <optional>
#include <sstream>
#include <thread>

#include "tests/support/subprocess.h"

#ifndef EVOLOCO_MPIRUN
#error "EVOLOCO_MPIRUN (path of mpirun) must be defined"
#endif

namespace evoloco {
namespace {

using testing::bin_path;
using testing::read_text;
using testing::ScratchDir;
using testing::source_path;
using testing::Subprocess;

// Open MPI refuses to run as root without these; CI containers run as root. Set here, for the
// test's own mpirun, not in the user's command.
void allow_root() {
  setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
  setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
}

std::vector<std::string> evolver_args(const std::filesystem::path& out, int64_t evals,
                                      const std::vector<std::string>& extra = {}) {
  std::vector<std::string> a = {bin_path("evoloco-evolver").string(),
                                "--config",
                                source_path("config/evolver/trot.ini").string(),
                                "--seed",
                                "7",
                                "--budget-s",
                                "0",
                                "--budget-evals",
                                std::to_string(evals),
                                "--threads",
                                "1",
                                "--episode.steps",
                                "200",
                                "--map_elites.cells",
                                "36",
                                "--map_elites.batch",
                                "64",
                                "--out",
                                out.string(),
                                "--quiet",
                                "--no-lcm"};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

std::vector<std::string> mpirun(int n, std::vector<std::string> args) {
  std::vector<std::string> a = {EVOLOCO_MPIRUN, "--oversubscribe", "--bind-to", "none",
                                "-np",          std::to_string(n)};
  a.insert(a.end(), args.begin(), args.end());
  return a;
}

nlohmann::json summary(const std::filesystem::path& out) {
  std::ifstream in(out / "summary.json");
  return nlohmann::json::parse(in);
}

// The checkpoint header's "evaluations" line.
int64_t checkpoint_evaluations(const std::filesystem::path& ckpt) {
  std::ifstream in(ckpt);
  std::string key;
  int64_t v = -1;
  while (in >> key) {
    if (key == "evaluations") {
      in >> v;
      return v;
    }
  }
  return v;
}

// The pid of MPI rank `rank` among the children of mpirun.
pid_t rank_pid(pid_t mpirun_pid, int rank) {
  for (const auto& d : std::filesystem::directory_iterator("/proc")) {
    const std::string name = d.path().filename();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream stat(d.path() / "stat");
    std::string line;
    std::getline(stat, line);
    const auto close = line.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream rest(line.substr(close + 2));
    char state;
    pid_t ppid = 0;
    rest >> state >> ppid;
    if (ppid != mpirun_pid) continue;
    std::ifstream env(d.path() / "environ", std::ios::binary);
    const std::string all((std::istreambuf_iterator<char>(env)), std::istreambuf_iterator<char>());
    if (all.find(std::string("OMPI_COMM_WORLD_RANK=") + std::to_string(rank) + '\0') !=
        std::string::npos) {
      return static_cast<pid_t>(std::stoi(name));
    }
  }
  return -1;
}

TEST(EvolverMpi, AnyNumberOfRanksGivesTheSingleProcessArchive) {
  allow_root();
  ScratchDir dir("evolver_mpi_same");
  constexpr int64_t kEvals = 1280;  // 20 batches of 64
  Subprocess one(evolver_args(dir.path() / "one", kEvals), dir.path() / "one.txt");
  ASSERT_EQ(one.wait_for(std::chrono::seconds(60)), 0) << read_text(dir.path() / "one.txt");
  const auto s1 = summary(dir.path() / "one");
  EXPECT_EQ(s1["ranks"], 1);
  EXPECT_GT(s1["verified"].get<int64_t>(), 0);  // the verifier took part
  for (int n : {2, 3}) {
    const auto out = dir.path() / ("np" + std::to_string(n));
    const auto log = dir.path() / ("np" + std::to_string(n) + ".txt");
    Subprocess p(mpirun(n, evolver_args(out, kEvals)), log);
    ASSERT_EQ(p.wait_for(std::chrono::seconds(120)), 0) << read_text(log);
    const auto s = summary(out);
    EXPECT_EQ(s["archive_id"], s1["archive_id"]) << "np " << n;
    EXPECT_EQ(s["ranks"], n);
    EXPECT_EQ(s["evaluations"], kEvals);
    EXPECT_EQ(s["steps"], s1["steps"]);
    EXPECT_EQ(s["verified"], s1["verified"]);
    ASSERT_EQ(s["rank_evaluations"].size(), static_cast<size_t>(n));
    int64_t sum = 0;
    for (const auto& e : s["rank_evaluations"]) {
      EXPECT_GT(e.get<int64_t>(), 0);
      sum += e.get<int64_t>();
    }
    EXPECT_EQ(sum, kEvals);
    EXPECT_GT(s["session"]["bytes_per_batch"].get<double>(), 0);
    EXPECT_EQ(read_text(out / "cells.csv"), read_text(dir.path() / "one" / "cells.csv"));
    // Only the root writes: the output folder holds exactly the root's files.
    int files = 0;
    for ([[maybe_unused]] const auto& f : std::filesystem::directory_iterator(out)) ++files;
    EXPECT_EQ(files, 5) << "archive.lcmbin, cells.csv, progress.csv, summary.json, checkpoint.bin";
  }
}

// Starts a long 3-rank run that checkpoints after every batch, waits for a few checkpoints, and
// applies `fault` (a signal) to rank `victim`. Returns the log and the run's exit status.
struct FaultResult {
  std::optional<int> status;
  std::string log;
  int64_t checkpoint_evaluations = -1;
  double seconds_to_end = 0;
};

FaultResult run_with_fault(const std::filesystem::path& dir, int victim, int sig) {
  const auto out = dir / "faulty";
  const auto log = dir / "faulty.txt";
  Subprocess p(mpirun(3, evolver_args(out, int64_t{1} << 40,
                                      {"--checkpoint-interval-s", "0", "--rank-timeout-s", "3"})),
               log);
  FaultResult r;
  const auto ckpt = out / "checkpoint.bin";
  EXPECT_TRUE(testing::eventually([&] { return checkpoint_evaluations(ckpt) >= 64 * 5; },
                                  std::chrono::seconds(60)))
      << read_text(log);
  const pid_t pid = rank_pid(p.pid(), victim);
  EXPECT_GT(pid, 0) << "rank " << victim << " not found among mpirun's children";
  if (pid > 0) ::kill(pid, sig);
  const auto t0 = std::chrono::steady_clock::now();
  r.status = p.wait_for(std::chrono::seconds(60));
  r.seconds_to_end = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (pid > 0 && sig == SIGSTOP) ::kill(pid, SIGKILL);  // never leave a stopped process behind
  r.log = read_text(log);
  r.checkpoint_evaluations = checkpoint_evaluations(ckpt);
  return r;
}

// After a fault: --resume from the checkpoint with `n` ranks (0: one process, no mpirun) to
// `budget` ends with the archive of an uninterrupted single-process run to the same budget.
void expect_resume_matches(const std::filesystem::path& dir, int n, int64_t budget) {
  const auto ref = dir / "reference";
  Subprocess whole(evolver_args(ref, budget), dir / "reference.txt");
  ASSERT_EQ(whole.wait_for(std::chrono::seconds(120)), 0) << read_text(dir / "reference.txt");
  auto args = evolver_args(dir / "faulty", budget, {"--resume"});
  Subprocess resumed(n > 0 ? mpirun(n, args) : args, dir / "resumed.txt");
  ASSERT_EQ(resumed.wait_for(std::chrono::seconds(120)), 0) << read_text(dir / "resumed.txt");
  EXPECT_NE(read_text(dir / "resumed.txt").find("resumed"), std::string::npos);
  const auto a = summary(dir / "faulty");
  const auto b = summary(ref);
  EXPECT_TRUE(a["resumed"].get<bool>());
  EXPECT_EQ(a["evaluations"], b["evaluations"]);
  EXPECT_EQ(a["archive_id"], b["archive_id"]);
  EXPECT_EQ(read_text(dir / "faulty" / "cells.csv"), read_text(ref / "cells.csv"));
}

TEST(EvolverMpi, DeadRankEndsTheRunAndResumeWithTwoRanksContinues) {
  allow_root();
  ScratchDir dir("evolver_mpi_dead");
  const FaultResult r = run_with_fault(dir.path(), 2, SIGKILL);
  ASSERT_TRUE(r.status.has_value()) << "the run did not end within 60 s of the fault\n" << r.log;
  EXPECT_NE(*r.status, 0);
  EXPECT_NE(r.log.find("rank 2"), std::string::npos) << r.log;
  ASSERT_GE(r.checkpoint_evaluations, 64 * 5) << "the last checkpoint is unreadable";
  expect_resume_matches(dir.path(), 2, r.checkpoint_evaluations + 640);
}

TEST(EvolverMpi, HungRankEndsTheRunAndResumeInOneProcessContinues) {
  allow_root();
  ScratchDir dir("evolver_mpi_hung");
  const FaultResult r = run_with_fault(dir.path(), 1, SIGSTOP);
  ASSERT_TRUE(r.status.has_value()) << "the run did not end within 60 s of the fault\n" << r.log;
  EXPECT_NE(*r.status, 0);
  // The root names it: "rank 1 of 3 sent nothing" (or "took nothing", when the root was
  // sending) "for 3.0 s (--rank-timeout-s): it died or hangs".
  EXPECT_NE(r.log.find("rank 1 of 3"), std::string::npos) << r.log;
  EXPECT_NE(r.log.find("it died or hangs"), std::string::npos) << r.log;
  ASSERT_GE(r.checkpoint_evaluations, 64 * 5) << "the last checkpoint is unreadable";
  expect_resume_matches(dir.path(), 0, r.checkpoint_evaluations + 640);
}

}  // namespace
}  // namespace evoloco
