#pragma once
// One evaluation of a policy: a fixed-length SRBD episode, the episode rules (invalid, fall,
// foot box) and the fitness and descriptor of the result. The order of operations per step
// is documented in docs/evolver.md; a faster evaluator must keep it.
#include <span>
#include <type_traits>

#include "core/srbd/descriptor.h"
#include "core/srbd/policy_runner.h"

namespace evoloco {

enum class ViolationRule { penalise, terminate };

struct EpisodeRules {
  int steps = 1000;            // 10 s at dt 0.01
  double min_height_m = 0.25;  // COM below: fallen
  double max_tilt_rad = 0.8;   // |roll| or |pitch| (Euler XYZ a, b) above: fallen
  ViolationRule on_fall = ViolationRule::penalise;
  ViolationRule on_box = ViolationRule::penalise;  // a stance foot outside its box
  // Steps run after the episode only to see whether the body falls (a non-finite state counts
  // as a fall): a policy that collapses just after its horizon is no survivor for a robot that
  // has to stop safely. Results (position, sums) are those at the episode end; a box violation
  // with on_box = terminate ends the margin without a fall.
  int fall_margin_steps = 0;
};

// fitness = D - lateral * lat_rms - yaw * yaw_dev - tilt * tilt_ms - height * height_ms
//           - box * box_mean - fall * fall_fraction - fall_event * [fell]   (docs/evolver.md)
struct FitnessWeights {
  double lateral = 1.0;  // per m (RMS distance from the line of heading theta)
  double yaw = 2.0;      // mean (1 - cos(yaw - alpha))
  double tilt = 2.0;     // per rad^2, mean roll^2 + pitch^2
  double height = 20.0;  // per m^2, mean (z - z_start)^2
  double box = 20.0;     // per m, mean over steps of the summed box excess of stance feet
  double fall = 5.0;     // fraction of the episode fallen (or lost to termination)
  // Once per episode that falls at all: a survivor then beats any faller of its cell, so the
  // archive holds policies that walk the whole episode (what the controller can track).
  double fall_event = 0.0;
};

// Sums over the steps t = 1..N of an episode, enough to compute the fitness once theta is
// known at the end (no trajectory is stored).
struct EpisodeSums {
  int steps = 0;                  // N
  double xx = 0, yy = 0, xy = 0;  // displacement from the start, m^2
  double cos_yaw = 0, sin_yaw = 0;
  double tilt2 = 0;    // rad^2
  double height2 = 0;  // m^2
  double box = 0;      // m
  int fallen_steps = 0;
  int lost_steps = 0;  // steps not run after a terminating violation
};

/// The outcome of one evaluation (an episode, or an ensemble's combination of episodes): all
/// that MAP-Elites and the archive need. The one result record of both evaluators (the
/// evolver's `Evaluation` is this type); the scalar episode adds its diagnostics below.
struct EpisodeOutcome {
  bool valid = false;  ///< false: the state became non-finite (kept out of the archive)
  double fitness = 0;
  double final_x = 0, final_y = 0;  ///< m, displacement of the COM from the start, world
  double final_yaw = 0;             ///< rad, heading yaw at the end, atan2(R10, R00)
  double heading = 0;               ///< rad, atan2(final_y, final_x)
  int cell = 0;                     ///< heading bin
  int steps = 0;                    ///< steps simulated
};

/// A scalar episode's outcome plus what only the scalar reference reports.
struct EpisodeResult : EpisodeOutcome {
  bool terminated = false;  // ended early by a rule
  EpisodeSums sums;         // of the episode (valid only), fallen_steps including the margin
};

double episode_fitness(const EpisodeSums& sums, double final_x, double final_y, int total_steps,
                       const FitnessWeights& w);
/// episode_fitness with the heading theta = atan2(final_y, final_x) already computed (the
/// batched evaluator has it for the cell): the same number without recomputing it.
/// episode_fitness is this with theta = atan2(final_y, final_x); test
/// Fitness.WithTheHeadingIsTheSameNumber.
double episode_fitness_with_heading(const EpisodeSums& sums, double final_x, double final_y,
                                    double theta, int total_steps, const FitnessWeights& w);
// The same terms scored along a given heading theta (rad) instead of the episode's own: the
// distance is the progress x cos(theta) + y sin(theta), the lateral error is measured from the
// line of heading theta and the yaw error from its desired yaw. A perturbed episode of an
// ensemble is scored along its nominal episode's heading (combine_ensemble).
double episode_fitness_along(const EpisodeSums& sums, double final_x, double final_y, double theta,
                             int total_steps, const FitnessWeights& w);

// Runs one episode from model.initial_state(). on_step(state, applied forces) after each step
// (use it to record a trajectory); pass nullptr-like no-op for evaluation.
template <class OnStep>
EpisodeResult run_episode(const PolicyRunner& runner, std::span<const float> params,
                          const EpisodeRules& rules, const FitnessWeights& weights, int num_cells,
                          OnStep&& on_step);
EpisodeResult run_episode(const PolicyRunner& runner, std::span<const float> params,
                          const EpisodeRules& rules, const FitnessWeights& weights, int num_cells);

// The episode loop on `model` (the model the body lives in: its box decides the box terms)
// from state s0, step(state, applied forces) advancing the state one step. A step that also
// takes (state, applied, const DerivedState&) gets the state's DerivedState, which the loop
// computes once per state for its own accounting anyway (the same numbers, less work).
template <class Step, class OnStep>
EpisodeResult run_episode_from(const SrbdModel& model, SrbdState s0, Step&& step,
                               const EpisodeRules& rules, const FitnessWeights& weights,
                               int num_cells, OnStep&& on_step);

// ----------------------------------------------------------------------------------------
template <class Step, class OnStep>
EpisodeResult run_episode_from(const SrbdModel& model, SrbdState s, Step&& step,
                               const EpisodeRules& rules, const FitnessWeights& weights,
                               int num_cells, OnStep&& on_step) {
  const double x0 = s.p_world.x(), y0 = s.p_world.y();
  const double z0 = model.parameters().start_height;
  EpisodeSums sums;
  EpisodeResult r;
  FootForces applied;
  constexpr bool kDerived =
      std::is_invocable_v<Step&, SrbdState&, FootForces*, const DerivedState&>;
  const auto advance = [&](const DerivedState& d) {
    if constexpr (kDerived) {
      step(s, &applied, d);
    } else {
      (void)d;
      step(s, &applied);
    }
  };
  DerivedState d = DerivedState::of(model, s);
  for (int t = 0; t < rules.steps; ++t) {
    advance(d);
    r.steps = t + 1;
    if (!all_finite(s)) return r;  // invalid
    on_step(static_cast<const SrbdState&>(s), static_cast<const FootForces&>(applied));
    d = DerivedState::of(model, s);
    const double x = s.p_world.x() - x0, y = s.p_world.y() - y0;
    const Eigen::Vector3d& e = d.euler;
    const double dz = s.p_world.z() - z0;
    double box = 0;
    for (int i = 0; i < model.num_feet(); ++i) {
      if (s.feet[i].stance) box += model.box_excess(d.foot_offset_body[i]);
    }
    const bool fallen = s.p_world.z() < rules.min_height_m ||
                        std::abs(e.x()) > rules.max_tilt_rad ||
                        std::abs(e.y()) > rules.max_tilt_rad;
    ++sums.steps;
    sums.xx += x * x;
    sums.yy += y * y;
    sums.xy += x * y;
    sums.cos_yaw += d.cos_yaw;
    sums.sin_yaw += d.sin_yaw;
    sums.tilt2 += e.x() * e.x() + e.y() * e.y();
    sums.height2 += dz * dz;
    sums.box += box;
    sums.fallen_steps += fallen ? 1 : 0;
    if ((fallen && rules.on_fall == ViolationRule::terminate) ||
        (box > 0 && rules.on_box == ViolationRule::terminate)) {
      sums.lost_steps = rules.steps - (t + 1);
      r.terminated = true;
      break;
    }
  }
  r.valid = true;
  r.final_x = s.p_world.x() - x0;
  r.final_y = s.p_world.y() - y0;
  r.final_yaw = d.yaw;  // d is always the current state's
  if (!r.terminated && sums.fallen_steps == 0) {
    for (int t = 0; t < rules.fall_margin_steps; ++t) {
      advance(d);
      if (!all_finite(s)) {
        sums.fallen_steps = 1;  // counted once: fall_event applies, the fraction barely moves
        break;
      }
      d = DerivedState::of(model, s);
      const Eigen::Vector3d& e = d.euler;
      if (s.p_world.z() < rules.min_height_m || std::abs(e.x()) > rules.max_tilt_rad ||
          std::abs(e.y()) > rules.max_tilt_rad) {
        sums.fallen_steps = 1;
        break;
      }
      if (rules.on_box == ViolationRule::terminate) {  // a terminating rule ends the margin too
        bool outside = false;
        for (int i = 0; i < model.num_feet(); ++i) {
          outside |= s.feet[i].stance && model.box_excess(d.foot_offset_body[i]) > 0;
        }
        if (outside) break;
      }
    }
  }
  r.heading = std::atan2(r.final_y, r.final_x);
  r.cell = heading_cell(r.heading, num_cells);
  r.fitness = episode_fitness(sums, r.final_x, r.final_y, rules.steps, weights);
  r.sums = sums;
  return r;
}

template <class OnStep>
EpisodeResult run_episode(const PolicyRunner& runner, std::span<const float> params,
                          const EpisodeRules& rules, const FitnessWeights& weights, int num_cells,
                          OnStep&& on_step) {
  return run_episode_from(
      runner.model(), runner.model().initial_state(),
      [&](SrbdState& s, FootForces* applied, const DerivedState& d) {
        runner.step(s, params, applied, d);
      },
      rules, weights, num_cells, on_step);
}

}  // namespace evoloco
