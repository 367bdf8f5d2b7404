// Fuzz target: the INI/config parser (core/config/config.*) with the option sets that live in
// the libraries (SRBD setup, MAP-Elites, LCM bus), along the two ways a text arrives:
//  1. as a config file: Config::parse(--config FILE), then the readers that check the keys;
//  2. as an archive's recorded configuration, the controller's way: Config::parse_ini_text with
//     robot.description overridden, srbd_setup(), and the SRBD world built from it.
// Their errors (ConfigError, RobotModelError: std::runtime_error; std::invalid_argument) are the
// expected outcome of bad text; any other exception is a finding. The effective text of a parsed
// configuration (what an archive records) must parse again to the same values.
#include <boost/any.hpp>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <typeinfo>

#include "core/config/config.h"
#include "core/srbd/srbd_config.h"
#include "core/transport/lcm_bus.h"
#include "evolver/map_elites_options.h"
#include "fuzz_support.h"

namespace {

void add_options(evoloco::Config& cfg) {
  evoloco::add_srbd_options(cfg.options());
  evoloco::add_map_elites_options(cfg.options());
  evoloco::add_bus_options(cfg.options());
}

bool same_value(const boost::any& a, const boost::any& b) {
  if (a.type() != b.type()) return false;
  if (auto p = boost::any_cast<double>(&a)) return *p == boost::any_cast<double>(b);
  if (auto p = boost::any_cast<int>(&a)) return *p == boost::any_cast<int>(b);
  if (auto p = boost::any_cast<int64_t>(&a)) return *p == boost::any_cast<int64_t>(b);
  if (auto p = boost::any_cast<uint64_t>(&a)) return *p == boost::any_cast<uint64_t>(b);
  if (auto p = boost::any_cast<bool>(&a)) return *p == boost::any_cast<bool>(b);
  if (auto p = boost::any_cast<std::string>(&a)) return *p == boost::any_cast<std::string>(b);
  return false;  // a type the config cannot print back
}

// The configuration recorded in an archive must read back as itself.
void check_round_trip(const evoloco::Config& cfg) {
  const std::string text = cfg.effective_text();
  evoloco::Config again("fuzz", "round trip");
  add_options(again);
  try {
    again.parse_ini_text(text, "effective text", {}, /*allow_unknown=*/false);
  } catch (const evoloco::ConfigError& e) {
    EVOLOCO_FUZZ_CHECK(false, "the effective text does not parse again: %s\n%s", e.what(),
                       text.c_str());
  }
  for (const auto& [key, value] : cfg.variables()) {
    if (key == "config" || key == "help") continue;  // program options, not configuration
    EVOLOCO_FUZZ_CHECK(again.has(key), "key %s lost in the effective text", key.c_str());
    EVOLOCO_FUZZ_CHECK(same_value(value.value(), again.variables()[key].value()),
                       "key %s = '%s' reads back as '%s'", key.c_str(), cfg.value_text(key).c_str(),
                       again.value_text(key).c_str());
  }
}

template <class Body>
void expecting_config_errors(Body&& body) {
  try {
    body();
  } catch (const std::runtime_error&) {     // ConfigError, RobotModelError
  } catch (const std::invalid_argument&) {  // Gait, SRBD model
  } catch (const std::exception& e) {
    EVOLOCO_FUZZ_CHECK(false, "unexpected %s: %s", typeid(e).name(), e.what());
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  // 1. A config file.
  const std::string file = evoloco::fuzz::write_scratch("input.ini", data, size).string();
  expecting_config_errors([&] {
    evoloco::Config cfg("fuzz", "config file");
    add_options(cfg);
    const char* argv[] = {"fuzz", "--config", file.c_str()};
    if (!cfg.parse(3, argv)) return;
    for (const auto& [key, value] : cfg.variables()) {
      (void)cfg.origin(key);
      (void)cfg.value_text(key);
    }
    check_round_trip(cfg);
    (void)evoloco::map_elites_settings(cfg);
    (void)evoloco::srbd_setup(cfg);
  });
  // 2. An archive's configuration text, read by the controller.
  expecting_config_errors([&] {
    evoloco::Config cfg("fuzz", "archive configuration");
    add_options(cfg);
    cfg.parse_ini_text(text, "archive fuzz",
                       {"--robot.description", EVOLOCO_SOURCE_DIR "/config/robots/anymal.ini"});
    check_round_trip(cfg);
    const evoloco::SrbdSetup setup = evoloco::srbd_setup(cfg);
    const evoloco::SrbdWorld world(setup);
  });
  return 0;
}
