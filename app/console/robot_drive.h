// The robot drive: the command interface the window drives the robot with, over the robot port
// the console composed (robot_port.h: the local link, a remote robot or a replay). It adds the
// console's own policy: an E-STOP cancels every service that commands motion (the mission,
// navigation) after the bytes went out, and says in the log what happened. Every method is safe
// to call from the GUI thread.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "console/mission_runner.h"
#include "console/navigation_service.h"
#include "console/robot_link.h"
#include "console/robot_port.h"

namespace waymark::console {

class RobotDrive {
 public:
  using EstopScope = console::EstopScope;
  RobotDrive(RobotLink& link, NavigationService& nav, MissionRunner& mission,
             std::function<void(LogLine::Level, const std::string&)> log)
      : link_(link), nav_(nav), mission_(mission), log_(std::move(log)) {}
  RobotDrive(const RobotDrive&) = delete;
  RobotDrive& operator=(const RobotDrive&) = delete;

  /// The port the commands go to (set by the controller when it starts, before any command).
  void setPort(std::unique_ptr<RobotPort> port) { port_ = std::move(port); }
  RobotPort& port() const { return *port_; }

  // --- The link ---
  void connectRobot(const std::string& port, int baud) {
    port_->connect(port, baud);
  }  // asynchronous
  void disconnectRobot() { port_->disconnect(); }
  /// The connected robot's model: its radius for the map and navigation, its limits for teleop.
  /// Before the first connection, the default model (p3dx-sh).
  dev::arcos::RobotModel robotModel() const { return link_.model(); }
  /// Commands the robot client sent since `since` (steady seconds), decoded from the wire.
  std::vector<SentCommand> sentCommandsSince(double since) const { return link_.sentSince(since); }
  void setTeleopPeriodMs(int ms) { link_.setTeleopPeriodMs(ms); }
  int teleopPeriodMs() const { return link_.teleopPeriodMs(); }

  // --- Driving ---
  /// Teleop: while held, the command is re-sent every teleop period; refused (false, logged)
  /// when the link is not connected, the e-stop is latched, or there is no robot to drive.
  bool holdMotion(double v_mps, double w_radps) { return port_->hold(v_mps, w_radps); }
  /// Ends a hold: one STOP, then quiet. No-op when nothing is held.
  void releaseMotion() { port_->release(); }
  /// ESTOP now, from any state: cancels teleop, navigation and the mission; latches until the
  /// motors are enabled again. kFleet (the E-STOP button and keys): every robot this console is
  /// attached to, the picked one first; kPicked: only the one the panels show.
  void estop(EstopScope scope = EstopScope::kFleet);
  /// Run by every fleet-wide E-STOP, after the robots' own (the controller's --fleet: a
  /// startPause to every VDA 5050 vehicle on the broker). Set before the first command.
  void setAlsoOnEstop(std::function<void()> f) { also_on_estop_ = std::move(f); }
  /// Several robots: whether each (in robots()' order) has its E-STOP latched by this console.
  std::vector<bool> robotLatches() const { return port_->latches(); }
  void enableMotors(bool on) { port_->enableMotors(on); }
  void gripper(dev::arcos::GripperCmd cmd) { port_->gripper(cmd); }
  /// Close, then lift once the paddles report closed (or after 2 s).
  void grasp() { port_->grasp(); }
  /// A goal in the map frame (m), and the heading to end in (rad) when given.
  void setGoal(cv::Point2d goal, std::optional<double> yaw_rad = std::nullopt) {
    port_->goal(goal, yaw_rad);
  }
  void cancelGoal(const std::string& why = "cancelled by the operator") { port_->cancelGoal(why); }

  // --- The wall-target mission (forward camera) ---
  /// Starts the mission with the given controller; refused without a forward camera or link.
  bool startMission(servo::ControllerKind controller) { return port_->startMission(controller); }
  void abortMission(const std::string& why = "aborted by the operator") {
    port_->abortMission(why);
  }
  /// Paused: the mission holds (robot stopped) and advances one control cycle per step.
  void setMissionPaused(bool paused) { mission_.setPaused(paused); }
  void stepMission() { mission_.step(); }

  // --- Remote robots ---
  /// A service of the remote robot's (/control/take, /control/release, /record/start,
  /// /record/stop, …); its answer goes to the log. False (logged) when it cannot be called.
  bool callRobotService(const std::string& service) { return port_->call(service); }
  /// Every robot of the console's (agent_url first, then other_agents), and the one the panels
  /// show and the operator drives; the others are on the map in their colours.
  std::vector<std::string> robots() const { return port_->robots(); }
  int activeRobot() const { return port_->activeRobot(); }
  void selectRobot(int index) { port_->selectRobot(index); }
  /// The network link's state: round trip, frames dropped, who holds control.
  RemoteStatus remoteStatus() const { return port_->networkStatus(); }

 private:
  void log(LogLine::Level l, const std::string& s) const {
    if (log_) log_(l, s);
  }

  RobotLink& link_;
  NavigationService& nav_;
  MissionRunner& mission_;
  std::function<void(LogLine::Level, const std::string&)> log_;
  std::unique_ptr<RobotPort> port_;
  std::function<void()> also_on_estop_;
};

}  // namespace waymark::console
