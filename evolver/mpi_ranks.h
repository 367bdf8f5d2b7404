#pragma once
// Ranks over MPI (Open MPI): `mpirun -np N build/bin/evoloco-evolver ...` (docs/cluster.md).
// Every wait has a deadline: a rank that died or hangs is reported by number (RankFailure)
// instead of blocking the run forever. Waiting polls with short sleeps, so a waiting rank does
// not take a core from its evaluation threads.
#include <memory>

#include "evolver/ranks.h"

namespace evoloco {

/// MPI_Init_thread (MPI_THREAD_FUNNELED: only the main thread calls MPI) and MPI_Finalize.
class MpiSession {
 public:
  MpiSession(int* argc, char*** argv);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  /// True when this process was started by mpirun/srun (Open MPI or PMIx environment).
  static bool launched_by_mpi();
  /// Ends every rank of the job (MPI_Abort) with this exit code.
  [[noreturn]] static void abort(int code);
};

class MpiRanks final : public Ranks {
 public:
  /// timeout_s: how long the root waits for a rank before RankFailure (the other ranks wait
  /// twice as long for the root, so that the root is the one that names a failed rank).
  explicit MpiRanks(double timeout_s);
  int rank() const override { return rank_; }
  int size() const override { return size_; }
  std::vector<std::vector<char>> gather(std::vector<char> mine) override;
  void broadcast(std::vector<char>& bytes) override;

 private:
  int rank_ = 0, size_ = 1;
  double timeout_s_;
};

}  // namespace evoloco
