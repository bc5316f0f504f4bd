// The console's recorder (recording_service.h).
#include "console/recording_service.h"

#include <algorithm>
#include <ctime>
#include <filesystem>

#include "common/stats.h"

namespace waymark::console {

bool RecordingService::startRecording(const std::string& path) {
  std::string file = path;
  if (file.empty()) {
    char stamp[32];
    const std::time_t now = std::time(nullptr);
    std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", std::localtime(&now));
    file = env_.dir + "/waymark-" + stamp + ".mcap";
    // The recording folder is made on the first recording (a fresh install has none yet); one
    // that cannot be made is said by the file's creation below.
    std::error_code ec;
    std::filesystem::create_directories(env_.dir, ec);
  }
  if (!recorder_) recorder_ = std::make_unique<rec::Recorder>(bus_);
  rec::RecorderOptions o;
  o.mcap.library = "waymark console";
  if (!rec::parseImageRecording(env_.images, o.images)) {
    log(LogLine::kError,
        "recording: --record-images takes raw, png or jpeg[:Q], not '" + env_.images + "'");
    return false;
  }
  o.min_free_bytes = static_cast<uint64_t>(std::max(0.0, env_.min_free_mb) * 1e6);
  o.latched = env_.latched(bus::wallNs(steadySeconds()));
  const Status st = recorder_->start(file, o);
  if (!st) {
    log(LogLine::kError, "recording: " + st.text());
    return false;
  }
  recording_ = true;
  log(LogLine::kInfo,
      "recording to " + file + " (frames as " + rec::imageRecordingName(o.images) + ")");
  return true;
}

void RecordingService::stopRecording() {
  if (!recorder_) return;
  recording_ = false;
  const rec::RecorderStats before = recorder_->stats();
  const Status st = recorder_->stop();
  const rec::RecorderStats s = recorder_->stats();
  // The counts are the file's: every message in it, as a reader counts them.
  if (before.error.empty() && st)
    log(LogLine::kInfo, "recorded " + s.path + ": " + std::to_string(s.messages) + " messages, " +
                            std::to_string(s.bytes / 1000000) + " MB, " +
                            std::to_string(s.dropped) + " dropped");
}

rec::RecorderStats RecordingService::recording() const {
  if (!recorder_) return {};
  return recorder_->stats();
}

}  // namespace waymark::console
