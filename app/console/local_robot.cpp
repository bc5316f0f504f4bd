// The local robot port (local_robot.h): the robot link's commands with the console's checks, and
// what the console does on the link's ticks and events.
#include "console/local_robot.h"

#include <cstdio>

#include "bus/topics.h"
#include "common/stats.h"

namespace waymark::console {

void LocalRobot::start() {
  RobotLink::Hooks h;
  h.log = env_.log;
  h.connected = [this](const dev::arcos::RobotModel& model) {
    env_.nav->setRobotRadius(
        model.radiusM());  // the footprint navigation keeps clear is the robot's own
    // A new client counts its SIPs from one again, and its odometry from the robot's origin
    // (after a reboot, not where the last connection left it).
    env_.loc->restartOdometry();
  };
  h.lost = [this] {
    env_.nav->cancel("link lost");
    abortMission("robot link lost");
  };
  h.tick = [this](double now, const dev::arcos::RobotState& rs) { tick(now, rs); };
  env_.link->start(std::move(h));
}

void LocalRobot::tick(double now, const dev::arcos::RobotState& rs) {
  Localization& loc = *env_.loc;
  // Odometry into the filter, once per SIP.
  if (loc.newSip(rs.sip_count)) loc.odometry(rs.stamp_s, {rs.x_m, rs.y_m, rs.theta_rad}, rs.v_mps);
  // Navigation at 10 Hz.
  if (now - last_nav_t_ < 0.1) return;
  last_nav_t_ = now;
  const loc::Pose2D pose = loc.pose();
  const double w = loc.turnRate();
  auto what = [](const plan::NavCommand& c) {
    return std::string("navigation: ") + plan::navStateName(c.state) +
           (c.reason.empty() ? "" : " — " + c.reason);
  };
  const auto cmd = env_.nav->update(now, pose, rs.v_mps, w, [&](const plan::NavCommand& c) {
    if (c.state == plan::NavState::kActive)
      env_.link->drive(c.v, c.w);
    else
      env_.link->stopRobot(what(c));
  });
  if (cmd && cmd->state != plan::NavState::kActive)
    log(cmd->state == plan::NavState::kReached ? LogLine::kInfo : LogLine::kWarning, what(*cmd));
  loc.notePose(pose);
}

bool LocalRobot::sendOrLog(const Status& st, const std::string& what) const {
  if (!st) log(LogLine::kWarning, what + " refused: " + st.text());
  return static_cast<bool>(st);
}

void LocalRobot::publishCommand(bus::OperatorCommand c) {
  console::publishCommand(*env_.bus, std::move(c));
}

bool LocalRobot::hold(double v, double w) {
  if (!env_.link->connected()) {
    log(LogLine::kWarning, "teleop refused: the robot link is not connected");
    return false;
  }
  env_.nav->cancel("teleop took over");
  return sendOrLog(env_.link->hold(v, w), "teleop");
}

Status LocalRobot::estop(EstopScope, bool& had_robot) {
  return env_.link->estop(had_robot);
}

void LocalRobot::enableMotors(bool on) {
  sendOrLog(env_.link->enableMotors(on), on ? "motors on" : "motors off");
}

void LocalRobot::gripper(dev::arcos::GripperCmd cmd) {
  sendOrLog(env_.link->gripper(cmd), "gripper");
}

void LocalRobot::grasp() {
  sendOrLog(env_.link->grasp(), "grasp");
}

void LocalRobot::goal(cv::Point2d goal, std::optional<double> yaw_rad) {
  if (!env_.link->connected()) {
    log(LogLine::kWarning, "goal refused: the robot link is not connected");
    return;
  }
  env_.link->release();  // navigation has the wheels now
  publishCommand({bus::CommandKind::kGoal, 0, 0, goal.x, goal.y});
  env_.nav->setGoal(goal, yaw_rad);
  char buf[96];
  std::snprintf(buf, sizeof buf, "navigation: goal (%.2f, %.2f) m", goal.x, goal.y);
  log(LogLine::kInfo, buf);
}

void LocalRobot::cancelGoal(const std::string& why) {
  if (!env_.nav->cancel(why)) return;
  publishCommand({bus::CommandKind::kCancelGoal, 0, 0, 0, 0, why});
  env_.link->stopRobot("navigation: " + why);
  log(LogLine::kInfo, "navigation: " + why);
}

bool LocalRobot::startMission(servo::ControllerKind controller) {
  if (!env_.has_front_camera()) {
    log(LogLine::kWarning, "mission refused: no forward camera");
    return false;
  }
  if (!env_.link->connected()) {
    log(LogLine::kWarning, "mission refused: the robot link is not connected");
    return false;
  }
  env_.link->release();  // the mission has the wheels now
  publishCommand({bus::CommandKind::kMissionStart, 0, 0, 0, 0, servo::controllerName(controller)});
  env_.mission->start(controller);
  return true;
}

bool LocalRobot::call(const std::string& service) {
  log(LogLine::kWarning, service + " refused: the console is not attached to a remote robot");
  return false;
}

}  // namespace waymark::console
