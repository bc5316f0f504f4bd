// Internal to the console's controller (split over several files): the camera channel and two
// small helpers. Not part of the controller's interface.
#pragma once

#include <algorithm>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <thread>

#include "console/console_controller.h"

namespace waymark::console {

struct ConsoleController::CameraChannel {
  std::string name;
  CameraRole role = CameraRole::kGeneric;
  /// Captures the next frame; `truth` receives the simulator's ground truth when there is one
  /// (the robot's latest true pose, which is not the frame's when the frame comes late).
  GrabFn grab;
  std::unique_ptr<dev::FrameSource> source;  // hardware
  bool has_calibration = false;
  loc::CameraInfo info;
  loc::Mount mount;
  std::thread thread;
  std::atomic<bool> running{false};
  /// Simulator faults: the camera repeats its last frame, is gone, delivers every frame
  /// kSimLateS after taking it, or delivers each pair of frames in the wrong order.
  std::atomic<int> sim_fault{0};  // 0 none, 1 frozen, 2 disconnected, 3 late, 4 out of order
  /// Freeze detection (the camera thread's): a live sensor never gives the same pixels twice.
  uint64_t last_hash = 0;
  int repeats = 0;
  std::atomic<bool> frozen{false};
  /// Late and out-of-order frames (the camera thread's): how long after capture frames arrive
  /// (the worst of the last second), and frames older than one already used.
  double last_stamp = 0;
  std::deque<std::pair<double, double>> lateness;  // (arrival, late s)
  std::atomic<double> late_s{0};
  std::atomic<uint64_t> out_of_order{0};
  bool late_logged = false;
  double out_of_order_logged = -1e9;

  /// Replay: the frames the player handed over (the newest two), and the recorded time of the
  /// frame being processed (the camera thread's).
  struct ReplayFrame {
    uint64_t stamp_ns = 0;
    cv::Mat image;
    loc::CameraInfo info;
  };
  std::mutex replay_mu;
  std::condition_variable replay_cv;
  std::deque<ReplayFrame> replay_queue;
  uint64_t replay_ns = 0;

  mutable std::mutex mu;
  CameraSnapshot snap;
  cv::Mat last_gray;
  std::deque<double> done_times;
  std::deque<double> pipeline_ms, latency_ms;  // displayed frames, last 300
  uint64_t seq = 0;
};

/// Frames this late (arrival less capture) are reported to the operator, s.
constexpr double kLateWarnS = ConsoleController::CameraStatus::kLateMs / 1000;


/// A hash of a frame's pixels (freeze detection).
uint64_t frameHash(const cv::Mat& m);

/// The planar part of a sensor mount (x, y, yaw).
inline loc::Pose2D mountPose2D(const loc::Mount& m) { return {m.x, m.y, m.yaw_deg * M_PI / 180}; }

}  // namespace waymark::console
