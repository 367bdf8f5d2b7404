#include "core/srbd/episode.h"

#include <cmath>

namespace evoloco {

double episode_fitness(const EpisodeSums& s, double x, double y, int total_steps,
                       const FitnessWeights& w) {
  return episode_fitness_with_heading(s, x, y, std::atan2(y, x), total_steps, w);
}

double episode_fitness_with_heading(const EpisodeSums& s, double x, double y, double theta,
                                    int total_steps, const FitnessWeights& w) {
  const double n = std::max(1, s.steps);
  const double alpha = desired_yaw_of_heading(x, theta);
  const double st = std::sin(theta), ct = std::cos(theta);
  // Lateral distance from the line of angle theta: -sin(theta) x + cos(theta) y, squared.
  const double lat2 = std::max(0.0, st * st * s.xx - 2 * st * ct * s.xy + ct * ct * s.yy) / n;
  // mean (1 - cos(yaw - alpha)) = 1 - (cos(alpha) mean cos(yaw) + sin(alpha) mean sin(yaw))
  const double yaw_dev = 1.0 - (std::cos(alpha) * s.cos_yaw + std::sin(alpha) * s.sin_yaw) / n;
  const double fall_fraction =
      static_cast<double>(s.fallen_steps + s.lost_steps) / std::max(1, total_steps);
  return std::hypot(x, y) - w.lateral * std::sqrt(lat2) - w.yaw * yaw_dev - w.tilt * s.tilt2 / n -
         w.height * s.height2 / n - w.box * s.box / n - w.fall * fall_fraction -
         (s.fallen_steps > 0 ? w.fall_event : 0.0);
}

double episode_fitness_along(const EpisodeSums& s, double x, double y, double theta,
                             int total_steps, const FitnessWeights& w) {
  const double n = std::max(1, s.steps);
  const double st = std::sin(theta), ct = std::cos(theta);
  const double alpha = desired_yaw(ct, st);
  const double lat2 = std::max(0.0, st * st * s.xx - 2 * st * ct * s.xy + ct * ct * s.yy) / n;
  const double yaw_dev = 1.0 - (std::cos(alpha) * s.cos_yaw + std::sin(alpha) * s.sin_yaw) / n;
  const double fall_fraction =
      static_cast<double>(s.fallen_steps + s.lost_steps) / std::max(1, total_steps);
  return (ct * x + st * y) - w.lateral * std::sqrt(lat2) - w.yaw * yaw_dev - w.tilt * s.tilt2 / n -
         w.height * s.height2 / n - w.box * s.box / n - w.fall * fall_fraction -
         (s.fallen_steps > 0 ? w.fall_event : 0.0);
}

EpisodeResult run_episode(const PolicyRunner& runner, std::span<const float> params,
                          const EpisodeRules& rules, const FitnessWeights& weights, int num_cells) {
  return run_episode(runner, params, rules, weights, num_cells,
                     [](const SrbdState&, const FootForces&) {});
}

}  // namespace evoloco
