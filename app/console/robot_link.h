// The robot link service: the ARCOS client on its own thread (50 Hz), the teleop hold, the
// gripper's grasp, the E-STOP on the wire, and reconnecting a lost link. It owns the client and
// its locks; the rest of the console reaches the robot only through it, and hears from it through
// hooks (called on the robot thread with none of its locks held) and the bus (the raw link bytes).
#pragma once

#include <atomic>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "arcos/robot_client.h"
#include "bus/bus.h"
#include "bus/topics.h"
#include "console/link_tap.h"

namespace waymark::console {

/// Puts what was asked of the robot on /operator/commands. Every robot port says the same of the
/// same request, so a recording or an agent's client sees the operator's commands whatever drives.
void publishCommand(bus::Bus& bus, bus::OperatorCommand c);

struct LogLine {
  double t = 0;
  enum Level { kInfo, kWarning, kError } level = kInfo;
  std::string text;
  uint64_t seq = 0;  // the line's number (as on the bus's /rosout)
};

struct RobotSnapshot {
  dev::arcos::LinkState link = dev::arcos::LinkState::kDisconnected;
  dev::arcos::RobotState state;
  dev::arcos::LinkStats stats;
  std::string port, identity, error;
  dev::arcos::RobotModel model;  // what the client converts with
  std::string model_warning, baud_note;
  std::optional<dev::arcos::ConfigPacket> config;
  bool connecting = false;
  bool estop_latched = false;  // motion refused until Motors on
  bool teleop_held = false;
  uint64_t commands_sent = 0;
};

/// Fixed-period worker: a tick function plus jobs posted from other threads. A posted job wakes
/// it at once; stop() wakes it too, and the jobs posted before stop() run before its thread ends
/// (so a last job, such as closing a link, needs no sleep to get its turn).
class WorkerLoop {
 public:
  explicit WorkerLoop(std::string name) : name_(std::move(name)) {}
  ~WorkerLoop() { stop(); }
  void start(std::function<void()> tick, int period_ms);
  void post(std::function<void()> job);
  void stop();
  bool running() const { return running_; }

 private:
  std::string name_;
  std::atomic<bool> running_{false};
  std::thread thread_;
  std::mutex mu_;
  std::condition_variable wake_;
  std::vector<std::function<void()>> jobs_;
};

class RobotLink {
 public:
  struct Hooks {
    std::function<void(LogLine::Level, const std::string&)> log;
    /// A new client connected: its model (the footprint), and its odometry starts again.
    std::function<void(const dev::arcos::RobotModel&)> connected;
    /// LINK LOST: whatever else commands motion must stop.
    std::function<void()> lost;
    /// Each tick with a client, after the link was read: its state (odometry, navigation).
    std::function<void(double now, const dev::arcos::RobotState&)> tick;
  };
  /// `model`/`params`: --robot-model and --robot-params (both empty: the robot's own subtype).
  RobotLink(bus::Bus& bus, std::string model, std::string params, int teleop_period_ms);
  ~RobotLink() { stop(); }
  RobotLink(const RobotLink&) = delete;
  RobotLink& operator=(const RobotLink&) = delete;

  void start(Hooks hooks);
  /// Disconnects the robot and ends the thread.
  void stop();
  /// Asynchronous, on the robot thread.
  void connect(const std::string& port, int baud);
  void disconnect();

  RobotSnapshot snapshot() const;
  dev::arcos::RobotModel model() const;
  std::vector<SentCommand> sentSince(double since) const;
  bool connected() const;

  /// Teleop: VEL/RVEL now and re-sent every teleop period while held. Refused unless connected.
  Status hold(double v_mps, double w_radps);
  /// Ends a hold with one STOP; false when nothing was held.
  bool release();
  /// The one way the console stops the robot (a goal cancelled, a mission aborted, a pause): the
  /// hold ends, STOP goes out, and the reason goes on the bus with the command.
  void stopRobot(const std::string& reason);
  /// ESTOP on the wire under the one lock nothing slow holds; the hold and a grasp end.
  /// `had_robot` false: there was no client to send it to.
  Status estop(bool& had_robot);
  /// Motion from navigation and the mission, 10–30 times a second: the first command of a streak
  /// the robot refuses (E-STOP latched, link lost) is logged, not every one, and the next one
  /// taken ends the streak. The controllers go on; the robot stays stopped.
  void drive(double v_mps, double w_radps);
  Status enableMotors(bool on);
  Status gripper(dev::arcos::GripperCmd cmd);
  /// Close, then lift once the paddles report closed (or after 2 s).
  Status grasp();
  /// The simulator's SIM_SET_POSE.
  Status simSetPose(double x, double y, double th);
  void setTeleopPeriodMs(int ms) { teleop_period_ms_ = std::max(20, ms); }
  int teleopPeriodMs() const { return teleop_period_ms_; }

 private:
  static constexpr double kReconnectS = 3.0;
  void tick();
  void publishBytes();
  void drop();      // with mu_ held: the client, its tap and its link are gone
  void sendStop();  // with mu_ held: STOP, or the reason it could not go
  void log(LogLine::Level l, const std::string& s) const {
    if (hooks_.log) hooks_.log(l, s);
  }
  void publish(bus::OperatorCommand c) { publishCommand(bus_, std::move(c)); }
  std::atomic<bool> drive_refused_{false};
  // An E-STOP to latch on the next connection: one latched before, or pressed with no client.
  std::atomic<bool> relatch_{false};

  bus::Bus& bus_;
  const std::string model_name_, model_params_;
  std::atomic<int> teleop_period_ms_;
  Hooks hooks_;
  WorkerLoop loop_{"robot"};
  mutable std::mutex mu_;  // guards the client objects' lifetime and the fields below
  /// Also held wherever the client objects are created or destroyed (after mu_), and alone by
  /// estop(): the E-STOP never waits behind a robot tick, a navigation step or a panel.
  std::mutex estop_mu_;
  std::unique_ptr<dev::ByteStream> link_;
  std::unique_ptr<LinkTap> tap_;
  std::unique_ptr<dev::arcos::RobotClient> client_;
  std::string port_, error_;
  int baud_ = 9600;
  // Reconnecting a lost link (robot thread only, but for the flag the operator clears).
  std::atomic<bool> auto_reconnect_{false};
  double lost_since_ = 0, last_reconnect_ = -1e9;
  std::atomic<bool> connecting_{false};
  dev::arcos::LinkState last_state_ = dev::arcos::LinkState::kDisconnected;
  // Teleop hold and grasp (the robot thread re-sends).
  mutable std::mutex hold_mu_;
  bool held_ = false;
  double held_v_ = 0, held_w_ = 0, last_hold_send_ = -1;
  bool grasp_pending_ = false;
  double grasp_started_ = 0;
};

}  // namespace waymark::console
