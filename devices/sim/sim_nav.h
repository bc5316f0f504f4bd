// Navigation settings for a simulated robot: its acceleration limits and footprint, padded.
#pragma once

#include "plan/navigator.h"
#include "sim/world.h"

namespace waymark::sim {

/// Footprint padding around the robot's radius: lethal cells stand for obstacles anywhere
/// inside them, and the laser sees a box corner late.
constexpr double kFootprintPadding = 0.10;  // m

inline plan::NavigatorParams navigatorParamsFor(const World& world) {
  plan::NavigatorParams np;
  np.dwa.acc_vel_mps2 = world.robot.accel_mps2;
  np.dwa.acc_rot_radps2 = world.robot.rot_accel_dps2 * M_PI / 180;
  np.costmap.footprint_radius_m = world.robot.radius_m + kFootprintPadding;
  np.costmap.robot_radius_m = world.robot.radius_m;
  return np;
}

}  // namespace waymark::sim
