// evoloco-robot-model: loads a robot description and prints the joints, the leg chains and the
// SRBD parameters derived from the URDF at the nominal stance.
#include <cstdio>

#include "core/config/config.h"
#include "core/robot/robot_model.h"

int main(int argc, char** argv) {
  return evoloco::run_main("evoloco-robot-model", [&] {
    evoloco::Config cfg("evoloco-robot-model",
                        "prints the robot's joints, legs and the SRBD parameters derived from "
                        "its URDF at the nominal stance");
    cfg.options().add_options()(
        "robot", evoloco::po::value<std::string>()->default_value("config/robots/anymal.ini"),
        "robot description file (INI with robot.urdf, robot.trunk, robot.feet, robot.nominal_q)");
    if (!cfg.parse(argc, argv)) return 0;
    const auto robot =
        evoloco::RobotModel::load(evoloco::resolve_project_path(cfg.get_path("robot")));

    std::printf("robot %s from %s\n", robot.name().c_str(), robot.urdf_path().c_str());
    std::printf("%d joints, %d legs (trunk '%s')\n\n", robot.num_joints(), robot.num_legs(),
                robot.trunk_link().c_str());
    std::printf("  #  joint        leg  lower   upper   vel    effort  nominal\n");
    for (int i = 0; i < robot.num_joints(); ++i) {
      const auto& j = robot.joints()[i];
      std::printf("  %-2d %-12s %-3d %7.3f %7.3f %6.1f %6.1f %8.3f\n", i, j.name.c_str(), j.leg,
                  j.lower, j.upper, j.velocity_limit, j.effort_limit, robot.nominal_q()[i]);
    }
    const auto p = robot.srbd_parameters();
    const auto feet = robot.foot_positions_body(robot.nominal_q());
    std::printf("\nSRBD parameters at the nominal stance\n");
    std::printf("  mass             %.3f kg\n", p.mass);
    std::printf("  COM (body)       %+.4f %+.4f %+.4f m from the trunk origin\n", p.com_body.x(),
                p.com_body.y(), p.com_body.z());
    std::printf("  inertia at COM   [%.4f %.4f %.4f; %.4f %.4f %.4f; %.4f %.4f %.4f] kg m^2\n",
                p.inertia_com(0, 0), p.inertia_com(0, 1), p.inertia_com(0, 2), p.inertia_com(1, 0),
                p.inertia_com(1, 1), p.inertia_com(1, 2), p.inertia_com(2, 0), p.inertia_com(2, 1),
                p.inertia_com(2, 2));
    std::printf("  base height      %.4f m (trunk origin above flat ground)\n", p.base_height);
    std::printf("  feet (body frame, trunk origin; centre / contact point):\n");
    for (int i = 0; i < robot.num_legs(); ++i) {
      std::printf("    %-8s %+.4f %+.4f %+.4f   %+.4f %+.4f %+.4f m\n",
                  robot.legs()[i].foot_link.c_str(), feet[i].x(), feet[i].y(), feet[i].z(),
                  p.feet_body[i].x(), p.feet_body[i].y(), p.feet_body[i].z());
    }
    return 0;
  });
}
