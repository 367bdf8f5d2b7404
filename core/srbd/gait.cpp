#include "core/srbd/gait.h"

namespace evoloco {

void Gait::validate() const {
  if (cycle_steps < 2) throw std::invalid_argument("gait '" + name + "': cycle_steps must be >= 2");
  if (swing_steps < 0 || swing_steps >= cycle_steps) {
    throw std::invalid_argument("gait '" + name + "': swing_steps must be within [0, cycle_steps)");
  }
  if (num_feet < 1 || num_feet > kMaxFeet) {
    throw std::invalid_argument("gait '" + name + "': number of feet must be within [1, " +
                                std::to_string(kMaxFeet) + "]");
  }
  for (int i = 0; i < num_feet; ++i) {
    if (initial_phase[i] < 0) {
      throw std::invalid_argument("gait '" + name + "': initial phases must be >= 0");
    }
  }
}

Gait Gait::make(const std::string& name, int cycle_steps, int swing_steps,
                const std::vector<int>& initial_phase) {
  Gait g;
  g.name = name;
  g.cycle_steps = cycle_steps;
  g.swing_steps = swing_steps;
  g.num_feet = static_cast<int>(initial_phase.size());
  if (g.num_feet > kMaxFeet) {
    throw std::invalid_argument("gait '" + name + "': more than " + std::to_string(kMaxFeet) +
                                " feet");
  }
  for (int i = 0; i < g.num_feet; ++i) g.initial_phase[i] = initial_phase[i];
  g.validate();
  return g;
}

Gait Gait::trot() {
  return make("trot", 60, 25, {0, 25, 25, 0});
}
Gait Gait::jump() {
  return make("jump", 60, 20, {20, 20, 20, 20});
}

}  // namespace evoloco
