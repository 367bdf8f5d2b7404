#include "tools/launch/launch_config.h"

#include <sstream>

namespace evoloco {

namespace {

namespace fs = std::filesystem;

struct Slot {
  const char* name;
  bool run;
  const char* program;
  const char* args;
  const char* on_exit;
};

// The processes the launcher knows, in start order.
constexpr Slot kSlots[] = {
    {"simulator", true, "evoloco-simulator", "--config ${source}/config/simulator.ini", "stop"},
    {"controller", true, "evoloco-controller", "--config ${source}/config/controller.ini", "stop"},
    {"logger", true, "evoloco-logger", "--config ${source}/config/logger.ini", "stop"},
    {"evolver", false, "evoloco-evolver", "--config ${source}/config/evolver/trot.ini", "ignore"},
    {"spy", false, "scripts/spy", "--build ${build}", "ignore"},
};

std::string substitute(std::string s, const std::string& key, const std::string& value) {
  for (size_t at; (at = s.find(key)) != std::string::npos;) s.replace(at, key.size(), value);
  return s;
}

}  // namespace

fs::path launcher_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::current_path() : exe.parent_path();
}

void add_launch_options(po::options_description& options) {
  options.add_options()("spy", po::bool_switch(), "also start lcm-spy (spy.run = true)")(
      "launch.grace", po::value<double>()->default_value(2.0, "2"),
      "s between SIGTERM and SIGKILL when stopping")(
      "launch.duration", po::value<double>()->default_value(0.0, "0"),
      "s, then stop everything (exit 0); 0: until Ctrl-C/SIGTERM or an exit")(
      "security.key_file", po::value<std::string>()->default_value(""),
      "key file given to the simulator and the controller as --security.key_file "
      "(authenticated commands, docs/lcm-interface.md); empty: none");
  for (const Slot& s : kSlots) {
    const std::string n = s.name;
    options.add_options()((n + ".run").c_str(), po::value<bool>()->default_value(s.run),
                          "start this process")(
        (n + ".program").c_str(), po::value<std::string>()->default_value(s.program),
        "program: a bare name is looked up beside evoloco-launch, a path relative to the "
        "current directory, then the project")((n + ".args").c_str(),
                                               po::value<std::string>()->default_value(s.args),
                                               "arguments, split at whitespace")(
        (n + ".on_exit").c_str(), po::value<std::string>()->default_value(s.on_exit),
        "when it exits: stop (stop the others), restart, ignore")(
        (n + ".max_restarts").c_str(), po::value<int>()->default_value(3),
        "restarts before an exit counts as a failure")((n + ".start_delay").c_str(),
                                                       po::value<double>()->default_value(0.0, "0"),
                                                       "s after the launcher starts");
  }
}

SupervisorOptions supervisor_options(const Config& cfg) {
  SupervisorOptions options;
  options.grace_s = cfg.get_in_range<double>("launch.grace", 0.0, 600.0);
  options.duration_s = cfg.get_in_range<double>("launch.duration", 0.0, 1e9);
  return options;
}

std::vector<ProcessSpec> launch_processes(const Config& cfg, const fs::path& bin,
                                          const fs::path& source_dir) {
  const auto expand = [&](const std::string& s) {
    std::string r = substitute(s, "${bin}", bin.string());
    r = substitute(r, "${build}", bin.parent_path().string());
    return substitute(r, "${source}", source_dir.string());
  };
  std::vector<ProcessSpec> specs;
  for (const Slot& s : kSlots) {
    const std::string n = s.name;
    const bool run = cfg.get<bool>(n + ".run") || (n == "spy" && cfg.get<bool>("spy"));
    if (!run) continue;
    ProcessSpec spec;
    spec.name = n;
    const std::string program = expand(cfg.get<std::string>(n + ".program"));
    if (program.empty()) cfg.fail(n + ".program", "is empty");
    fs::path path =
        program.find('/') == std::string::npos ? bin / program : resolve_project_path(program);
    if (!fs::exists(path))
      cfg.fail(n + ".program", "names no file (looked for " + path.string() + ")");
    spec.argv.push_back(path.string());
    std::istringstream words(expand(cfg.get<std::string>(n + ".args")));
    for (std::string w; words >> w;) spec.argv.push_back(w);
    if (const std::string key = cfg.get<std::string>("security.key_file");
        !key.empty() && (n == "simulator" || n == "controller")) {
      spec.argv.push_back("--security.key_file");
      spec.argv.push_back(cfg.get_path("security.key_file").string());
    }
    const std::string on_exit = cfg.get<std::string>(n + ".on_exit");
    if (on_exit == "stop") {
      spec.on_exit = ProcessSpec::OnExit::kStop;
    } else if (on_exit == "restart") {
      spec.on_exit = ProcessSpec::OnExit::kRestart;
    } else if (on_exit == "ignore") {
      spec.on_exit = ProcessSpec::OnExit::kIgnore;
    } else {
      cfg.fail(n + ".on_exit", "must be stop, restart or ignore");
    }
    spec.max_restarts = cfg.get_in_range<int>(n + ".max_restarts", 0, 1000);
    spec.start_delay_s = cfg.get_in_range<double>(n + ".start_delay", 0.0, 3600.0);
    specs.push_back(std::move(spec));
  }
  if (specs.empty()) cfg.fail("simulator.run", "no process to start (every NAME.run is false)");
  return specs;
}

}  // namespace evoloco
