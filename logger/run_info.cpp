#include "logger/run_info.h"

#include <unistd.h>

#include <boost/version.hpp>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "core/transport/lcm_bus.h"

#ifndef EVOLOCO_VERSION
#define EVOLOCO_VERSION "unknown"
#endif
#ifndef EVOLOCO_GIT_REVISION
#define EVOLOCO_GIT_REVISION "unknown"
#endif

namespace evoloco {

std::string evoloco_version() {
  return std::string(EVOLOCO_VERSION) + " (git " + EVOLOCO_GIT_REVISION + ")";
}

run_info_t make_run_info(const std::string& process, int argc, const char* const argv[]) {
  run_info_t info{};
  info.utime = wall_utime();
  info.seq = 0;
  info.process = process;
  info.version = evoloco_version();
  info.num_entries = 0;
  char host[256] = {};
  gethostname(host, sizeof host - 1);
  set_entry(info, "hostname", host);
  set_entry(info, "pid", std::to_string(getpid()));
  std::string cmd;
  for (int i = 0; i < argc; ++i) {
    if (i) cmd += ' ';
    cmd += argv[i];
  }
  set_entry(info, "command_line", cmd);
  set_entry(info, "version.evoloco", evoloco_version());
  set_entry(info, "version.boost",
            std::to_string(BOOST_VERSION / 100000) + "." +
                std::to_string(BOOST_VERSION / 100 % 1000) + "." +
                std::to_string(BOOST_VERSION % 100));
#ifdef EVOLOCO_LCM_VERSION
  set_entry(info, "version.lcm", EVOLOCO_LCM_VERSION);
#endif
  set_entry(info, "version.compiler", __VERSION__);
  return info;
}

bool set_entry(run_info_t& info, const std::string& key, const std::string& value) {
  for (size_t i = 0; i < info.keys.size(); ++i) {
    if (info.keys[i] == key) {
      if (info.values[i] == value) return false;
      info.values[i] = value;
      return true;
    }
  }
  info.keys.push_back(key);
  info.values.push_back(value);
  info.num_entries = static_cast<int32_t>(info.keys.size());
  return true;
}

bool merge_process_run_info(run_info_t& info, const run_info_t& other) {
  const std::string prefix = (other.process.empty() ? "unknown" : other.process) + "/";
  bool changed = set_entry(info, prefix + "version", other.version);
  for (size_t i = 0; i < other.keys.size() && i < other.values.size(); ++i) {
    changed = set_entry(info, prefix + other.keys[i], other.values[i]) || changed;
  }
  return changed;
}

std::string entry(const run_info_t& info, const std::string& key) {
  for (size_t i = 0; i < info.keys.size(); ++i) {
    if (info.keys[i] == key) return info.values[i];
  }
  return "";
}

void add_config_file(run_info_t& info, const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read config file '" + path.string() + "'");
  std::ostringstream text;
  text << in.rdbuf();
  set_entry(info, "config:" + path.string(), text.str());
}

}  // namespace evoloco
