#include "core/srbd/descriptor.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace evoloco {

double wrap_angle(double a) {
  const double two_pi = 2 * std::numbers::pi;
  a = std::fmod(a + std::numbers::pi, two_pi);
  if (a < 0) a += two_pi;
  return a - std::numbers::pi;
}

int heading_cell(double heading_rad, int num_cells) {
  if (heading_rad >= std::numbers::pi) return 0;  // +pi is the direction of -pi
  const double d = 2 * std::numbers::pi / num_cells;
  const int c = static_cast<int>(std::floor((heading_rad + std::numbers::pi) / d));
  return std::clamp(c, 0, num_cells - 1);  // rounding just below +pi stays in the last cell
}

double cell_center_heading(int cell, int num_cells) {
  const double d = 2 * std::numbers::pi / num_cells;
  return -std::numbers::pi + (cell + 0.5) * d;
}

double desired_yaw(double x, double y) {
  return desired_yaw_of_heading(x, std::atan2(y, x));
}

double desired_yaw_of_heading(double x, double theta) {
  return x >= 0 ? theta : wrap_angle(theta - std::numbers::pi);
}

}  // namespace evoloco
