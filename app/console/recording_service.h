// The console's recorder: every stream on the console's bus, written to MCAP on the recorder's
// own thread (core/record/recorder.h), starting with the latched topics (the sensors' mounts on
// /tf_static, each camera's camera_info). A full disk, or free space below the margin, stops the
// recording with a whole file, says why, and the console goes on.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "bus/bus.h"
#include "console/robot_link.h"
#include "record/recorder.h"

namespace waymark::console {

class RecordingService {
 public:
  struct Env {
    std::string dir = ".";  // where a recording without a path goes (waymark-YYYYMMDD-HHMMSS.mcap)
    std::string images = "png";  // raw, png or jpeg[:Q] (waymark --record-images)
    double min_free_mb = 256;    // below this much free disk a recording does not start, or stops
    std::function<void(LogLine::Level, const std::string&)> log;
    /// The latched topics at the recording's start (stamp t0_ns): mounts and calibrations.
    std::function<rec::LatchedTopics(uint64_t t0_ns)> latched;
  };
  RecordingService(bus::Bus& bus, Env env) : bus_(bus), env_(std::move(env)) {}
  RecordingService(const RecordingService&) = delete;
  RecordingService& operator=(const RecordingService&) = delete;

  /// Starts recording to `path` (empty: a new file in the recording folder); false, logged, if
  /// the file cannot be created. The recorder runs on its own thread.
  bool startRecording(const std::string& path = {});
  void stopRecording();
  rec::RecorderStats recording() const;
  /// Whether a recording was started and not stopped (a full disk stops it on its own).
  bool active() const { return recording_; }

 private:
  void log(LogLine::Level l, const std::string& s) const {
    if (env_.log) env_.log(l, s);
  }

  bus::Bus& bus_;
  const Env env_;
  std::unique_ptr<rec::Recorder> recorder_;
  std::atomic<bool> recording_{false};
};

}  // namespace waymark::console
