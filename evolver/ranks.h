#pragma once
// The processes (ranks) of one evolution and the two messages they exchange per step. Rank 0,
// the root, owns the archive and writes every output; every rank evaluates a share of each
// batch (evolver/evolver_run.h). LocalRanks is the single process; MpiRanks (evolver/mpi_ranks.h,
// only in builds with MPI) runs the same protocol over Open MPI.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace evoloco {

/// A rank that sent nothing within the timeout (it died or hangs). what() names the rank.
class RankFailure : public std::runtime_error {
 public:
  RankFailure(int rank, const std::string& what) : std::runtime_error(what), rank_(rank) {}
  int rank() const { return rank_; }

 private:
  int rank_;
};

/// What this rank sent and received, and how long it waited inside gather/broadcast.
struct CommStats {
  int64_t bytes_sent = 0;
  int64_t bytes_received = 0;
  int64_t messages = 0;
  double wait_s = 0;  // s inside gather() and broadcast(), waiting included
};

class Ranks {
 public:
  virtual ~Ranks() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  bool is_root() const { return rank() == 0; }

  /// Every rank passes its bytes. The root gets every rank's bytes, by rank (its own first);
  /// the other ranks get an empty vector. Throws RankFailure naming a rank that sent nothing
  /// within the timeout.
  virtual std::vector<std::vector<char>> gather(std::vector<char> mine) = 0;
  /// The root's bytes to every rank: on the root `bytes` is sent, elsewhere it is replaced by
  /// what the root sent. Throws RankFailure (a non-root names rank 0).
  virtual void broadcast(std::vector<char>& bytes) = 0;

  const CommStats& stats() const { return stats_; }

 protected:
  CommStats stats_;
};

/// One process: rank 0 of 1, nothing travels.
class LocalRanks final : public Ranks {
 public:
  int rank() const override { return 0; }
  int size() const override { return 1; }
  std::vector<std::vector<char>> gather(std::vector<char> mine) override {
    std::vector<std::vector<char>> all;
    all.push_back(std::move(mine));
    return all;
  }
  void broadcast(std::vector<char>&) override {}
};

}  // namespace evoloco
