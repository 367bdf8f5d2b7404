#pragma once
// The repertoire cut into gait cycles, so a walk can last until it is stopped and change cell
// without stopping. Each filled cell's policy is run once, open loop, over its episode in the
// SRBD model; the state at every gait-cycle boundary (step index a multiple of the cycle) is
// kept, with what the next cycle does from it (displacement and yaw change in the heading frame
// of its start). A walk then plays cycles one after the other: the next one of the same cell,
// or, at the last boundary before the episode ends (past it nothing held the policy up), the
// earlier boundary of the same cell whose state matches best (a loop), or the boundary of
// another cell whose state matches the current one (a switch). Every boundary has the same
// gait phase for every cell of a gait, so the contact schedule goes on unchanged.
#include <evoloco/archive_t.hpp>

#include <vector>

#include "core/srbd/policy_runner.h"

namespace evoloco {

/// One gait cycle of a cell: the SRBD state at its start (the policy's own frame) and its effect.
struct GaitCycle {
  SrbdState start;
  double walk_dir_rad = 0;  ///< direction of the COM displacement, relative to the start yaw
  double distance_m = 0;    ///< horizontal COM displacement over the cycle
  double yaw_change_rad = 0;
  double end_speed_mps = 0;  ///< horizontal COM speed at its end
  double end_velocity_dir_rad =
      0;               ///< direction of the COM velocity at its end, relative to the start yaw
  bool valid = false;  ///< the cycle ends upright and finite
};

struct CycleLibraryOptions {
  double skip_start_s = 1.0;  ///< boundaries before this are the start transient: never entered
  /// Cycles starting later are not played (the policies speed up over their episode; slower
  /// states have more neighbours to switch to). 0: up to the episode's end.
  double max_play_s = 0;
};

class CycleLibrary {
 public:
  /// Runs every filled cell of `archive` in `runner` (the archive's own SRBD world) for
  /// `episode_steps` (the evolved horizon: the last cycle ends within it).
  CycleLibrary(const PolicyRunner& runner, const archive_t& archive, int episode_steps,
               const CycleLibraryOptions& options = {});

  int num_cells() const { return static_cast<int>(cells_.size()); }
  int cycle_steps() const { return cycle_steps_; }
  double cycle_s() const { return cycle_s_; }
  /// Boundaries of a cell: cycle j starts at step j * cycle_steps; empty for an empty cell.
  const std::vector<GaitCycle>& cycles(int cell) const { return cells_[cell].cycles; }
  /// First boundary a walk may enter (after the start transient).
  int first_entry() const { return first_entry_; }
  /// The boundary the walk goes on from after cycle j of `cell` (j + 1, or the loop's start).
  int next_of(int cell, int j) const;
  /// The loop of a cell: from its last playable boundary back to loop_start(cell).
  int loop_start(int cell) const { return cells_[cell].loop_start; }
  int last(int cell) const { return static_cast<int>(cells_[cell].cycles.size()) - 1; }

  /// How different two SRBD states are, seen from their own heading frames (velocity, angular
  /// velocity, height, tilt, stance feet relative to the COM): 0 for the same state anywhere.
  static double mismatch(const SrbdState& a, const SrbdState& b);

 private:
  struct Cell {
    std::vector<GaitCycle> cycles;  // cycle j starts at step j * cycle_steps
    int loop_start = 0;
  };
  std::vector<Cell> cells_;
  int cycle_steps_ = 60;
  double cycle_s_ = 0.6;
  int first_entry_ = 1;
};

}  // namespace evoloco
