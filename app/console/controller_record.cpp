// The console's recorder: every stream the controller publishes on its bus, written to MCAP on
// the recorder's own thread (core/record/recorder.h), starting with the latched topics (the
// sensors' mounts on /tf_static, each camera's camera_info). A full disk, or free space below the
// margin, stops the recording with a whole file, says why, and the console goes on.
#include <ctime>

#include "console/console_controller.h"
#include "common/stats.h"
#include "console/controller_internal.h"

namespace waymark::console {

bool ConsoleController::startRecording(const std::string& path) {
  std::string file = path;
  if (file.empty()) {
    char stamp[32];
    const std::time_t now = std::time(nullptr);
    std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", std::localtime(&now));
    file = opt_.record_dir + "/waymark-" + stamp + ".mcap";
  }
  if (!recorder_) recorder_ = std::make_unique<rec::Recorder>(bus_);
  rec::RecorderOptions o;
  o.mcap.library = "waymark console";
  if (!rec::parseImageRecording(opt_.record_images, o.images)) {
    log(LogLine::kError, "recording: --record-images takes raw, png or jpeg[:Q], not '" + opt_.record_images + "'");
    return false;
  }
  o.min_free_bytes = static_cast<uint64_t>(std::max(0.0, opt_.record_min_free_mb) * 1e6);
  const uint64_t t0 = bus::wallNs(steadySeconds());
  o.latched.static_tf.push_back(rec::mountTransform(t0, "laser", laser_mount_));
  for (const auto& c : cameras_) {
    if (!c->calibrated()) continue;
    o.latched.static_tf.push_back(rec::mountTransform(t0, c->busName() + "_optical_frame", c->mount()));
    o.latched.cameras.emplace_back(c->busName(), c->info());
  }
  const Status st = recorder_->start(file, o);
  if (!st) {
    log(LogLine::kError, "recording: " + st.text());
    return false;
  }
  record_error_logged_.clear();
  recording_ = true;
  log(LogLine::kInfo, "recording to " + file + " (frames as " + rec::imageRecordingName(o.images) + ")");
  return true;
}

void ConsoleController::stopRecording() {
  if (!recorder_) return;
  recording_ = false;
  const rec::RecorderStats before = recorder_->stats();
  const Status st = recorder_->stop();
  const rec::RecorderStats s = recorder_->stats();
  // The counts are the file's: every message in it, as a reader counts them.
  if (before.error.empty() && st)
    log(LogLine::kInfo, "recorded " + s.path + ": " + std::to_string(s.messages) + " messages, " +
                            std::to_string(s.bytes / 1000000) + " MB, " + std::to_string(s.dropped) +
                            " dropped");
}

rec::RecorderStats ConsoleController::recording() const {
  if (!recorder_) return {};
  return recorder_->stats();
}

}  // namespace waymark::console
