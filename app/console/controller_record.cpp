// The console's recorder: every stream the controller publishes on its bus, written to MCAP on
// the recorder's own thread (core/record/recorder.h). A full disk stops the recording, says why,
// and the console goes on.
#include <ctime>

#include "console/console_controller.h"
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
  rec::McapWriterOptions o;
  o.library = "waymark console";
  const Status st = recorder_->start(file, o);
  if (!st) {
    log(LogLine::kError, "recording: " + st.text());
    return false;
  }
  record_error_logged_.clear();
  recording_ = true;
  log(LogLine::kInfo, "recording to " + file);
  return true;
}

void ConsoleController::stopRecording() {
  if (!recorder_) return;
  recording_ = false;
  const rec::RecorderStats before = recorder_->stats();
  const Status st = recorder_->stop();
  const rec::RecorderStats s = recorder_->stats();
  if (before.error.empty() && st)
    log(LogLine::kInfo, "recorded " + s.path + ": " + std::to_string(s.messages) + " messages, " +
                            std::to_string(s.bytes / 1000000) + " MB, " + std::to_string(s.dropped) +
                            " dropped");
}

rec::RecorderStats ConsoleController::recording() const {
  if (!recorder_) return {};
  rec::RecorderStats s = recorder_->stats();
  return s;
}

}  // namespace waymark::console
