#pragma once
// The behaviour descriptor: the heading theta = atan2(y, x) of the final displacement, binned
// into num_cells equal bins over [-pi, pi) (cell c covers [-pi + c d, -pi + (c+1) d), d = 2 pi / k;
// theta = +pi is the same direction as -pi and lands in cell 0). The desired body yaw for a
// heading is alpha = theta when x >= 0 and theta - pi when x < 0 (walk backwards to targets
// behind), wrapped to [-pi, pi].
namespace evoloco {

/// Wraps an angle to [-pi, pi).
double wrap_angle(double a);
int heading_cell(double heading_rad, int num_cells);
/// Centre of a cell's heading bin.
double cell_center_heading(int cell, int num_cells);
double desired_yaw(double x, double y);
/// desired_yaw(x, y) from its heading theta = atan2(y, x), already computed: the same number
/// without the second atan2.
double desired_yaw_of_heading(double x, double theta);

}  // namespace evoloco
