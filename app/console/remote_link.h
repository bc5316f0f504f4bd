// The remote link service: the console attached to a robot over the Foxglove WebSocket protocol
// (waymark --agent ws://HOST:PORT), instead of to the robot's cables. The robot is Waymark's
// agent or any Foxglove-protocol robot (a ROS 2 robot through foxglove_bridge).
//
// It subscribes to the robot's standard topics (its cameras' images and calibrations, /scan,
// /odom; the names are settable) and hands them to the console as a recording's are
// (rec::PlayerSink): the cameras' QR pipelines and the ceiling localization run on the streamed
// frames here, and the map is built from the streamed scans. It drives the robot with
// geometry_msgs/msg/Twist on /cmd_vel: while a direction is held the command is re-sent every
// teleop period, so that the robot's deadman (the agent's 300 ms) stops it when the commands stop
// (a frozen console, a pulled cable). E-STOP goes out on /estop, with a zero Twist. A server
// silent for 1 s is LINK LOST; the link is tried again every second.
//
// From Waymark's agent it also takes who holds control (/agent/control), the agent's log
// (/rosout) and its mission's events (/mission/events), and calls its services (/control/take,
// /mission/start, …) and parameters.
#pragma once

#include <atomic>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "bus/bus.h"
#include "bus/topics.h"
#include "common/status.h"
#include "console/foxglove_client.h"
#include "console/robot_link.h"
#include "record/player.h"

namespace waymark::console {

/// The robot's topics the console takes and sends. Settable: "odom=/wheel/odom,scan=/base_scan,
/// ceiling=/up_camera/image_raw,front=/front_camera/image_raw/compressed,cmd_vel=/cmd_vel".
struct RemoteTopics {
  std::string odom = bus::kOdom.name, scan = bus::kScan.name, cmd_vel = bus::kCmdVel.name,
              estop = bus::kEstop.name;
  std::string truth = bus::kGroundTruth.name;
  /// A camera's name on the console's bus (ceiling_camera, front_camera) and its image topic:
  /// sensor_msgs/msg/Image or …/CompressedImage; its camera_info is the sibling topic.
  std::vector<std::pair<std::string, std::string>> cameras = {
      {"ceiling_camera", bus::kImage.on("ceiling_camera")},
      {"front_camera", bus::kImage.on("front_camera")}};
};
Status parseRemoteTopics(const std::string& spec, RemoteTopics& topics);
/// The camera_info topic beside an image topic (/cam/image_raw[/compressed] → /cam/camera_info).
std::string cameraInfoTopicFor(const std::string& image_topic);

struct RemoteStatus {
  std::string url, server;
  bool open = false, lost = false;  // lost: it was open and is not now
  std::string error;
  double rtt_ms = -1;
  uint64_t frames = 0, frames_dropped = 0;  // camera frames received, and missing from the streams
  uint64_t scans = 0;                       // laser scans received
  double scan_rate = 0;                     // per second, over the last 2 s
  double message_rate = 0;                  // messages per second from the server
  /// Who drives: "this console", "console N", "nobody", or "" when the server does not say.
  std::string control;
  bool waymark_agent = false;  // the server is Waymark's agent (its services and control)
};

/// Another robot of the console's (several --agent): only its pose, from its own localization
/// (/pose, geometry_msgs/msg/PoseWithCovarianceStamped), tried again every second when lost.
class RemotePoseWatch {
 public:
  RemotePoseWatch(std::string url, std::string token, TlsTrust tls = {})
      : url_(std::move(url)), token_(std::move(token)), tls_(std::move(tls)) {}
  ~RemotePoseWatch() { stop(); }
  void start();
  void stop();
  const std::string& url() const { return url_; }
  /// The last pose (false: none yet), and whether it came in the last second.
  bool pose(loc::Pose2D& out, bool& live) const;
  /// The fleet's E-STOP for this robot: /estop, which Waymark's agent takes from any
  /// connection; latched here until clearLatch() (Motors on with this robot picked).
  Status estop();
  void clearLatch() { latched_ = false; }
  bool latched() const { return latched_; }

 private:
  void connect();
  const std::string url_, token_;
  const TlsTrust tls_;
  WorkerLoop loop_{"watch"};
  mutable std::mutex mu_;
  std::shared_ptr<FoxgloveClient> client_;
  uint32_t sub_ = 0, estop_channel_ = 0;
  std::atomic<bool> latched_{false};
  loc::Pose2D pose_;
  double pose_at_ = -1e9, tried_at_ = -1e9;
  bool have_ = false;
  std::string error_;  // why the last connection could not start
};

class RemoteLink {
 public:
  static constexpr double kSilenceS = 1.0, kRetryS = 1.0;
  struct Hooks {
    std::function<void(LogLine::Level, const std::string&)> log;
    /// The robot's streams (called on the link's network thread).
    rec::PlayerSink* sink = nullptr;
    /// LINK LOST: whatever else commands motion must stop.
    std::function<void()> lost;
    /// The robot's parameters, as it reports them when the link opens.
    std::function<void(const std::vector<std::pair<std::string, double>>&)> parameters;
    /// Each event of the mission running on the robot (Waymark's agent: /mission/events).
    std::function<void(const bus::MissionEvent&)> mission;
  };
  /// `tls`: how a wss:// agent is trusted (FoxgloveClient::start).
  RemoteLink(bus::Bus& bus, std::string url, std::string token, RemoteTopics topics,
             int teleop_period_ms, TlsTrust tls = {});
  ~RemoteLink() { stop(); }
  RemoteLink(const RemoteLink&) = delete;
  RemoteLink& operator=(const RemoteLink&) = delete;

  void start(Hooks hooks);
  void stop();
  /// Attaches to another robot instead (the operator picked it): the hold ends there, and the
  /// streams start again from the new one.
  /// `latched`: that robot's E-STOP latch, which this link holds from then on (set with the new
  /// connection, not before it: a flag set here would be cleared by the switch).
  void retarget(const std::string& url, const std::string& token, bool latched = false);
  RobotSnapshot snapshot() const;
  RemoteStatus status() const;
  const RemoteTopics& topics() const { return topics_; }

  /// Teleop: a Twist now and every teleop period while held. Refused unless open.
  Status hold(double v_mps, double w_radps);
  bool release();
  /// One Twist (navigation's or the mission's command); a hold ends.
  Status setVelocity(double v_mps, double w_radps);
  /// E-STOP on /estop and a zero Twist; latched here until the motors are enabled.
  Status estop();
  /// The agent's /motors/enable or /motors/disable; the latch clears with enabling.
  Status enableMotors(bool on);
  /// A service of the server's (std_srvs/srv/Trigger); its answer goes to the log.
  Status call(const std::string& service);
  /// A goal for the robot's own navigation (geometry_msgs/msg/PoseStamped on /goal_pose).
  Status goal(double x_m, double y_m);
  /// The gripper (Waymark's agent: std_msgs/msg/String on /gripper): grasp, open, close, …
  Status gripper(const std::string& what);
  void setParameter(const std::string& name, double value);
  bool estopLatched() const { return estop_latched_; }

 private:
  void tick();
  void connect();
  void onAdvertised(const RemoteChannel& c);
  /// A message of the server's, on the connection's thread (`infos`: its cameras' calibrations).
  void onMessage(uint32_t sub, const uint8_t* p, size_t n,
                 std::map<std::string, loc::CameraInfo>& infos);
  void onClosed(const std::string& why);
  Status sendTwist(double v, double w);
  std::shared_ptr<FoxgloveClient> client() const;
  std::string url() const;
  void log(LogLine::Level l, const std::string& s) const {
    if (hooks_.log) hooks_.log(l, s);
  }

  bus::Bus& bus_;
  std::string url_, token_;  // under mu_ (retarget)
  const TlsTrust tls_;
  const RemoteTopics topics_;
  std::atomic<int> teleop_period_ms_;
  Hooks hooks_;
  WorkerLoop loop_{"remote"};

  mutable std::mutex mu_;  // the fields below
  std::shared_ptr<FoxgloveClient> client_;
  struct Sub {
    rec::StreamKind kind = rec::StreamKind::kNone;
    std::string camera, topic;
    double last_s = 0;
    std::deque<double> intervals;
  };
  std::map<uint32_t, Sub> subs_;  // by subscription id
  uint32_t cmd_channel_ = 0, estop_channel_ = 0, goal_channel_ = 0, gripper_channel_ = 0;
  uint32_t control_sub_ = 0, log_sub_ = 0, mission_sub_ = 0;
  std::map<uint32_t, std::string> calls_;  // call id → service
  std::string control_holder_, client_id_;
  bool waymark_agent_ = false;  // the server is Waymark's agent (its serverInfo's name)
  bool was_open_ = false, lost_ = false, lost_told_ = false;
  std::string error_;
  double closed_at_ = -1e9;
  dev::arcos::RobotState state_;
  uint64_t frames_ = 0, frames_dropped_ = 0, commands_sent_ = 0, scans_ = 0;
  std::deque<double> scan_times_;
  std::deque<std::pair<double, uint64_t>> rate_;  // (time, messages) samples for the rate
  bool held_ = false;
  double held_v_ = 0, held_w_ = 0, last_hold_send_ = -1;
  std::atomic<bool> estop_latched_{false};
};

}  // namespace waymark::console
