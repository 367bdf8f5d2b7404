#pragma once
// The ensemble of a genome (config section [robust], core/srbd/perturbation.h): the nominal
// episode and K - 1 perturbed ones in the double reference model, and how their results make
// one (combine_ensemble). The batched evaluator runs the same episodes in float and combines
// them with the same function.
#include <span>

#include "core/srbd/episode.h"
#include "core/srbd/perturbation.h"

namespace evoloco {

class SrbdWorld;

/// Episode k of an ensemble: d drawn by draw_perturbation. A nominal d is run_episode.
/// The policy (runner, on the nominal model: its force baseline and friction are what the
/// controller believes) drives the perturbed model; noise and delay apply to the network's
/// inputs only, the fixed stabilisers of the force mapping see the true state.
template <class OnStep>
EpisodeResult run_perturbed_episode(const PolicyRunner& runner, const Perturbation& d,
                                    std::span<const float> params, const EpisodeRules& rules,
                                    const FitnessWeights& weights, int num_cells, OnStep&& on_step);
EpisodeResult run_perturbed_episode(const PolicyRunner& runner, const Perturbation& d,
                                    std::span<const float> params, const EpisodeRules& rules,
                                    const FitnessWeights& weights, int num_cells);

/// One result from the members (member 0 the nominal episode), docs/evolver.md "Evolution under
/// perturbation": the descriptor (heading, cell, final position and yaw) is the nominal
/// episode's; each perturbed episode is scored along the nominal heading
/// (episode_fitness_along), a non-finite one as an episode that fell at once (-fitness.fall);
/// the fitness is the mean (or the worst) of the members' fitnesses without fall_event, minus
/// fall_event once when any member fell. An invalid nominal episode makes the result invalid.
/// steps is the sum over the members. K = 1 returns member 0 unchanged.
/// With fall = each, every member keeps its own fall_event inside the mean (or worst) instead.
/// With how = nominal the fitness is the nominal episode's own (fall_event included if it
/// fell), less fall_event for every perturbed member that fell (fall = each) or once if any
/// did and the nominal one did not (fall = any).
EpisodeResult combine_ensemble(std::span<const EpisodeResult> members, const EpisodeRules& rules,
                               const FitnessWeights& weights, EnsembleFitness how,
                               EnsembleFall fall = EnsembleFall::any);

/// The whole ensemble of a genome in the world's setup (setup().robust).
EpisodeResult run_ensemble(const SrbdWorld& world, std::span<const float> params, int num_cells);

/// ----------------------------------------------------------------------------------------
/// The network step of a perturbed episode: inputs, noise, delay, network, forces, the
/// perturbed model's step with the push.
class PerturbedStepper {
 public:
  PerturbedStepper(const PolicyRunner& runner, const SrbdModel& truth, const Perturbation& d,
                   std::span<const float> params)
      : runner_(runner), truth_(truth), d_(d), params_(params) {}
  void operator()(SrbdState& s, FootForces* applied);

 private:
  const PolicyRunner& runner_;
  const SrbdModel& truth_;
  const Perturbation& d_;
  std::span<const float> params_;
  bool first_ = true;
  std::array<std::array<double, kMaxPolicyInputs>, RobustOptions::kMaxDelay + 1> history_{};
};

template <class OnStep>
EpisodeResult run_perturbed_episode(const PolicyRunner& runner, const Perturbation& d,
                                    std::span<const float> params, const EpisodeRules& rules,
                                    const FitnessWeights& weights, int num_cells,
                                    OnStep&& on_step) {
  if (d.nominal) return run_episode(runner, params, rules, weights, num_cells, on_step);
  const SrbdModel truth(perturbed_parameters(runner.model().parameters(), d),
                        runner.model().gait());
  PerturbedStepper step(runner, truth, d, params);
  return run_episode_from(truth, perturbed_initial_state(truth, d), step, rules, weights, num_cells,
                          on_step);
}

}  // namespace evoloco
