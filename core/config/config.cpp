#include "core/config/config.h"

#include "core/config/option_error_text.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <iostream>

#ifndef EVOLOCO_SOURCE_DIR
#define EVOLOCO_SOURCE_DIR "."
#endif

namespace evoloco {
namespace fs = std::filesystem;

namespace {

// Line of "key = ..." for INI option "section.key" in file, 0 when not found.
int find_line(const fs::path& file, const std::string& option) {
  std::ifstream in(file);
  std::string section, line;
  const auto dot = option.rfind('.');
  const std::string want_section = dot == std::string::npos ? "" : option.substr(0, dot);
  const std::string want_key = dot == std::string::npos ? option : option.substr(dot + 1);
  for (int n = 1; std::getline(in, line); ++n) {
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#' || line[first] == ';') continue;
    if (line[first] == '[') {
      section = line.substr(first + 1, line.find(']') - first - 1);
      continue;
    }
    const auto eq = line.find('=');
    if (eq == std::string::npos) continue;
    std::string key = line.substr(first, eq - first);
    key.erase(key.find_last_not_of(" \t") + 1);
    if (section == want_section && key == want_key) return n;
  }
  return 0;
}

std::string any_to_text(const boost::any& value) {
  if (value.empty()) return "";
  if (auto p = boost::any_cast<std::string>(&value)) return *p;
  if (auto p = boost::any_cast<double>(&value)) {
    // The shortest text that reads back as the same double: the effective text is recorded in
    // archives and parsed again by the controller, which must run the evolver's very model.
    char text[32];
    const auto end = std::to_chars(text, text + sizeof text, *p).ptr;
    return std::string(text, end);
  }
  if (auto p = boost::any_cast<int>(&value)) return std::to_string(*p);
  if (auto p = boost::any_cast<int64_t>(&value)) return std::to_string(*p);
  if (auto p = boost::any_cast<unsigned>(&value)) return std::to_string(*p);
  if (auto p = boost::any_cast<uint64_t>(&value)) return std::to_string(*p);
  if (auto p = boost::any_cast<bool>(&value)) return *p ? "true" : "false";
  return "?";
}

}  // namespace

fs::path resolve_project_path(const fs::path& path) {
  if (path.empty() || path.is_absolute() || fs::exists(path)) return path;
  const fs::path in_source = fs::path(EVOLOCO_SOURCE_DIR) / path;
  return fs::exists(in_source) ? in_source : path;
}

Config::Config(std::string program, std::string summary, std::string default_config)
    : program_(std::move(program)),
      summary_(std::move(summary)),
      default_config_(std::move(default_config)),
      options_("Options (INI key section.key = --section.key; the command line wins)") {}

bool Config::parse(int argc, const char* const argv[]) {
  po::options_description generic("General");
  generic.add_options()("help,h", "print this help and exit")(
      "config", po::value<std::string>(),
      default_config_.empty()
          ? "INI file with the options below"
          : ("INI file with the options below (default " + default_config_ + ")").c_str());
  po::options_description all;
  all.add(generic).add(options_);

  // Abbreviation guessing off: "--control.rat" must not silently mean "--control.rate".
  const int style = po::command_line_style::default_style & ~po::command_line_style::allow_guessing;
  po::parsed_options cmdline(&all);
  try {
    cmdline = po::command_line_parser(argc, argv).options(all).style(style).run();
    po::store(cmdline, vm_);  // first store wins: the command line beats the file
  } catch (const po::error& e) {
    throw ConfigError(std::string("on the command line: ") + option_error_text(e) +
                      " (see --help)");
  }
  for (const auto& opt : cmdline.options) origins_[opt.string_key] = "command line";

  if (vm_.count("help")) {
    std::cout << program_ << " - " << summary_ << "\n\nUsage: " << program_
              << " [--config FILE] [--section.key VALUE ...]\n\n"
              << all << std::endl;
    return false;
  }

  std::string file = vm_.count("config") ? vm_["config"].as<std::string>() : default_config_;
  if (!file.empty()) {
    config_file_ = vm_.count("config") ? fs::path(file) : resolve_project_path(file);
    std::ifstream in(config_file_);
    if (!in) {
      throw ConfigError(std::string("config file '") + config_file_.string() +
                        "' cannot be read (missing or no permission)");
    }
    po::parsed_options parsed(&options_);
    try {
      parsed = po::parse_config_file(in, options_, /*allow_unregistered=*/false);
    } catch (const po::error& e) {
      std::string key;
      if (auto* u = dynamic_cast<const po::unknown_option*>(&e)) key = u->get_option_name();
      const int line = key.empty() ? 0 : find_line(config_file_, key);
      throw ConfigError(std::string("in ") + config_file_.string() +
                        (line ? ":" + std::to_string(line) : "") + ": " + option_error_text(e));
    }
    for (const auto& opt : parsed.options) {
      if (origins_.count(opt.string_key)) continue;  // overridden on the command line
      const int line = find_line(config_file_, opt.string_key);
      origins_[opt.string_key] = config_file_.string() + (line ? ":" + std::to_string(line) : "");
    }
    try {
      po::store(parsed, vm_);
    } catch (const po::error& e) {
      const std::string text = option_error_text(e);
      std::string where = config_file_.string();
      for (const auto& opt : parsed.options) {
        if (text.find("'" + opt.string_key + "'") != std::string::npos ||
            text.find("--" + opt.string_key) != std::string::npos) {
          where = origin(opt.string_key);
          break;
        }
      }
      throw ConfigError(std::string("in ") + where + ": " + text);
    }
  }
  try {
    po::notify(vm_);
  } catch (const po::error& e) {
    throw ConfigError(option_error_text(e) +
                      (config_file_.empty() ? "" : " (config " + config_file_.string() + ")"));
  }
  return true;
}

void Config::parse_ini_text(const std::string& text, const std::string& source,
                            const std::vector<std::string>& overrides, bool allow_unknown) {
  std::vector<const char*> argv{program_.c_str()};
  for (const auto& o : overrides) argv.push_back(o.c_str());
  po::parsed_options cmdline(&options_);
  try {
    cmdline =
        po::command_line_parser(static_cast<int>(argv.size()), argv.data())
            .options(options_)
            .style(po::command_line_style::default_style & ~po::command_line_style::allow_guessing)
            .run();
    po::store(cmdline, vm_);
  } catch (const po::error& e) {
    throw ConfigError(std::string("override for ") + source + ": " + option_error_text(e));
  }
  for (const auto& opt : cmdline.options) origins_[opt.string_key] = "override";
  std::istringstream in(text);
  try {
    const po::parsed_options parsed = po::parse_config_file(in, options_, allow_unknown);
    for (const auto& opt : parsed.options) {
      if (!origins_.count(opt.string_key) && !opt.unregistered) origins_[opt.string_key] = source;
    }
    po::store(parsed, vm_);
    po::notify(vm_);
  } catch (const po::error& e) {
    throw ConfigError(std::string("in ") + source + ": " + option_error_text(e));
  }
}

std::string Config::origin(const std::string& key) const {
  const auto it = origins_.find(key);
  if (it != origins_.end()) return it->second;
  return vm_.count(key) ? "default" : "not set";
}

std::string Config::value_text(const std::string& key) const {
  if (!vm_.count(key)) return "";
  return any_to_text(vm_[key].value());
}

void Config::fail(const std::string& key, const std::string& message) const {
  throw ConfigError(std::string("option '") + key + "' = '" + value_text(key) + "' (" +
                    origin(key) + ") " + message);
}

std::vector<double> Config::get_numbers(const std::string& key, int expected_size) const {
  std::istringstream in(get<std::string>(key));
  std::vector<double> values;
  std::string token;
  while (in >> token) {
    size_t used = 0;
    double v = 0;
    try {
      v = std::stod(token, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != token.size() || !std::isfinite(v)) fail(key, "has '" + token + "', not a number");
    values.push_back(v);
  }
  if (expected_size >= 0 && static_cast<int>(values.size()) != expected_size) {
    fail(key, "must hold " + std::to_string(expected_size) + " numbers, has " +
                  std::to_string(values.size()));
  }
  return values;
}

fs::path Config::get_path(const std::string& key) const {
  const fs::path p = get<std::string>(key);
  if (p.is_absolute()) return p;
  const std::string from = origin(key);
  if (from != "command line" && from != "default" && !config_file_.empty()) {
    return config_file_.parent_path() / p;
  }
  return resolve_project_path(p);
}

std::string Config::effective_text() const {
  std::ostringstream out;
  std::string section = "\x01";
  // Keys without a section first: after a [section] header they would land in it.
  std::vector<std::pair<std::string, const po::variable_value*>> keys;
  for (const auto& [key, value] : vm_) {
    if (key != "help" && key != "config" && key.find('.') == std::string::npos) {
      keys.emplace_back(key, &value);
    }
  }
  for (const auto& [key, value] : vm_) {
    if (key.find('.') != std::string::npos) keys.emplace_back(key, &value);
  }
  for (const auto& [key, value] : keys) {
    const auto dot = key.rfind('.');
    const std::string sec = dot == std::string::npos ? "" : key.substr(0, dot);
    if (sec != section) {
      section = sec;
      if (!sec.empty()) out << "[" << sec << "]\n";
    }
    out << key.substr(dot == std::string::npos ? 0 : dot + 1) << " = "
        << any_to_text(value->value()) << "\n";
  }
  return out.str();
}

}  // namespace evoloco
