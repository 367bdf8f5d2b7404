#pragma once
// Program configuration: INI files (Boost.Program_options) plus command-line overrides.
//
//   Config cfg("evoloco-simulator", "The ODE robot simulator.");
//   cfg.options().add_options()("physics.dt", po::value<double>()->default_value(0.001), "s");
//   if (!cfg.parse(argc, argv)) return 0;          // --help printed
//   const double dt = cfg.get_in_range<double>("physics.dt", 1e-5, 0.1);
//
// The command line wins over the file. Unknown keys, bad values and a missing file throw
// ConfigError with a text naming the key, the value and where it came from (file:line).
#include <boost/program_options.hpp>

#include <filesystem>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace evoloco {

namespace po = boost::program_options;

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Config {
 public:
  /// default_config: file read when --config is not given ("" for none); relative paths are
  /// resolved against the current directory, then the project's source directory.
  Config(std::string program, std::string summary, std::string default_config = "");

  /// Add the program's own options here (INI key "section.key" = option "--section.key").
  po::options_description& options() { return options_; }

  /// Parses argv and the config file. Returns false when --help was printed (exit 0).
  bool parse(int argc, const char* const argv[]);

  /// Parses INI text instead (e.g. the configuration recorded in an archive): `overrides` are
  /// "--key value" pairs that win over the text; unknown keys are ignored when allow_unknown.
  /// Errors name `source`.
  void parse_ini_text(const std::string& text, const std::string& source,
                      const std::vector<std::string>& overrides = {}, bool allow_unknown = true);

  bool has(const std::string& key) const { return vm_.count(key) > 0; }

  template <class T>
  T get(const std::string& key) const {
    if (!vm_.count(key)) fail(key, "is required but not set");
    return vm_[key].as<T>();
  }

  /// A number within [lo, hi]; otherwise ConfigError naming key, value, origin and the range.
  template <class T>
  T get_in_range(const std::string& key, T lo, T hi) const {
    const T value = get<T>(key);
    if (!(value >= lo && value <= hi)) {
      std::ostringstream range;
      range << "must be within [" << lo << ", " << hi << "]";
      fail(key, range.str());
    }
    return value;
  }

  /// A whitespace-separated list of numbers, e.g. "0 0.4 -0.8"; expected_size < 0: any size.
  std::vector<double> get_numbers(const std::string& key, int expected_size = -1) const;

  /// A path: relative paths are resolved against the file the key came from (or the current
  /// directory for the command line and defaults). Does not check existence.
  std::filesystem::path get_path(const std::string& key) const;

  /// Where a key's value came from: "FILE:LINE", "command line" or "default".
  std::string origin(const std::string& key) const;

  /// The value as text, for messages.
  std::string value_text(const std::string& key) const;

  /// Throws ConfigError "option 'key' = 'value' (origin) MESSAGE" (run_main adds the program).
  [[noreturn]] void fail(const std::string& key, const std::string& message) const;

  /// The effective configuration as INI text (recorded in archives and logs).
  std::string effective_text() const;

  /// The config file in use, empty when none.
  const std::filesystem::path& config_file() const { return config_file_; }
  const std::string& program() const { return program_; }
  const po::variables_map& variables() const { return vm_; }

 private:
  std::string program_;
  std::string summary_;
  std::string default_config_;
  po::options_description options_;
  po::variables_map vm_;
  std::filesystem::path config_file_;
  std::map<std::string, std::string> origins_;  ///< key -> "file:line" or "command line"
};

/// Resolves a project file: as given when it exists, else relative to the project's source
/// directory (so programs run from any directory find config/...). Returns the given path when
/// neither exists, so the caller's error names what the user wrote.
std::filesystem::path resolve_project_path(const std::filesystem::path& path);

/// Runs a program's body, turning exceptions into "PROGRAM: error: TEXT" and exit code 2.
template <class Body>
int run_main(const char* program, Body&& body) {
  try {
    return body();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: error: %s\n", program, e.what());
    return 2;
  }
}

}  // namespace evoloco
