// The console controller, recording: what a recording starts with, the latched topics (the
// sensors' mounts on /tf_static, each camera's camera_info); the recorder is the recording
// service's (recording_service.h).
#include "console/controller_internal.h"

namespace waymark::console {

rec::LatchedTopics ConsoleController::latchedTopics(uint64_t t0) const {
  rec::LatchedTopics l;
  l.static_tf.push_back(rec::mountTransform(t0, "laser", laser_mount_));
  for (const auto& c : cameras_) {
    if (!c->calibrated()) continue;
    l.static_tf.push_back(rec::mountTransform(t0, c->busName() + "_optical_frame", c->mount()));
    l.cameras.emplace_back(c->busName(), c->info());
  }
  return l;
}

}  // namespace waymark::console
