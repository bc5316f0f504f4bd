// Plays a recording back on a timeline: play and pause, speed 0.1× to 10×, seek, one-frame steps
// and a loop over a range. A thread of its own reads the file chunk by chunk, keeps the recorded
// pace at the chosen speed and hands each message to a sink (the console in replay). Frames that
// fall more than 0.25 s behind at a high speed are skipped and counted; paused, a seek or a step
// shows the frame at the new position.
#pragma once

#include <atomic>
#include <condition_variable>
#include <map>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "loc/camera_model.h"
#include "record/mcap_reader.h"
#include "record/replay.h"
#include "record/ros_msgs.h"

namespace waymark::rec {

class PlayerSink {
 public:
  virtual ~PlayerSink() = default;
  /// `camera`: ceiling_camera, front_camera, …; the frame's calibration as recorded with it.
  virtual void frame(const std::string& camera, uint64_t stamp_ns, const cv::Mat& image,
                     const loc::CameraInfo& info) = 0;
  virtual void odometry(uint64_t stamp_ns, const Pose2D& pose, double v, double w) = 0;
  virtual void scan(uint64_t stamp_ns, const LaserScan& scan) = 0;
  virtual void truth(uint64_t stamp_ns, const Pose2D& pose) = 0;
  /// The position jumped (a seek, a step back, the loop's restart).
  virtual void jumped(uint64_t to_ns) = 0;
};

/// What a stream of ROS messages is to a PlayerSink (a recording's, or a remote robot's).
enum class StreamKind { kNone, kImage, kCompressedImage, kCameraInfo, kOdometry, kScan, kTruth };

/// One message of a stream decoded into the sink: a camera's calibration is kept in `infos`
/// and handed on with its frames. False when the message does not decode as its kind.
bool deliverStream(StreamKind kind, const std::string& camera, uint64_t stamp_ns, const uint8_t* p,
                   size_t n, std::map<std::string, loc::CameraInfo>& infos, PlayerSink& sink);

struct PlayerState {
  uint64_t start_ns = 0, end_ns = 0, position_ns = 0;
  bool playing = false, at_end = false;
  double speed = 1;
  bool loop = false;
  uint64_t loop_a_ns = 0, loop_b_ns = 0;
  uint64_t frames = 0, skipped = 0;  // frames handed to the sink, and skipped for being late
};

/// A moment worth a marker on the timeline.
struct TimelineMarker {
  enum Kind { kMissionEvent, kDecodeLost } kind = kMissionEvent;
  uint64_t t_ns = 0;
  std::string text;
};

class Player {
 public:
  static constexpr double kMinSpeed = 0.1, kMaxSpeed = 10;
  Player() = default;
  ~Player() { stop(); }
  Player(const Player&) = delete;
  Player& operator=(const Player&) = delete;

  /// Opens the recording; the step camera (whose frames the steps go by) is the ceiling camera
  /// when recorded, else the first camera. Fails on a file that is not MCAP or has no camera.
  Status open(const std::string& path);
  const std::string& path() const { return path_; }
  /// The cameras recorded (ceiling_camera, front_camera, …).
  const std::vector<std::string>& cameras() const { return cameras_; }
  /// What the recording says was decoded, and the poses and events: for the score.
  const RecordedResults& recorded() const { return recorded_; }
  const std::vector<TimelineMarker>& markers() const { return markers_; }
  /// The step camera's frame times.
  const std::vector<uint64_t>& frameTimes() const { return frame_times_; }
  /// Damage the reader met so far (as of its last read).
  std::vector<std::string> problems() const;

  /// Starts the player's thread, paused at the start, with the first frame shown.
  void start(PlayerSink& sink);
  void stop();

  void play();
  void pause();
  void setSpeed(double speed);  // clamped to [kMinSpeed, kMaxSpeed]
  void seek(uint64_t t_ns);
  /// One frame of the step camera forward (+1) or back (−1), paused.
  void step(int direction);
  /// Loops over [a, b] while on.
  void setLoop(bool on, uint64_t a_ns, uint64_t b_ns);
  PlayerState state() const;

 private:
  void loop();
  /// Plays from `from` to `to` at the current speed until the control changes; true at `to`.
  bool playRange(uint64_t from, uint64_t to, uint64_t gen);
  void dispatch(const McapMessage& m);
  void showAt(uint64_t t);
  void jumpTo(uint64_t t);  // with mu_ held

  std::string path_;
  McapReader reader_;  // the player thread's (open and the markers come before it starts)
  std::vector<std::string> cameras_;
  std::map<uint16_t, std::string> image_ch_, info_ch_;  // channel → camera
  std::set<uint16_t> compressed_ch_;  // the image channels that are CompressedImage
  std::map<std::string, loc::CameraInfo> infos_;
  uint16_t odom_ch_ = 0, scan_ch_ = 0, truth_ch_ = 0, step_ch_ = 0;
  std::set<uint16_t> channels_;
  RecordedResults recorded_;
  std::vector<TimelineMarker> markers_;
  std::vector<uint64_t> frame_times_;
  PlayerSink* sink_ = nullptr;

  mutable std::mutex mu_;
  std::condition_variable cv_;
  std::thread thread_;
  bool running_ = false;
  PlayerState st_;
  uint64_t gen_ = 0;  // bumped by every control change: a playing range stops at once
  bool show_pending_ = false;
  std::vector<std::string> problems_;  // the reader's, copied after each read
  std::atomic<uint64_t> position_{0};
  uint64_t last_played_ = UINT64_MAX;  // the player thread's
};

}  // namespace waymark::rec
