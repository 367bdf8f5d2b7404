#include "core/srbd/perturbation.h"

#include "core/srbd/policy_io.h"

#include <cmath>
#include <cstring>
#include <numbers>
#include <sstream>

namespace evoloco {

namespace {

struct Key {
  const char* name;
  Range RobustOptions::*field;
  const char* def;
  const char* help;
  double lo, hi;  // allowed values
};

const Key kKeys[] = {
    {"start_speed", &RobustOptions::start_speed, "0 0",
     "m/s, horizontal start speed (uniform direction)", 0, 10},
    {"start_yaw_rate", &RobustOptions::start_yaw_rate, "0 0", "rad/s, start yaw rate", -10, 10},
    {"start_roll", &RobustOptions::start_roll, "0 0", "rad, start roll", -1, 1},
    {"start_pitch", &RobustOptions::start_pitch, "0 0", "rad, start pitch", -1, 1},
    {"start_height", &RobustOptions::start_height, "0 0", "m, added to the start height", -0.3,
     0.3},
    {"start_phase", &RobustOptions::start_phase, "0 0",
     "steps (whole), added to every foot's gait phase", 0, 100000},
    {"push_force", &RobustOptions::push_force, "0 0", "N, push on the body (0 0: none)", 0, 1e5},
    {"push_direction", &RobustOptions::push_direction, "-180 180",
     "deg, push direction in the world (0 = +x)", -360, 360},
    {"push_time", &RobustOptions::push_time, "2 8", "s, push start", 0, 1e5},
    {"push_duration", &RobustOptions::push_duration, "0.1 0.1", "s, push length", 0, 1e5},
    {"mass", &RobustOptions::mass, "1 1", "scale of the model's mass", 0.1, 10},
    {"inertia", &RobustOptions::inertia, "1 1", "scale of the model's inertia", 0.1, 10},
    {"com_offset", &RobustOptions::com_offset, "0 0",
     "m, horizontal COM offset (uniform direction, body)", 0, 0.5},
    {"friction", &RobustOptions::friction, "1 1", "scale of model.mu", 0.01, 10},
    {"box", &RobustOptions::box, "1 1", "scale of model.box_half_extent", 0.1, 10},
    {"noise_position", &RobustOptions::noise_position, "0 0",
     "m, input noise SD: height, foot offsets", 0, 1},
    {"noise_velocity", &RobustOptions::noise_velocity, "0 0", "m/s, input noise SD: velocity", 0,
     10},
    {"noise_angle", &RobustOptions::noise_angle, "0 0", "rad, input noise SD: Euler angles", 0, 1},
    {"noise_rate", &RobustOptions::noise_rate, "0 0", "rad/s, input noise SD: angular velocity", 0,
     10},
    {"delay", &RobustOptions::delay, "0 0", "steps (whole) the network's state inputs arrive late",
     0, RobustOptions::kMaxDelay},
};

// A small stream (SplitMix64) for the draws of one episode.
struct Stream {
  uint64_t x;
  uint64_t next() {
    uint64_t z = (x += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double in(const Range& r) { return r.lo + (r.hi - r.lo) * uniform(); }
  int whole(const Range& r) {  // integers lo..hi, uniform
    const int lo = static_cast<int>(r.lo), hi = static_cast<int>(r.hi);
    return lo + static_cast<int>(next() % static_cast<uint64_t>(hi - lo + 1));
  }
};

}  // namespace

void add_robust_options(po::options_description& o) {
  o.add_options()("robust.episodes", po::value<int>()->default_value(1),
                  "K: episodes per genome, the nominal one and K - 1 perturbed ones")(
      "robust.seed", po::value<uint64_t>()->default_value(0),
      "mixed into every genome's perturbation stream")(
      "robust.fitness", po::value<std::string>()->default_value("mean"),
      "mean | worst: how the ensemble's fitnesses combine | nominal: the nominal episode's "
      "fitness; a perturbed episode that falls costs fitness.fall_event")(
      "robust.fall", po::value<std::string>()->default_value("any"),
      "any: fitness.fall_event once if any episode fell | each: every episode pays its own");
  for (const Key& k : kKeys) {
    o.add_options()((std::string("robust.") + k.name).c_str(),
                    po::value<std::string>()->default_value(k.def),
                    (std::string(k.help) + " (lo hi, drawn uniformly)").c_str());
  }
}

RobustOptions robust_options(const Config& c) {
  RobustOptions r;
  r.episodes = c.get_in_range<int>("robust.episodes", 1, 64);
  r.seed = c.get<uint64_t>("robust.seed");
  const auto f = c.get<std::string>("robust.fitness");
  if (f == "mean")
    r.fitness = EnsembleFitness::mean;
  else if (f == "worst")
    r.fitness = EnsembleFitness::worst;
  else if (f == "nominal")
    r.fitness = EnsembleFitness::nominal;
  else
    c.fail("robust.fitness", "must be 'mean', 'worst' or 'nominal'");
  const auto fall = c.get<std::string>("robust.fall");
  if (fall == "any")
    r.fall = EnsembleFall::any;
  else if (fall == "each")
    r.fall = EnsembleFall::each;
  else
    c.fail("robust.fall", "must be 'any' or 'each'");
  for (const Key& k : kKeys) {
    const std::string key = std::string("robust.") + k.name;
    const auto v = c.get_numbers(key, 2);
    if (!(v[0] <= v[1])) c.fail(key, "must be 'lo hi' with lo <= hi");
    if (v[0] < k.lo || v[1] > k.hi) {
      std::ostringstream m;
      m << "must lie within [" << k.lo << ", " << k.hi << "]";
      c.fail(key, m.str());
    }
    r.*(k.field) = Range{v[0], v[1]};
  }
  for (const char* whole : {"robust.start_phase", "robust.delay"}) {
    const auto v = c.get_numbers(whole, 2);
    if (v[0] != std::floor(v[0]) || v[1] != std::floor(v[1]))
      c.fail(whole, "must hold whole steps");
  }
  return r;
}

uint64_t genome_seed(std::span<const float> params, uint64_t robust_seed) {
  uint64_t h = 1469598103934665603ull ^ robust_seed;
  for (float x : params) {
    uint32_t b;
    std::memcpy(&b, &x, sizeof b);
    h = (h ^ b) * 1099511628211ull;
  }
  return h;
}

Perturbation draw_perturbation(const RobustOptions& o, uint64_t seed, int k, double dt) {
  Perturbation d;
  if (k == 0) return d;
  d.nominal = false;
  Stream s{seed ^ (0x632be59bd9b4e019ull * static_cast<uint64_t>(k))};
  s.next();
  constexpr double kPi = std::numbers::pi;
  // The draw order is fixed (documented): adding a key appends to it.
  const double speed = s.in(o.start_speed), speed_dir = 2 * kPi * s.uniform();
  d.start_v_world = {speed * std::cos(speed_dir), speed * std::sin(speed_dir), 0};
  d.start_yaw_rate = s.in(o.start_yaw_rate);
  d.start_roll = s.in(o.start_roll);
  d.start_pitch = s.in(o.start_pitch);
  d.start_dz = s.in(o.start_height);
  d.start_phase = s.whole(o.start_phase);
  const double force = s.in(o.push_force), dir = s.in(o.push_direction) * kPi / 180;
  d.push_world = {force * std::cos(dir), force * std::sin(dir), 0};
  d.push_begin = static_cast<int>(std::lround(s.in(o.push_time) / dt));
  d.push_end = d.push_begin + static_cast<int>(std::lround(s.in(o.push_duration) / dt));
  if (force == 0) d.push_end = d.push_begin;
  d.mass_scale = s.in(o.mass);
  d.inertia_scale = s.in(o.inertia);
  const double off = s.in(o.com_offset), off_dir = 2 * kPi * s.uniform();
  d.com_offset_body = {off * std::cos(off_dir), off * std::sin(off_dir), 0};
  d.friction_scale = s.in(o.friction);
  d.box_scale = s.in(o.box);
  d.noise_position = s.in(o.noise_position);
  d.noise_velocity = s.in(o.noise_velocity);
  d.noise_angle = s.in(o.noise_angle);
  d.noise_rate = s.in(o.noise_rate);
  d.noise_key = static_cast<uint32_t>(s.next() >> 32);
  d.delay = s.whole(o.delay);
  return d;
}

SrbdModelParameters perturbed_parameters(const SrbdModelParameters& p, const Perturbation& d) {
  SrbdModelParameters q = p;
  q.mass = p.mass * d.mass_scale;
  q.inertia_body = p.inertia_body * d.inertia_scale;
  q.options.mu = p.options.mu * d.friction_scale;
  q.options.box_half_extent = p.options.box_half_extent * d.box_scale;
  q.com_offset_body = d.com_offset_body;
  return q;
}

SrbdState perturbed_initial_state(const SrbdModel& model, const Perturbation& d) {
  SrbdState s = model.initial_state(d.start_phase);
  s.p_world.z() += d.start_dz;
  s.v_world = d.start_v_world;
  s.R_world_body = (Eigen::AngleAxisd(d.start_roll, Eigen::Vector3d::UnitX()) *
                    Eigen::AngleAxisd(d.start_pitch, Eigen::Vector3d::UnitY()))
                       .toRotationMatrix();
  s.omega_body = s.R_world_body.transpose() * Eigen::Vector3d(0, 0, d.start_yaw_rate);
  return s;
}

double input_noise_sd(const Perturbation& d, int j, int n) {
  if (j == kPolicyInputHeight) return d.noise_position;
  if (j < kPolicyInputEuler) return d.noise_velocity;
  if (j < kPolicyInputOmega) return d.noise_angle;
  if (j < kPolicyBodyInputs) return d.noise_rate;
  if (j < policy_num_measured_inputs(n)) return d.noise_position;
  return 0;
}

}  // namespace evoloco
