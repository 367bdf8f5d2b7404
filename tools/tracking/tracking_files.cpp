#include "tools/tracking/tracking_files.h"

#include <cstdio>
#include <fstream>

namespace evoloco {

namespace {

// 6 significant digits, the precision the document was always written with.
double six_digits(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", v);
  return std::strtod(text, nullptr);
}

}  // namespace

nlohmann::ordered_json tracking_json(const TrackingRun& run, const TrackingSummary& s,
                                     const std::vector<CellTracking>& results) {
  nlohmann::ordered_json doc = {
      {"archive", run.archive},
      {"archive_id", run.archive_id},
      {"gait", run.gait},
      {"loop", run.closed_loop ? "closed" : "open"},
      {"walk_s", six_digits(run.walk_s)},
      {"cells", s.cells},
      {"tracked", s.tracked},
      {"median_position_error_ratio", six_digits(s.median_position_error_ratio)},
      {"median_heading_error_deg", six_digits(s.median_heading_error_deg)},
      {"compute_p50_us", six_digits(s.compute_p50_us)},
      {"compute_p99_us", six_digits(s.compute_p99_us)},
      {"per_cell", nlohmann::ordered_json::array()}};
  for (const auto& r : results) {
    doc["per_cell"].push_back({{"cell", r.cell},
                               {"fell", r.fell},
                               {"walked_s", six_digits(r.walked_s)},
                               {"srbd_x", six_digits(r.srbd_x)},
                               {"srbd_y", six_digits(r.srbd_y)},
                               {"robot_x", six_digits(r.robot_x)},
                               {"robot_y", six_digits(r.robot_y)},
                               {"position_error_ratio", six_digits(r.position_error_ratio)},
                               {"heading_error_deg", six_digits(r.heading_error_deg)},
                               {"mean_wbik_residual_m", six_digits(r.mean_wbik_residual_m)},
                               {"compute_p50_us", six_digits(r.compute_p50_us)},
                               {"compute_p99_us", six_digits(r.compute_p99_us)}});
  }
  return doc;
}

void write_traces(const std::filesystem::path& dir, const std::vector<CellTracking>& results) {
  std::filesystem::create_directories(dir);
  for (const auto& r : results) {
    char name[32];
    std::snprintf(name, sizeof name, "cell_%03d.csv", r.cell);
    std::ofstream f(dir / name);
    f << "t_s,ref_x,ref_y,ref_z,ref_roll,ref_pitch,ref_yaw,robot_x,robot_y,robot_z,robot_roll,"
         "robot_pitch,robot_yaw,d_t_s,d_com_x,d_com_y,d_com_z,d_vel_x,d_vel_y,d_vel_z,d_rot_x,"
         "d_rot_y,d_rot_z,d_angvel_x,d_angvel_y,d_angvel_z,d_foot_xy_max,d_foot_z_max\n";
    for (const auto& row : r.trace) {
      f << row.t_s;
      for (const auto* v : {&row.ref_pos, &row.ref_rpy, &row.robot_pos, &row.robot_rpy})
        f << ',' << (*v)[0] << ',' << (*v)[1] << ',' << (*v)[2];
      const ResyncDifference& d = row.difference;
      f << ',' << d.t_s;
      for (const auto* v : {&d.com_pos, &d.com_vel, &d.rotation, &d.angvel})
        f << ',' << (*v)[0] << ',' << (*v)[1] << ',' << (*v)[2];
      f << ',' << d.stance_foot_xy_max << ',' << d.stance_foot_z_max << '\n';
    }
  }
}

}  // namespace evoloco
