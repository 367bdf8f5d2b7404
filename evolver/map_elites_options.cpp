#include "evolver/map_elites_options.h"

namespace evoloco {

void add_map_elites_options(po::options_description& options) {
  options.add_options()("map_elites.cells", po::value<int>()->default_value(180), "heading cells")(
      "map_elites.batch", po::value<int>()->default_value(256), "genomes per generation")(
      "map_elites.sigma_iso", po::value<double>()->default_value(0.01), "Iso+LineDD")(
      "map_elites.sigma_line", po::value<double>()->default_value(0.2), "Iso+LineDD")(
      "map_elites.bounds", po::value<std::string>()->default_value("-1 1"), "parameter range")(
      "map_elites.init_range", po::value<std::string>()->default_value("-0.1 0.1"),
      "range of random solutions")("map_elites.random_fraction",
                                   po::value<double>()->default_value(0.1),
                                   "random solutions until this share of cells is filled")(
      "map_elites.fitness_offset", po::value<double>()->default_value(-10),
      "QD score = sum of max(0, fitness - offset)");
}

MapElitesSettings map_elites_settings(const Config& cfg) {
  MapElitesSettings mes;
  mes.num_cells = cfg.get_in_range<int>("map_elites.cells", 1, 100000);
  mes.batch = cfg.get_in_range<int>("map_elites.batch", 1, 1000000);
  mes.sigma_iso = cfg.get_in_range<double>("map_elites.sigma_iso", 0.0, 100.0);
  mes.sigma_line = cfg.get_in_range<double>("map_elites.sigma_line", 0.0, 100.0);
  const auto bounds = cfg.get_numbers("map_elites.bounds", 2);
  const auto init = cfg.get_numbers("map_elites.init_range", 2);
  if (!(bounds[0] < bounds[1])) cfg.fail("map_elites.bounds", "must be 'lo hi' with lo < hi");
  if (!(init[0] <= init[1] && init[0] >= bounds[0] && init[1] <= bounds[1])) {
    cfg.fail("map_elites.init_range", "must be 'lo hi' within map_elites.bounds");
  }
  mes.lo = static_cast<float>(bounds[0]);
  mes.hi = static_cast<float>(bounds[1]);
  mes.init_lo = static_cast<float>(init[0]);
  mes.init_hi = static_cast<float>(init[1]);
  mes.random_fraction = cfg.get_in_range<double>("map_elites.random_fraction", 0.0, 1.0);
  mes.fitness_offset = cfg.get<double>("map_elites.fitness_offset");
  return mes;
}

}  // namespace evoloco
