// Internal to the console's controller (split over several files): a small helper. Not part of
// the controller's interface.
#pragma once

#include <algorithm>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <thread>

#include "console/console_controller.h"

namespace waymark::console {

/// The planar part of a sensor mount (x, y, yaw).
inline loc::Pose2D mountPose2D(const loc::Mount& m) {
  return {m.x, m.y, m.yaw_deg * M_PI / 180};
}

}  // namespace waymark::console
