// Internal to the console's controller (split over several files): the camera channel and two
// small helpers. Not part of the controller's interface.
#pragma once

#include <algorithm>
#include <atomic>
#include <cmath>
#include <deque>
#include <thread>

#include "console/console_controller.h"

namespace waymark::console {

struct ConsoleController::CameraChannel {
  std::string name;
  CameraRole role = CameraRole::kGeneric;
  /// Captures the next frame; `truth` receives the simulator's ground truth when there is one.
  std::function<Status(dev::CameraFrame&, std::optional<loc::Pose2D>&)> grab;
  std::unique_ptr<dev::FrameSource> source;  // hardware
  bool has_calibration = false;
  loc::CameraInfo info;
  loc::Mount mount;
  std::thread thread;
  std::atomic<bool> running{false};
  /// Simulator faults: the camera repeats its last frame, or is gone.
  std::atomic<int> sim_fault{0};  // 0 none, 1 frozen, 2 disconnected
  /// Freeze detection (the camera thread's): a live sensor never gives the same pixels twice.
  uint64_t last_hash = 0;
  int repeats = 0;
  std::atomic<bool> frozen{false};

  mutable std::mutex mu;
  CameraSnapshot snap;
  cv::Mat last_gray;
  std::deque<double> done_times;
  std::deque<double> pipeline_ms, latency_ms;  // displayed frames, last 300
  uint64_t seq = 0;
};

/// Frames (or scans) per second over the last second, counting `now`.
inline double fpsOver(std::deque<double>& times, double now) {
  times.push_back(now);
  while (!times.empty() && times.front() < now - 1.0) times.pop_front();
  return times.size() > 1 ? (times.size() - 1) / std::max(1e-3, times.back() - times.front()) : 0;
}

/// A hash of a frame's pixels (freeze detection).
uint64_t frameHash(const cv::Mat& m);

/// The planar part of a sensor mount (x, y, yaw).
inline loc::Pose2D mountPose2D(const loc::Mount& m) { return {m.x, m.y, m.yaw_deg * M_PI / 180}; }

}  // namespace waymark::console
