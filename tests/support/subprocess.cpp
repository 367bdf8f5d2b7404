#include "tests/support/subprocess.h"

#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>

#include <lcm/lcm-cpp.hpp>

namespace evoloco::testing {
namespace fs = std::filesystem;

fs::path bin_path(const std::string& program) {
  const char* dir = std::getenv("EVOLOCO_BIN_DIR");
  const fs::path p = fs::path(dir ? dir : EVOLOCO_TEST_BIN_DIR) / program;
  if (!fs::exists(p)) throw std::runtime_error("program '" + p.string() + "' is not built");
  return p;
}

fs::path source_path(const std::string& relative) {
  return fs::path(EVOLOCO_TEST_SOURCE_DIR) / relative;
}

ScratchDir::ScratchDir(const std::string& tag) {
  std::random_device rd;
  path_ = fs::temp_directory_path() /
          ("evoloco-" + tag + "-" + std::to_string(getpid()) + "-" + std::to_string(rd()));
  fs::create_directories(path_);
}

ScratchDir::~ScratchDir() {
  std::error_code ec;
  if (!std::getenv("EVOLOCO_KEEP_SCRATCH")) fs::remove_all(path_, ec);
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

bool udpm_available() {
  lcm::LCM probe("udpm://239.255.76.67:7667?ttl=0");
  return probe.good();
}

}  // namespace evoloco::testing
