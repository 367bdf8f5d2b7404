#include "core/srbd/ensemble.h"

#include <algorithm>
#include <vector>

#include "core/srbd/srbd_config.h"

namespace evoloco {

void PerturbedStepper::operator()(SrbdState& s, FootForces* applied) {
  const PolicyShape& shape = runner_.shape();
  const int n = truth_.num_feet();
  const int measured = policy_num_measured_inputs(n);  // state inputs; the phases follow
  std::array<double, kMaxPolicyInputs> in;
  runner_.inputs(s, in);
  if (d_.has_noise()) {
    for (int j = 0; j < measured; ++j) {
      const double sd = input_noise_sd(d_, j, n);
      if (sd > 0) {
        in[j] += sd * noise_unit(noise_hash(d_.noise_key, static_cast<uint32_t>(s.step),
                                            static_cast<uint32_t>(j)));
      }
    }
  }
  if (d_.delay > 0) {
    if (first_) {
      for (auto& h : history_) h = in;
    } else {
      for (int k = d_.delay; k > 0; --k) history_[k] = history_[k - 1];
      history_[0] = in;
    }
    std::copy_n(history_[d_.delay].begin(), measured, in.begin());
  }
  first_ = false;
  std::array<double, kMaxPolicyOutputs> out;
  policy_forward(shape, params_, std::span<const double>(in.data(), shape.num_inputs),
                 std::span<double>(out.data(), shape.num_outputs));
  FootForces wanted;
  runner_.forces_from_outputs(s, out, wanted);
  const bool pushed = s.step >= d_.push_begin && s.step < d_.push_end;
  truth_.step(s, wanted, applied, pushed ? &d_.push_world : nullptr);
}

EpisodeResult run_perturbed_episode(const PolicyRunner& runner, const Perturbation& d,
                                    std::span<const float> params, const EpisodeRules& rules,
                                    const FitnessWeights& weights, int num_cells) {
  return run_perturbed_episode(runner, d, params, rules, weights, num_cells,
                               [](const SrbdState&, const FootForces&) {});
}

EpisodeResult combine_ensemble(std::span<const EpisodeResult> m, const EpisodeRules& rules,
                               const FitnessWeights& w, EnsembleFitness how,
                               EnsembleFall fall_rule) {
  const bool each = fall_rule == EnsembleFall::each;
  EpisodeResult r = m[0];
  if (m.size() == 1) return r;
  r.steps = 0;
  for (const EpisodeResult& e : m) r.steps += e.steps;
  if (!r.valid) return r;
  if (how == EnsembleFitness::nominal) {
    // The nominal fitness as a single episode's (its own fall_event included); each perturbed
    // member that fell (or was not finite) pays fall_event, or once for all with fall = any.
    int fell = 0;
    for (size_t k = 1; k < m.size(); ++k) fell += !m[k].valid || m[k].sums.fallen_steps > 0;
    const bool nominal_fell = m[0].sums.fallen_steps > 0;
    r.fitness = m[0].fitness - w.fall_event * (each ? fell : (fell > 0 && !nominal_fell));
    return r;
  }
  const double theta = m[0].heading;
  bool any_fell = false;
  double sum = 0, worst = 0;
  for (size_t k = 0; k < m.size(); ++k) {
    const EpisodeResult& e = m[k];
    double f;
    bool fell;
    if (!e.valid) {
      f = -w.fall - (each ? w.fall_event : 0.0);
      fell = true;
    } else {
      fell = e.sums.fallen_steps > 0;
      f = k == 0 ? e.fitness
                 : episode_fitness_along(e.sums, e.final_x, e.final_y, theta, rules.steps, w);
      if (fell && !each) f += w.fall_event;
    }
    any_fell |= fell;
    sum += f;
    worst = k == 0 ? f : std::min(worst, f);
  }
  const double combined =
      how == EnsembleFitness::mean ? sum / static_cast<double>(m.size()) : worst;
  r.fitness = combined - (any_fell && !each ? w.fall_event : 0.0);
  return r;
}

EpisodeResult run_ensemble(const SrbdWorld& world, std::span<const float> params, int num_cells) {
  const SrbdSetup& s = world.setup();
  const int K = s.robust.episodes;
  if (K == 1) return run_episode(world.runner(), params, s.rules, s.weights, num_cells);
  std::array<EpisodeResult, 64> members;
  const uint64_t seed = genome_seed(params, s.robust.seed);
  for (int k = 0; k < K; ++k) {
    const Perturbation d = draw_perturbation(s.robust, seed, k, s.model.dt_s);
    members[k] = run_perturbed_episode(world.runner(), d, params, s.rules, s.weights, num_cells);
  }
  return combine_ensemble(std::span<const EpisodeResult>(members.data(), K), s.rules, s.weights,
                          s.robust.fitness, s.robust.fall);
}

}  // namespace evoloco
