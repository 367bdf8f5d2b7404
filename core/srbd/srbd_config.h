#pragma once
// The SRBD setup as configuration: sections [robot], [gait], [model], [policy], [episode],
// [fitness] and [robust] (core/srbd/perturbation.h). The evolver reads it from its INI file, the
// controller from the archive's config_text, so both run the same model.
#include <filesystem>
#include <string>

#include "core/config/config.h"
#include "core/srbd/episode.h"
#include "core/srbd/perturbation.h"

namespace evoloco {

struct SrbdSetup {
  std::string robot_file;  // robot description INI (config/robots/anymal.ini)
  Gait gait;
  SrbdOptions model;
  ForceMapping mapping;
  int num_hidden = 5;
  EpisodeRules rules;
  FitnessWeights weights;
  RobustOptions robust;  // K = 1: the nominal episode only
};

void add_srbd_options(po::options_description& options);
/// Reads and checks the keys; errors name key, value and origin.
SrbdSetup srbd_setup(const Config& config);

/// The setup recorded in an archive's config_text (the evolver's effective INI), parsed with
/// Config::parse_ini_text: keys of other sections are ignored. The robot is robot_file when given
/// (the controller's own robot description, which wins over the text); else the text's
/// robot.description, a relative one resolved against base_dir (default: the project's
/// config/evolver, where the evolver configs live). Errors name the key and `source`. The
/// controller takes this path (Controller::set_archive).
SrbdSetup srbd_setup_from_text(const std::string& config_text,
                               const std::filesystem::path& base_dir = {},
                               const std::string& source = "archive configuration",
                               const std::string& robot_file = {});

/// Everything one evaluation needs, built from a setup: the model, the policy runner.
class SrbdWorld {
 public:
  explicit SrbdWorld(const SrbdSetup& setup);
  SrbdWorld(const SrbdWorld&) = delete;  // the runner refers to the model
  SrbdWorld& operator=(const SrbdWorld&) = delete;
  const SrbdSetup& setup() const { return setup_; }
  const SrbdModel& model() const { return model_; }
  const PolicyRunner& runner() const { return runner_; }
  std::string robot_name() const { return robot_name_; }

 private:
  SrbdSetup setup_;
  std::string robot_name_;
  SrbdModel model_;
  PolicyRunner runner_;
};

}  // namespace evoloco
