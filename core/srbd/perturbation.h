#pragma once
// Evolution under perturbation (config section [robust]): every genome is evaluated on an
// ensemble of K SRBD episodes, the nominal one and K - 1 perturbed ones. Each perturbed episode
// draws, uniformly within its configured range, a start state (speed and its direction, yaw
// rate, roll, pitch, height, gait phase), a push on the body (force, direction, time,
// duration), a model error (mass, inertia, COM offset, friction, foot box) and an error of the
// network's inputs (noise, a delay of whole steps). The draws come from a stream seeded by the
// genome's own parameters (and robust.seed), so an evaluation is a pure function of the genome:
// archives stay seeded, thread-count independent and resumable, and the verifier and any
// re-evaluation see the same ensemble. How the ensemble makes one fitness and descriptor:
// combine_ensemble (docs/evolver.md, "Evolution under perturbation").
#include <Eigen/Dense>

#include <cstdint>
#include <span>

#include "core/config/config.h"
#include "core/srbd/srbd_model.h"

namespace evoloco {

struct EpisodeResult;
struct EpisodeRules;
struct FitnessWeights;

struct Range {
  double lo = 0, hi = 0;
  bool zero() const { return lo == 0 && hi == 0; }
};

/// mean or worst of the members' fitnesses; nominal: the nominal episode's fitness, the
/// perturbed members paying only for their falls (their distance does not count).
enum class EnsembleFitness { mean, worst, nominal };
/// How falls of the ensemble pay fitness.fall_event: once if any member fell (any), or each
/// member its own, in the mean or worst like its other terms (each).
enum class EnsembleFall { any, each };

struct RobustOptions {
  int episodes = 1;  // K; 1: the nominal episode only (the evolver as before)
  uint64_t seed = 0;
  EnsembleFitness fitness = EnsembleFitness::mean;
  EnsembleFall fall = EnsembleFall::any;
  /// Start state.
  Range start_speed;     // m/s, horizontal, in a uniform direction
  Range start_yaw_rate;  // rad/s
  Range start_roll;      // rad
  Range start_pitch;     // rad
  Range start_height;    // m, added to the start height
  Range start_phase;     // steps (whole), added to every foot's phase
  /// Push on the body (world frame, at the COM).
  Range push_force;      // N
  Range push_direction;  // deg, 0 = +x world
  Range push_time;       // s from the start
  Range push_duration;   // s
  /// Model error (scales, except the COM offset).
  Range mass{1, 1};
  Range inertia{1, 1};
  Range com_offset;  // m, horizontal, in a uniform direction (body axes)
  Range friction{1, 1};
  Range box{1, 1};
  /// The network's inputs: uniform noise of these standard deviations, a delay.
  Range noise_position;  // m: height and foot offsets
  Range noise_velocity;  // m/s
  Range noise_angle;     // rad: roll, pitch, yaw
  Range noise_rate;      // rad/s
  Range delay;           // steps (whole)
  static constexpr int kMaxDelay = 8;
};

/// One perturbed episode's draw (the nominal episode: the default values).
struct Perturbation {
  bool nominal = true;
  Eigen::Vector3d start_v_world = Eigen::Vector3d::Zero();
  double start_yaw_rate = 0, start_roll = 0, start_pitch = 0, start_dz = 0;
  int start_phase = 0;
  Eigen::Vector3d push_world = Eigen::Vector3d::Zero();  // N
  int push_begin = 0, push_end = 0;                      // steps [begin, end)
  double mass_scale = 1, inertia_scale = 1, friction_scale = 1, box_scale = 1;
  Eigen::Vector3d com_offset_body = Eigen::Vector3d::Zero();
  /// Noise standard deviations per input (0: none) and its key.
  double noise_position = 0, noise_velocity = 0, noise_angle = 0, noise_rate = 0;
  uint32_t noise_key = 0;
  int delay = 0;
  bool has_noise() const {
    return noise_position > 0 || noise_velocity > 0 || noise_angle > 0 || noise_rate > 0;
  }
};

void add_robust_options(po::options_description& options);
/// Reads and checks [robust]; errors name key and value.
RobustOptions robust_options(const Config& config);

/// The stream seed of a genome: a hash of its parameters' bits and robust.seed.
uint64_t genome_seed(std::span<const float> params, uint64_t robust_seed);
/// Episode k (0: nominal) of the genome whose stream seed is `seed`.
Perturbation draw_perturbation(const RobustOptions& o, uint64_t seed, int k, double dt_s);

/// The model a perturbed episode runs: mass, inertia, friction, box scaled, the COM offset set.
SrbdModelParameters perturbed_parameters(const SrbdModelParameters& p, const Perturbation& d);
/// The start state of a perturbed episode on `model` (the perturbed one).
SrbdState perturbed_initial_state(const SrbdModel& model, const Perturbation& d);

/// The input noise: a counter-based hash (identical in the batched kernel, in 32-bit lanes) of
/// the episode's key, the step and the input index, mapped to uniform noise of unit standard
/// deviation, sqrt(3) (2u - 1).
inline uint32_t noise_hash(uint32_t key, uint32_t step, uint32_t input) {
  uint32_t h = key ^ (step * 0x9E3779B1u) ^ (input * 0x85EBCA77u);
  h ^= h >> 16;
  h *= 0x7FEB352Du;
  h ^= h >> 15;
  h *= 0x846CA68Bu;
  h ^= h >> 16;
  return h;
}
inline double noise_unit(uint32_t h) {
  return 1.7320508075688772 * (2.0 * static_cast<double>(h >> 8) * 0x1.0p-24 - 1.0);
}
/// The noise standard deviation of network input j (layout of PolicyRunner::inputs) for n feet;
/// the phase inputs (the controller's own clock) carry none.
double input_noise_sd(const Perturbation& d, int input, int num_feet);

}  // namespace evoloco
