// The console controller, part 2: the robot, through the robot link service (robot_link.h), and
// what the console does on its ticks and events: odometry into localization, navigation at
// 10 Hz, and the E-STOP's and a lost link's policy.
#include "bus/topics.h"
#include "console/controller_internal.h"

#include <cmath>

#include "common/stats.h"
#include "sim/sim_nav.h"
#include "transport/pty_pair.h"

namespace waymark::console {

using dev::arcos::LinkState;

void ConsoleController::startRobotLink() {
  RobotLink::Hooks h;
  h.log = [this](LogLine::Level l, const std::string& s) { log(l, s); };
  h.connected = [this](const dev::arcos::RobotModel& model) {
    nav_.setRobotRadius(model.radiusM());  // the footprint navigation keeps clear is the robot's own
    // A new client counts its SIPs from one again, and its odometry from the robot's origin
    // (after a reboot, not where the last connection left it).
    loc_.restartOdometry();
  };
  h.lost = [this] {
    nav_.cancel("link lost");
    abortMission("robot link lost");
  };
  h.tick = [this](double now, const dev::arcos::RobotState& rs) { robotTick(now, rs); };
  link_.start(std::move(h));
}

void ConsoleController::connectRobot(const std::string& port, int baud) {
  if (refuseInReplay("connecting a robot")) return;
  if (remote_) {
    log(LogLine::kWarning, "connecting a robot refused: the console is attached to " + opt_.agent_url);
    return;
  }
  link_.connect(port, baud);
}

void ConsoleController::disconnectRobot() { link_.disconnect(); }
RobotSnapshot ConsoleController::robot() const { return remote_ ? remote_->snapshot() : link_.snapshot(); }
dev::arcos::RobotModel ConsoleController::robotModel() const { return link_.model(); }
std::vector<SentCommand> ConsoleController::sentCommandsSince(double since) const { return link_.sentSince(since); }
std::string ConsoleController::simRobotPort() const { return sim_.robotPort(); }
std::string ConsoleController::simLaserPort() const { return sim_.laserPort(); }

bool ConsoleController::sendOrLog(const Status& st, const char* what) {
  if (!st) log(LogLine::kWarning, std::string(what) + " refused: " + st.text());
  return static_cast<bool>(st);
}

void ConsoleController::robotTick(double now, const dev::arcos::RobotState& rs) {
  // Odometry into the filter, once per SIP.
  if (loc_.newSip(rs.sip_count)) loc_.odometry(rs.stamp_s, {rs.x_m, rs.y_m, rs.theta_rad}, rs.v_mps);
  // Navigation at 10 Hz.
  if (now - last_nav_t_ < 0.1) return;
  last_nav_t_ = now;
  const loc::Pose2D pose = loc_.pose();
  const double w = loc_.turnRate();
  auto what = [](const plan::NavCommand& c) {
    return std::string("navigation: ") + plan::navStateName(c.state) + (c.reason.empty() ? "" : " — " + c.reason);
  };
  const auto cmd = nav_.update(now, pose, rs.v_mps, w, [&](const plan::NavCommand& c) {
    if (c.state == plan::NavState::kActive) link_.setVelocity(c.v, c.w);
    else link_.stopRobot(what(c));
  });
  if (cmd && cmd->state != plan::NavState::kActive)
    log(cmd->state == plan::NavState::kReached ? LogLine::kInfo : LogLine::kWarning, what(*cmd));
  loc_.notePose(pose);
}

bool ConsoleController::holdMotion(double v, double w) {
  if (refuseInReplay("teleop")) return false;
  if (remote_) {
    if (remote_->estopLatched()) {
      log(LogLine::kWarning, "teleop refused: E-STOP latched (Motors on to drive again)");
      return false;
    }
    return sendOrLog(remote_->hold(v, w), "teleop");
  }
  if (!link_.connected()) {
    log(LogLine::kWarning, "teleop refused: the robot link is not connected");
    return false;
  }
  nav_.cancel("teleop took over");
  return sendOrLog(link_.hold(v, w), "teleop");
}

void ConsoleController::releaseMotion() {
  if (remote_) remote_->release();
  else link_.release();
}

void ConsoleController::estop(EstopScope scope) {
  // The wire first, under the one lock that nothing slow holds; then everything that could
  // command motion is cancelled (the client refuses motion while the latch holds meanwhile).
  bool have_robot = false;
  Status st{StatusCode::kIoError, "no robot link"};
  if (remote_) {
    st = remote_->estop();
    have_robot = true;
    // The fleet's stop: every other robot on its own connection (the picked one's is above).
    for (size_t i = 0; scope == EstopScope::kFleet && i < watches_.size(); ++i) {
      if (static_cast<int>(i) == active_robot_) continue;
      if (Status w = watches_[i]->estop(); !w) log(LogLine::kError, "E-STOP robot " + std::to_string(i + 1) + ": " + w.text());
    }
  } else {
    st = link_.estop(have_robot);
  }
  mission_.estop();
  nav_.cancel("e-stop");
  if (!have_robot) {
    log(LogLine::kError, "E-STOP: no robot link — use the robot's own stop button");
    return;
  }
  log(st ? LogLine::kWarning : LogLine::kError,
      st ? "E-STOP sent; motion refused until the motors are enabled again"
         : "E-STOP could not be sent (" + st.text() + ") — the robot's watchdog stops it when the link is dead");
}

std::vector<bool> ConsoleController::robotLatches() const {
  std::vector<bool> out;
  for (size_t i = 0; i < watches_.size(); ++i)
    out.push_back(static_cast<int>(i) == active_robot_ ? remote_->estopLatched() : watches_[i]->latched());
  return out;
}

void ConsoleController::enableMotors(bool on) {
  if (refuseInReplay("motors")) return;
  if (on && static_cast<size_t>(active_robot_) < watches_.size()) watches_[active_robot_]->clearLatch();
  sendOrLog(remote_ ? remote_->enableMotors(on) : link_.enableMotors(on), on ? "motors on" : "motors off");
}

void ConsoleController::gripper(dev::arcos::GripperCmd cmd) {
  if (refuseInReplay("gripper")) return;
  if (remote_) {
    const std::string name = dev::arcos::gripperCommandName(cmd);
    if (name.empty()) log(LogLine::kWarning, "gripper refused: that command is not offered over the network");
    else sendOrLog(remote_->gripper(name), "gripper");
    return;
  }
  sendOrLog(link_.gripper(cmd), "gripper");
}

void ConsoleController::grasp() {
  if (refuseInReplay("grasp")) return;
  if (remote_) {
    sendOrLog(remote_->gripper("grasp"), "grasp");
    return;
  }
  sendOrLog(link_.grasp(), "grasp");
}

void ConsoleController::publishCommand(bus::OperatorCommand c) {
  bus_.publish(bus::kCommandsTopic, bus::wallNs(steadySeconds()), std::move(c), bus::Delivery::kReliable);
}

}  // namespace waymark::console
