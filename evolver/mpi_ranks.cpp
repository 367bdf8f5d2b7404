#include "evolver/mpi_ranks.h"

#include <mpi.h>

#include <chrono>
#include <cstdlib>
#include <thread>

namespace evoloco {

namespace {
constexpr int kTagGather = 11;
constexpr int kTagBroadcast = 12;

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Short sleep between polls: yields the core to the evaluation threads (a 2-core node runs
// the evaluator's threads next to this one).
void nap() {
  std::this_thread::sleep_for(std::chrono::microseconds(50));
}

std::string timeout_text(double s) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.1f", s);
  return buf;
}
}  // namespace

MpiSession::MpiSession(int* argc, char*** argv) {
  int provided = 0;
  MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
  if (provided < MPI_THREAD_FUNNELED) {
    MPI_Finalize();
    throw std::runtime_error("evolver: this MPI does not provide MPI_THREAD_FUNNELED");
  }
}

MpiSession::~MpiSession() {
  MPI_Finalize();
}

bool MpiSession::launched_by_mpi() {
  return std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMIX_RANK") || std::getenv("PMI_RANK");
}

void MpiSession::abort(int code) {
  MPI_Abort(MPI_COMM_WORLD, code);
  std::_Exit(code);
}

MpiRanks::MpiRanks(double timeout_s) : timeout_s_(timeout_s) {
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  // The others wait twice as long for the root as the root waits for them, so that when a
  // rank fails it is the root that reports it, by number.
  if (rank_ != 0) timeout_s_ *= 2;
}

std::vector<std::vector<char>> MpiRanks::gather(std::vector<char> mine) {
  const auto t0 = Clock::now();
  std::vector<std::vector<char>> all;
  if (rank_ != 0) {
    MPI_Request req;
    MPI_Isend(mine.data(), static_cast<int>(mine.size()), MPI_BYTE, 0, kTagGather, MPI_COMM_WORLD,
              &req);
    int done = 0;
    for (;;) {
      MPI_Test(&req, &done, MPI_STATUS_IGNORE);
      if (done) break;
      if (seconds_since(t0) > timeout_s_) {
        throw RankFailure(0, "rank " + std::to_string(rank_) +
                                 ": rank 0 (the root) took nothing for " +
                                 timeout_text(timeout_s_) + " s: it died or hangs");
      }
      nap();
    }
    stats_.bytes_sent += static_cast<int64_t>(mine.size());
    ++stats_.messages;
    stats_.wait_s += seconds_since(t0);
    return all;
  }
  all.resize(static_cast<size_t>(size_));
  all[0] = std::move(mine);
  std::vector<char> got(static_cast<size_t>(size_), 0);
  int missing = size_ - 1;
  while (missing > 0) {
    bool progress = false;
    for (int r = 1; r < size_; ++r) {
      if (got[static_cast<size_t>(r)]) continue;
      int flag = 0;
      MPI_Status st;
      MPI_Iprobe(r, kTagGather, MPI_COMM_WORLD, &flag, &st);
      if (!flag) continue;
      int n = 0;
      MPI_Get_count(&st, MPI_BYTE, &n);
      auto& buf = all[static_cast<size_t>(r)];
      buf.resize(static_cast<size_t>(n));
      MPI_Recv(buf.data(), n, MPI_BYTE, r, kTagGather, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      stats_.bytes_received += n;
      ++stats_.messages;
      got[static_cast<size_t>(r)] = 1;
      --missing;
      progress = true;
    }
    if (missing == 0) break;
    if (seconds_since(t0) > timeout_s_) {
      for (int r = 1; r < size_; ++r) {
        if (!got[static_cast<size_t>(r)]) {
          throw RankFailure(r, "rank " + std::to_string(r) + " of " + std::to_string(size_) +
                                   " sent nothing for " + timeout_text(timeout_s_) +
                                   " s (--rank-timeout-s): it died or hangs");
        }
      }
    }
    if (!progress) nap();
  }
  stats_.wait_s += seconds_since(t0);
  return all;
}

void MpiRanks::broadcast(std::vector<char>& bytes) {
  const auto t0 = Clock::now();
  if (rank_ == 0) {
    std::vector<MPI_Request> reqs(static_cast<size_t>(size_ - 1));
    for (int r = 1; r < size_; ++r) {
      MPI_Isend(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, r, kTagBroadcast,
                MPI_COMM_WORLD, &reqs[static_cast<size_t>(r - 1)]);
    }
    std::vector<int> done(reqs.size(), 0);
    size_t left = reqs.size();
    while (left > 0) {
      for (size_t k = 0; k < reqs.size(); ++k) {
        if (done[k]) continue;
        MPI_Test(&reqs[k], &done[k], MPI_STATUS_IGNORE);
        if (done[k]) --left;
      }
      if (left == 0) break;
      if (seconds_since(t0) > timeout_s_) {
        for (size_t k = 0; k < reqs.size(); ++k) {
          if (!done[k]) {
            const int r = static_cast<int>(k) + 1;
            throw RankFailure(r, "rank " + std::to_string(r) + " of " + std::to_string(size_) +
                                     " took nothing for " + timeout_text(timeout_s_) +
                                     " s (--rank-timeout-s): it died or hangs");
          }
        }
      }
      nap();
    }
    stats_.bytes_sent += static_cast<int64_t>(bytes.size()) * (size_ - 1);
    stats_.messages += size_ - 1;
    stats_.wait_s += seconds_since(t0);
    return;
  }
  for (;;) {
    int flag = 0;
    MPI_Status st;
    MPI_Iprobe(0, kTagBroadcast, MPI_COMM_WORLD, &flag, &st);
    if (flag) {
      int n = 0;
      MPI_Get_count(&st, MPI_BYTE, &n);
      bytes.resize(static_cast<size_t>(n));
      MPI_Recv(bytes.data(), n, MPI_BYTE, 0, kTagBroadcast, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      stats_.bytes_received += n;
      ++stats_.messages;
      break;
    }
    if (seconds_since(t0) > timeout_s_) {
      throw RankFailure(0, "rank " + std::to_string(rank_) +
                               ": rank 0 (the root) sent nothing for " + timeout_text(timeout_s_) +
                               " s (--rank-timeout-s): it died or hangs");
    }
    nap();
  }
  stats_.wait_s += seconds_since(t0);
}

}  // namespace evoloco
