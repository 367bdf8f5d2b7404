#pragma once
// A periodic gait: cycle length, swing length and one initial phase per foot, all in steps.
// Foot i is in swing while (phase_i mod cycle) < swing; it lifts off when (phase_i mod cycle)
// becomes 0 and touches down when it becomes `swing`.
#include <array>
#include <stdexcept>
#include <string>
#include <vector>

namespace evoloco {

/// Upper bound on the number of feet of any model (fixed-size state, no allocation per step).
inline constexpr int kMaxFeet = 8;

struct Gait {
  std::string name;
  int cycle_steps = 60;  // T
  int swing_steps = 25;  // T_swing < T
  int num_feet = 4;
  std::array<int, kMaxFeet> initial_phase{};  // steps, per foot in the robot's foot order

  bool in_swing(int phase) const { return phase % cycle_steps < swing_steps; }
  /// Fraction of the cycle a foot is in stance, (T - T_swing) / T.
  double stance_fraction() const {
    return static_cast<double>(cycle_steps - swing_steps) / cycle_steps;
  }

  /// Throws std::invalid_argument naming the bad field.
  void validate() const;

  /// The paper's gaits for ANYmal's foot order LF RF LH RH (T = 60). Trot: T_swing 25, the
  /// diagonal pairs LF+RH and RF+LH half a swing apart (phases 0 25 25 0). Jump (pronk):
  /// T_swing 20, all phases 20 (all feet start in stance).
  static Gait trot();
  static Gait jump();
  /// From name and numbers, e.g. from config.
  static Gait make(const std::string& name, int cycle_steps, int swing_steps,
                   const std::vector<int>& initial_phase);
};

}  // namespace evoloco
