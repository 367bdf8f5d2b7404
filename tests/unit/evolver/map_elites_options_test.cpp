// The [map_elites] keys: defaults, values read into MapElitesSettings, errors naming the key.
#include "evolver/map_elites_options.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace evoloco {
namespace {

MapElitesSettings parse(std::vector<std::string> args) {
  args.insert(args.begin(), "test");
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  Config cfg("test", "map_elites options");
  add_map_elites_options(cfg.options());
  cfg.parse(static_cast<int>(argv.size()), argv.data());
  return map_elites_settings(cfg);
}

std::string error_of(std::vector<std::string> args) {
  try {
    parse(std::move(args));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(MapElitesOptions, DefaultsAreTheSettingsDefaults) {
  const MapElitesSettings s = parse({});
  const MapElitesSettings d;
  EXPECT_EQ(s.num_cells, d.num_cells);
  EXPECT_EQ(s.batch, d.batch);
  EXPECT_EQ(s.sigma_iso, d.sigma_iso);
  EXPECT_EQ(s.sigma_line, d.sigma_line);
  EXPECT_EQ(s.lo, d.lo);
  EXPECT_EQ(s.hi, d.hi);
  EXPECT_EQ(s.init_lo, d.init_lo);
  EXPECT_EQ(s.init_hi, d.init_hi);
  EXPECT_EQ(s.random_fraction, d.random_fraction);
  EXPECT_EQ(s.fitness_offset, d.fitness_offset);
}

TEST(MapElitesOptions, ValuesAreRead) {
  const MapElitesSettings s =
      parse({"--map_elites.cells=36", "--map_elites.batch=64", "--map_elites.bounds=-2 2",
             "--map_elites.init_range=-0.5 0.5", "--map_elites.fitness_offset=-3"});
  EXPECT_EQ(s.num_cells, 36);
  EXPECT_EQ(s.batch, 64);
  EXPECT_EQ(s.lo, -2.0f);
  EXPECT_EQ(s.hi, 2.0f);
  EXPECT_EQ(s.init_lo, -0.5f);
  EXPECT_EQ(s.init_hi, 0.5f);
  EXPECT_EQ(s.fitness_offset, -3.0);
}

TEST(MapElitesOptions, BadValuesNameTheKey) {
  EXPECT_NE(error_of({"--map_elites.cells=0"}).find("map_elites.cells"), std::string::npos);
  EXPECT_NE(error_of({"--map_elites.bounds=1 -1"}).find("lo < hi"), std::string::npos);
  EXPECT_NE(error_of({"--map_elites.init_range=-3 0"}).find("map_elites.init_range"),
            std::string::npos);
  EXPECT_NE(error_of({"--map_elites.random_fraction=1.5"}).find("map_elites.random_fraction"),
            std::string::npos);
  EXPECT_NE(error_of({"--map_elites.bounds=1"}).find("map_elites.bounds"), std::string::npos);
}

}  // namespace
}  // namespace evoloco
