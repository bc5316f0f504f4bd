// The camera-and-pipeline service, one per camera: its source (a hardware camera, a simulated one
// or a recording's frames), its thread, the health of its frames (frozen, late, out of order),
// and every frame through the QR pipeline with the settings of now. It puts the frames, their
// codes, the pose the codes give and the displayed frame's view on the bus, and hands the rest of
// the console what it needs through hooks (called on the camera's thread with none of the
// service's locks held): the pose to localization, a forward frame to the mission, a replayed
// frame to the replay's score.
#pragma once

#include <atomic>
#include <condition_variable>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "bus/bus.h"
#include "camera/capture.h"
#include "console/robot_link.h"
#include "console/sim_host.h"
#include "loc/camera_model.h"
#include "loc/landmark.h"
#include "loc/pose_from_codes.h"
#include "marker/pink_border.h"
#include "vision/qr_pipeline.h"

namespace waymark::console {

enum class CameraRole { kCeiling, kFront, kGeneric };

/// The latest processed frame of the displayed camera (on the bus as kCameraViewTopic).
struct CameraSnapshot {
  uint64_t seq = 0;
  std::string camera;
  cv::Mat image;  // as captured (BGR or gray)
  cv::Mat gray;
  std::shared_ptr<const vision::PipelineTrace> trace;
  double pipeline_ms = 0;
  double latency_ms = 0;  // capture → result published
  /// Over the last 300 displayed frames.
  double pipeline_median_ms = 0, pipeline_max_ms = 0, latency_median_ms = 0, latency_max_ms = 0;
  std::optional<marker::MarkerResult> marker;  // colour frames: the pink border
  double fps = 0;                              // processed frames per second over the last second
  std::string error;
};

/// A camera's role, calibration and rate (for the Connection panel).
struct CameraStatus {
  std::string name, role, error;
  std::string applied, refused;  // the V4L2 controls the driver took, and those it would not
  bool calibrated = false;
  bool idle = false;    // a forward camera is read only while shown or in a mission
  bool frozen = false;  // repeating the same frame: its codes are not trusted
  static constexpr double kLateMs = 150;  // frames this late are LATE to the operator
  double late_ms = 0;         // frames arrive this long after capture (worst of the last second)
  uint64_t out_of_order = 0;  // frames older than one already used (not used for the pose)
  double fps = 0;
  int width = 0, height = 0;  // of the last frame; 0 before the first
};

/// The settings every camera's frames are processed with: the pipeline's and the pose's, behind
/// one lock, and a generation that counts their changes (a replay's score starts again).
class PipelineSettings {
 public:
  struct Taken {
    vision::QrPipelineParams pipeline;
    loc::PoseParams pose;
    uint64_t generation = 0;
  };
  /// The settings for a frame; a displayed frame's are kept (lastFrameParams).
  Taken take(bool displayed);
  vision::QrPipelineParams pipeline() const;
  void setPipeline(const vision::QrPipelineParams& p);
  loc::PoseParams pose() const;
  void setPose(const loc::PoseParams& p);
  uint64_t generation() const { return generation_; }
  vision::QrPipelineParams lastFrameParams() const;

 private:
  mutable std::mutex mu_;
  vision::QrPipelineParams pipeline_, last_frame_;
  loc::PoseParams pose_;
  std::atomic<uint64_t> generation_{0};
};

class CameraService {
 public:
  struct Hooks {
    std::function<void(LogLine::Level, const std::string&)> log;
    /// A camera that is neither shown nor a ceiling camera runs only while this says so (a
    /// mission or a recording needs its frames).
    std::function<bool()> wanted;
    /// The simulator's truth that came with a ceiling frame.
    std::function<void(const loc::Pose2D&)> truth;
    /// A ceiling frame's codes gave this pose, to apply at time t.
    std::function<void(double t, const loc::PoseEstimate&)> pose;
    /// A ceiling frame's codes as observed, with the camera's calibration and mount (a survey
    /// takes them; codes with no position in the map are among them).
    std::function<void(double t, const std::vector<loc::CodeObservation>&, const loc::CameraInfo&,
                       const loc::Mount&)>
        ceiling_codes;
    /// A forward frame and its border: one cycle of the mission.
    std::function<void(const cv::Mat& gray, const marker::MarkerResult&)> front;
    std::function<marker::MarkerParams()> marker;
    /// Replay: a ceiling frame as decoded now (its recorded time, its pose if the codes gave
    /// one, the pipeline's time and the settings' generation).
    std::function<void(uint64_t stamp_ns, const vision::PipelineTrace&, const loc::PoseEstimate*,
                       double ms, uint64_t gen)>
        replayed;
  };

  CameraService(bus::Bus& bus, PipelineSettings& settings, std::string name, CameraRole role);
  ~CameraService() { stop(); }
  CameraService(const CameraService&) = delete;
  CameraService& operator=(const CameraService&) = delete;

  // Set before start().
  void setCalibration(const loc::CameraInfo& info, const loc::Mount& mount);
  void setGrab(GrabFn grab) { grab_ = std::move(grab); }
  /// The ceiling codes' positions: localization's map as it is now, taken each frame.
  void setLandmarks(std::function<std::shared_ptr<const loc::LandmarkMap>()> landmarks) {
    landmarks_ = std::move(landmarks);
  }
  /// A hardware camera: the service owns its source and reads it.
  void setSource(std::unique_ptr<dev::FrameSource> source);
  /// A recording's camera: its frames come from feedReplay(), under the name it was recorded with.
  void useReplayFeed(const std::string& bus_name);
  /// The simulator's fault flag for this camera (sim_host.h).
  const std::atomic<int>* simFault() const { return &sim_fault_; }
  void setSimFault(int fault) { sim_fault_ = fault; }

  void start(Hooks hooks, int fps);
  void stop();
  bool running() const { return running_; }

  /// Replay: a recorded frame; a camera thread that is behind keeps the newest two.
  void feedReplay(uint64_t stamp_ns, const cv::Mat& image, const loc::CameraInfo& info);

  /// The displayed camera publishes its view; a paused display still localizes (a ceiling
  /// camera) but keeps its frame until a step.
  void setDisplayed(bool on) { displayed_ = on; }
  /// A remote console takes this camera's frames: it runs as if shown.
  void setStreamed(bool on) { streamed_ = on; }
  void setPaused(bool on) { paused_ = on; }
  void step() { steps_++; }

  const std::string& name() const { return name_; }
  CameraRole role() const { return role_; }
  bool calibrated() const { return has_calibration_; }
  const dev::FrameSource* source() const { return source_.get(); }
  /// The camera's name on the bus and in recordings: ceiling_camera, front_camera, or its own.
  std::string busName() const;
  /// The calibration (a replay's is the recording's, once a frame came).
  loc::CameraInfo info() const;
  /// Where the camera's optical frame sits on the robot (a recording's /tf_static).
  loc::Mount mount() const;
  CameraStatus status() const;  // all but `idle`, which is the console's to say
  CameraSnapshot snapshot() const;
  cv::Mat latestGray() const;

 private:
  void loop(int fps);
  Status grabReplay(dev::CameraFrame& out);
  /// for_pose false: shown and published, but its codes do not move the pose (out of order).
  void process(const dev::CameraFrame& frame, bool display, bool for_pose);
  /// Lateness (arrival less capture) and order of the frames, for the operator.
  void noteLateness(double arrived, double late_s);  // the log's late-frame lines
  void noteTiming(double arrived, double stamp, bool in_order);
  void log(LogLine::Level l, const std::string& s) const {
    if (hooks_.log) hooks_.log(l, s);
  }

  bus::Bus& bus_;
  PipelineSettings& settings_;
  const std::string name_;
  std::string bus_name_;  // a recording's own; otherwise from the role
  const CameraRole role_;
  Hooks hooks_;
  GrabFn grab_;
  std::unique_ptr<dev::FrameSource> source_;
  bool has_calibration_ = false;
  loc::Mount mount_;
  std::function<std::shared_ptr<const loc::LandmarkMap>()> landmarks_;
  std::thread thread_;
  std::atomic<bool> running_{false};
  std::atomic<bool> displayed_{false}, paused_{false}, streamed_{false};
  std::atomic<int> steps_{0};
  /// 0 none, 1 frozen, 2 disconnected, 3 late, 4 out of order (sim_host.h).
  std::atomic<int> sim_fault_{0};

  // The camera thread's: freeze detection (a live sensor never gives the same pixels twice),
  // and late and out-of-order frames (the worst lateness of the last second).
  bool replay_ = false;
  uint64_t last_hash_ = 0;
  int repeats_ = 0;
  std::atomic<bool> frozen_{false};
  double last_stamp_ = 0;
  std::deque<std::pair<double, double>> lateness_;  // (arrival, late s)
  std::atomic<double> late_s_{0};
  std::atomic<uint64_t> out_of_order_{0};
  // Late frames, told once and then summed up every kLateWindowS while they go on.
  static constexpr double kLateWindowS = 10;
  bool late_logged_ = false;
  double late_window_start_ = 0;
  int late_in_window_ = 0;
  double late_worst_in_window_ = 0;
  double out_of_order_logged_ = -1e9;

  // Replay: the frames the player handed over, and the recorded time of the frame in hand.
  struct ReplayFrame {
    uint64_t stamp_ns = 0;
    cv::Mat image;
    loc::CameraInfo info;
  };
  std::mutex replay_mu_;
  std::condition_variable replay_cv_;
  std::deque<ReplayFrame> replay_queue_;
  uint64_t replay_ns_ = 0;

  mutable std::mutex mu_;  // the calibration, the snapshot and the figures below
  loc::CameraInfo info_;
  CameraSnapshot snap_;
  cv::Mat last_gray_;
  std::deque<double> done_times_;
  std::deque<double> pipeline_ms_, latency_ms_;  // displayed frames, last 300
  uint64_t seq_ = 0;
};

/// A hash of a frame's pixels (freeze detection).
uint64_t frameHash(const cv::Mat& m);

}  // namespace waymark::console
