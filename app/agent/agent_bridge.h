// The agent's bridge between the console's services and the network: every stream on the bus goes
// out to the Foxglove-protocol clients as the same ROS 2 messages a recording holds (one encoding,
// rec::SessionWriter's), and what the clients publish comes in as the operator's commands:
//   /cmd_vel (geometry_msgs/msg/Twist)  teleop, from the one console in control (it needs the
//                                       token); a deadman: the robot stops when no command came
//                                       for kDeadmanS (a timer set at each Twist, so that the
//                                       STOP is on the wire within 300 ms of the last one), and
//                                       when that console goes away. A Twist with a value that is
//                                       not finite or past kTwistBoundFactor times the model's
//                                       limit, or with bytes after it, is refused; one within the
//                                       bound is capped at the model's limits;
//   /goal_pose (geometry_msgs/msg/PoseStamped)  a goal for the agent's navigation, from the
//                                       console in control;
//   /gripper (std_msgs/msg/String)      grasp (close, then lift), open, close, stop, lift_up,
//                                       lift_down, lift_stop, store, deploy: from the console in
//                                       control;
//   /estop   (any type)                 E-STOP, from any console, at any time;
// control: the first console with the token to drive has it, until it goes away or calls
// /control/release; /control/take takes it over (the console confirms with its operator first),
// stopping the robot and telling the console that had it;
// every parameter table through the protocol's parameters ("pipeline.binarize.block_px"):
// anyone reads them, a console with the token writes them, inside their ranges; and the services
// /mission/start, /mission/abort, /record/start, /record/stop, /motors/enable, /motors/disable
// and /goal/cancel (std_srvs/srv/Trigger), for a console with the token (a recording is made on
// the agent, in its --record-dir). Who holds control goes out on /agent/control.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>

#include "agent/foxglove_server.h"
#include "bus/topics.h"
#include "console/console_controller.h"
#include "console/parameter_tables.h"

namespace waymark::agent {

class AgentBridge {
 public:
  /// The deadman, s: the STOP goes out this long after the last Twist (50 ms short of the 300 ms
  /// promised, for a busy machine's wake-up; two re-sends of a 100 ms teleop may be lost).
  static constexpr double kDeadmanS = 0.25;
  /// A Twist past this many times the model's speed limits is refused, not capped.
  static constexpr double kTwistBoundFactor = 10;
  /// Who holds control (std_msgs/msg/String): the console's id (serverInfo's metadata
  /// "clientId"), or "" when nobody does.
  static constexpr const char* kControlTopic = bus::kAgentControl.name;
  /// A camera's preview for a slow network: half the size, at most 10 frames a second.
  static std::string previewTopic(const std::string& camera);

  AgentBridge(console::ConsoleController& console, FoxgloveServer& server)
      : c_(console), server_(server) {}
  ~AgentBridge() { stop(); }
  /// The server's handlers, for FoxgloveServer::start.
  FoxgloveServer::Handlers handlers();
  void start();
  void stop();

 private:
  void loop();
  void deadmanLoop();
  /// The Twist in `data` (strict: six finite numbers, nothing after them, within the bound);
  /// "" when it is one, else why it is refused.
  std::string readTwist(const std::vector<uint8_t>& data, double& v, double& w) const;
  void onMessage(const ClientMessage& m);
  void publishPreview(const bus::CameraFrame& f, uint64_t stamp_ns, uint32_t image_ch,
                      uint32_t info_ch);
  void onDisconnected(uint64_t client);
  void releaseControl(uint64_t client, const std::string& why);
  /// A service call's answer: success and what happened.
  std::pair<bool, std::string> call(uint64_t client, bool authorized, const std::string& service);

  console::ConsoleController& c_;
  FoxgloveServer& server_;
  console::ParameterAccess params_{c_.tuning()};
  std::thread thread_, deadman_thread_;
  std::atomic<bool> running_{false};
  std::mutex mu_;                       // control and the deadman
  std::condition_variable deadman_cv_;  // a Twist came, or the bridge stops
  uint64_t controller_ = 0;             // the console in control (0: none)
  bool holding_ = false;
  std::chrono::steady_clock::time_point last_teleop_;
};

}  // namespace waymark::agent
