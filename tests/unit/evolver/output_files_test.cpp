// The evolver's output files: cells.csv (one row per cell), progress.csv (header once, rows
// appended on a resume), summary.json (every field, read back with nlohmann-json).
#include "evolver/output_files.h"

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/subprocess.h"

namespace evoloco {
namespace {

using testing::read_text;
using testing::ScratchDir;

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

MapElites three_cells() {
  MapElitesSettings s;
  s.num_cells = 3;
  MapElites me(s, 2);
  Elite& e = me.mutable_cells()[1];
  e.filled = true;
  e.fitness = 1.5;
  e.heading = 0.25;
  e.final_x = 3;
  e.final_y = 4;
  e.final_yaw = -0.5;
  e.params = {0.1f, -0.2f};
  return me;
}

TEST(OutputFiles, CellsCsvHasOneRowPerCellWithTheDistance) {
  ScratchDir dir("output_files_cells");
  write_cells_csv(dir.path() / "cells.csv", three_cells());
  const auto l = lines(read_text(dir.path() / "cells.csv"));
  ASSERT_EQ(l.size(), 4u);
  EXPECT_EQ(l[0], "cell,filled,fitness,heading_rad,final_x,final_y,final_yaw,distance");
  EXPECT_EQ(l[1].substr(0, 4), "0,0,");
  EXPECT_EQ(l[2], "1,1,1.5,0.25,3,4,-0.5,5");
  EXPECT_EQ(l[3].substr(0, 4), "2,0,");
}

TEST(OutputFiles, ProgressCsvWritesTheHeaderOnceAndAppendsOnResume) {
  ScratchDir dir("output_files_progress");
  const auto path = dir.path() / "progress.csv";
  {
    ProgressCsv csv(path, false);
    csv.add({1.0, 10, 1000, 1, 2e6, 2, 3.5, 1.25, 2.0, 1.0});
  }
  {
    ProgressCsv csv(path, true);  // a resumed run keeps the rows
    csv.add({2.0, 20, 2000, 1, 2e6, 3, 4.5, 1.5, 2.5, 1.5});
  }
  const auto l = lines(read_text(path));
  ASSERT_EQ(l.size(), 3u);
  EXPECT_EQ(l[0],
            "elapsed_s,evaluations,steps,invalid,steps_per_s,coverage,qd_score,best_fitness,"
            "best_distance,median_distance");
  EXPECT_EQ(l[1], "1.000,10,1000,1,2e+06,2,3.500000,1.250000,2.000000,1.000000");
  EXPECT_EQ(l[2].substr(0, 10), "2.000,20,2");
  {
    ProgressCsv csv(path, false);  // a new run starts the file again
  }
  EXPECT_EQ(lines(read_text(path)).size(), 1u);
}

TEST(OutputFiles, SummaryJsonHoldsEveryFigure) {
  ScratchDir dir("output_files_summary");
  Summary s;
  s.gait = "trot";
  s.seed = 7;
  s.threads = 2;
  s.ranks = 3;
  s.comm = {100, 200, 4, 0.5};
  s.counters.evaluations = 1000;
  s.counters.steps = 50000;
  s.counters.invalid = 3;
  s.counters.wall_s = 2.0;
  s.counters.generation = 4;
  s.counters.session_batches = 4;
  s.counters.eval_s = 1.0;
  s.counters.rank_evaluations = {500, 300, 200};
  s.coverage = 5;
  s.num_cells = 6;
  s.qd_score = 12.5;
  s.best_fitness = 2.25;
  s.best_distance = 3.5;
  s.median_distance = 1.5;
  s.cells_over_1m = 4;
  s.robust_episodes = 8;
  s.archive_id = "abc";
  s.resumed = true;
  write_summary_json(dir.path() / "summary.json", s);
  const auto j = nlohmann::json::parse(read_text(dir.path() / "summary.json"));
  EXPECT_EQ(j.at("gait"), "trot");
  EXPECT_EQ(j.at("seed"), 7);
  EXPECT_EQ(j.at("ranks"), 3);
  EXPECT_EQ(j.at("threads"), 2);
  EXPECT_EQ(j.at("evaluations"), 1000);
  EXPECT_EQ(j.at("rank_evaluations"), nlohmann::json({500, 300, 200}));
  EXPECT_EQ(j.at("invalid"), 3);
  EXPECT_EQ(j.at("steps"), 50000);
  EXPECT_DOUBLE_EQ(j.at("wall_s").get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(j.at("steps_per_s").get<double>(), 25000.0);
  EXPECT_DOUBLE_EQ(j.at("episodes_per_s").get<double>(), 500.0);
  EXPECT_EQ(j.at("robust_episodes"), 8);
  EXPECT_EQ(j.at("coverage"), 5);
  EXPECT_EQ(j.at("num_cells"), 6);
  EXPECT_DOUBLE_EQ(j.at("qd_score").get<double>(), 12.5);
  EXPECT_EQ(j.at("cells_over_1m"), 4);
  EXPECT_EQ(j.at("generations"), 4);
  EXPECT_EQ(j.at("resumed"), true);
  EXPECT_EQ(j.at("archive_id"), "abc");
  const auto& session = j.at("session");
  EXPECT_EQ(session.at("bytes_sent"), 100);
  EXPECT_EQ(session.at("messages"), 4);
  EXPECT_DOUBLE_EQ(session.at("bytes_per_batch").get<double>(), 75.0);
  EXPECT_DOUBLE_EQ(session.at("eval_s_per_batch").get<double>(), 0.25);
}

TEST(OutputFiles, AnUnwritableFolderIsNamedInTheError) {
  try {
    write_cells_csv("/nonexistent-dir/cells.csv", three_cells());
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/cells.csv"), std::string::npos);
  }
}

}  // namespace
}  // namespace evoloco
