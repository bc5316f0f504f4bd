// The robot port: one interface over a robot the console drives, whatever it is, as
// QGroundControl's links implement LinkInterface. The console's own link to a robot on a cable or
// in the built-in simulator (local_robot.h), a robot over the network (remote_robot.h) and a
// replayed recording (replay_robot.h) each implement it; the controller composes one with its
// services and does not ask which it is. A port logs its own refusals (each names the command and
// why: "teleop refused: the robot link is not connected") and answers false; its streams reach
// the console through the same topics and feeds whichever it is.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "common/status.h"
#include "console/mission_runner.h"
#include "console/remote_link.h"
#include "console/robot_link.h"
#include "map/map_scene.h"

namespace waymark::console {

/// Whom an E-STOP stops: kFleet (the E-STOP button and keys) every robot the port reaches, the
/// picked one first; kPicked only the one the panels show.
enum class EstopScope { kFleet, kPicked };

class RobotPort {
 public:
  /// What a port is, for the window's panels (the controller does not branch on it).
  enum class Kind { kLocal, kRemote, kReplay };
  virtual ~RobotPort() = default;
  virtual Kind kind() const = 0;

  /// Starts the port's threads (the robot thread, the network link); stop() ends them.
  virtual void start() = 0;
  virtual void stop() = 0;

  // --- The link ---
  /// Connects to a robot on a serial port, pty or tcp:HOST:PORT (asynchronous); refused (logged)
  /// where the robot is not on a cable.
  virtual void connect(const std::string& port, int baud) = 0;
  virtual void disconnect() = 0;
  virtual RobotSnapshot snapshot() const = 0;

  // --- Driving: false (and logged) when refused ---
  /// Teleop: the command is re-sent every teleop period while held.
  virtual bool hold(double v_mps, double w_radps) = 0;
  /// Ends a hold: one STOP, then quiet.
  virtual void release() = 0;
  /// E-STOP on the wire, first of all; `had_robot` false: there was no robot to send it to.
  virtual Status estop(EstopScope scope, bool& had_robot) = 0;
  virtual void enableMotors(bool on) = 0;
  virtual void gripper(dev::arcos::GripperCmd cmd) = 0;
  /// Close, then lift once the paddles report closed (or after 2 s).
  virtual void grasp() = 0;
  /// A goal in the map frame (m) for the robot's navigation (the console's or the robot's own),
  /// with the heading to end in (rad) when given (a remote robot's /goal_pose carries none).
  virtual void goal(cv::Point2d goal, std::optional<double> yaw_rad) = 0;
  virtual void cancelGoal(const std::string& why) = 0;
  /// The wall-target mission (the console's runner or the robot's own).
  virtual bool startMission(servo::ControllerKind controller) = 0;
  virtual void abortMission(const std::string& why) = 0;
  virtual MissionSnapshot mission() const = 0;
  virtual bool missionActive() const = 0;
  /// A service of the robot's (/control/take, /record/start, …); its answer goes to the log.
  virtual bool call(const std::string& service) = 0;
  /// The console's parameters changed (the tuning forms): a robot that holds its own is told.
  virtual void parametersChanged() {}

  // --- Several robots behind one port (one robot: the defaults) ---
  /// Every robot's address, the driven one first; empty for a port of one robot.
  virtual std::vector<std::string> robots() const { return {}; }
  virtual int activeRobot() const { return 0; }
  virtual void selectRobot(int /*index*/) {}
  /// Whether each robot (in robots()' order) has its E-STOP latched by this console.
  virtual std::vector<bool> latches() const { return {}; }
  /// The other robots on the map, in their colours.
  virtual void fillOthers(map::MapScene& /*m*/) const {}
  /// The network link's state (round trip, frames dropped, who holds control); empty when local.
  virtual RemoteStatus networkStatus() const { return {}; }
};

}  // namespace waymark::console
