// The console controller, part 2: the robot link, teleop, e-stop and the gripper.
#include "bus/topics.h"
#include "console/controller_internal.h"

#include <cmath>

#include "common/stats.h"
#include "sim/sim_nav.h"
#include "transport/pty_pair.h"

namespace waymark::console {

using dev::arcos::LinkState;

// ---------------------------------------------------------------------------------------------
// Robot

void ConsoleController::dropRobotLink() {
  std::lock_guard<std::mutex> ek(estop_mu_);
  robot_.reset();
  robot_tap_.reset();
  robot_link_.reset();
}

void ConsoleController::connectRobot(const std::string& port, int baud) {
  if (robot_connecting_.exchange(true)) return;
  robot_loop_.post([this, port, baud] {
    std::unique_ptr<dev::ByteStream> link;
    bool relatch = false;  // an E-STOP latched before stays latched on the new connection
    {
      std::lock_guard<std::mutex> lk(robot_mu_);
      relatch = robot_ && robot_->estopLatched();
      if (robot_) robot_->disconnect();
      dropRobotLink();
      robot_port_ = port;
      robot_baud_ = baud;
      robot_error_.clear();
    }
    log(LogLine::kInfo, "robot: connecting to " + port + " @ " + std::to_string(baud));
    dev::SerialSettings ss;
    ss.baud = baud;
    Status st = dev::openTransport(port, ss, link);
    if (!st) {
      std::lock_guard<std::mutex> lk(robot_mu_);
      robot_error_ = st.text();
      robot_connecting_ = false;
      log(LogLine::kError, "robot: " + st.text());
      return;
    }
    auto tap = std::make_unique<LinkTap>(*link, [this](bool to_device, const uint8_t* p, size_t n) {
      if (bus_.wanted(bus::kRobotLinkTopic))
        bus_.publish(bus::kRobotLinkTopic, bus::wallNs(steadySeconds()),
                     bus::LinkBytes{to_device, std::vector<uint8_t>(p, p + n)}, bus::Delivery::kReliable);
    });
    dev::arcos::RobotClientParams rp;
    rp.baud_rates.insert(rp.baud_rates.begin(), baud);
    if (!opt_.robot_model.empty() || !opt_.robot_params.empty()) {
      dev::arcos::RobotModel m;
      st = dev::arcos::resolveRobotModel(opt_.robot_model, opt_.robot_params, m);
      if (!st) {
        // Converting with the wrong units is silent and dangerous: refuse to connect.
        std::lock_guard<std::mutex> lk(robot_mu_);
        robot_error_ = "robot model: " + st.text();
        robot_connecting_ = false;
        log(LogLine::kError, robot_error_);
        return;
      }
      rp.model = m;
    }
    auto client = std::make_unique<dev::arcos::RobotClient>(*tap, rp);
    std::string identity;
    st = client->connect(&identity);
    std::lock_guard<std::mutex> lk(robot_mu_);
    {
      std::lock_guard<std::mutex> ek(estop_mu_);
      robot_link_ = std::move(link);
      robot_tap_ = std::move(tap);
      robot_ = std::move(client);
    }
    robot_connecting_ = false;
    if (!st) {
      robot_error_ = st.text();
      log(LogLine::kError, "robot: " + st.text());
      return;
    }
    log(LogLine::kInfo, "robot: connected to " + identity);
    const dev::arcos::RobotModel model = robot_->model();
    log(LogLine::kInfo, "robot: model " + dev::arcos::describeRobotModel(model));
    if (!robot_->modelWarning().empty()) log(LogLine::kWarning, "robot: " + robot_->modelWarning());
    if (!robot_->baudNote().empty()) log(LogLine::kInfo, "robot: " + robot_->baudNote());
    {
      // The footprint navigation keeps clear is the robot's own.
      std::lock_guard<std::mutex> nk(nav_mu_);
      robot_radius_m_ = model.radiusM();
      if (nav_) nav_->setFootprint(robot_radius_m_ + sim::kFootprintPadding, robot_radius_m_);
    }
    {
      // A new client counts its SIPs from one again, and its odometry from the robot's origin
      // (after a reboot, not where the last connection left it).
      std::lock_guard<std::mutex> lk2(loc_mu_);
      last_sip_count_ = 0;
      odom_stamp_ = 0;  // no turn rate across the restart
      filter_.restartOdometry();
    }
    if (relatch) robot_->estop();
    else robot_->enableMotors(true);
  });
}

void ConsoleController::disconnectRobot() {
  auto_reconnect_ = false;
  robot_loop_.post([this] {
    std::lock_guard<std::mutex> lk(robot_mu_);
    if (robot_) robot_->disconnect();
    log(LogLine::kInfo, "robot: disconnected");
  });
}

RobotSnapshot ConsoleController::robot() const {
  RobotSnapshot s;
  std::lock_guard<std::mutex> lk(robot_mu_);
  s.port = robot_port_;
  s.error = robot_error_;
  s.connecting = robot_connecting_;
  if (robot_) {
    s.link = robot_->linkState();
    s.state = robot_->state();
    s.stats = robot_->stats();
    s.identity = robot_->identity();
    s.model = robot_->model();
    s.model_warning = robot_->modelWarning();
    s.baud_note = robot_->baudNote();
    s.config = robot_->config();
    s.estop_latched = robot_->estopLatched();
  }
  if (robot_tap_) s.commands_sent = robot_tap_->commandsSent();
  {
    std::lock_guard<std::mutex> tk(teleop_mu_);
    s.teleop_held = held_;
  }
  return s;
}

dev::arcos::RobotModel ConsoleController::robotModel() const {
  std::lock_guard<std::mutex> lk(robot_mu_);
  return robot_ ? robot_->model() : dev::arcos::RobotModel{};
}

std::vector<SentCommand> ConsoleController::sentCommandsSince(double since) const {
  std::lock_guard<std::mutex> lk(robot_mu_);
  return robot_tap_ ? robot_tap_->sentSince(since) : std::vector<SentCommand>{};
}

std::string ConsoleController::simRobotPort() const { return robot_pty_ ? robot_pty_->slavePath() : ""; }
std::string ConsoleController::simLaserPort() const { return laser_pty_ ? laser_pty_->slavePath() : ""; }

bool ConsoleController::sendOrLog(const Status& st, const char* what) {
  if (!st) log(LogLine::kWarning, std::string(what) + " refused: " + st.text());
  return static_cast<bool>(st);
}

void ConsoleController::robotTick() {
  const double now = steadySeconds();
  // robot_ is replaced only on this thread (the connect jobs run here; shutdown after the loop
  // stops), so this thread reads it without robot_mu_. Holding that lock through the link's read
  // and a navigation step made every other thread's robot() wait for them (the window's
  // refresh among them).
  if (robot_) robot_->spinOnce(5);
  // No client at all: a reconnect whose port could not be opened (a USB adapter unplugged).
  const LinkState ls = robot_ ? robot_->linkState() : LinkState::kDisconnected;
  if (robot_ && ls != last_link_state_) {
    if (ls == LinkState::kConnected) auto_reconnect_ = false;
    if (ls == LinkState::kLost) {
      auto_reconnect_ = true;
      lost_since_ = now;
      log(LogLine::kError, "robot: LINK LOST (no SIP for " +
                               std::to_string(dev::arcos::RobotClientParams{}.link_lost_ms) +
                               " ms) — motion stopped, teleop refused until reconnected");
      {
        std::lock_guard<std::mutex> tk(teleop_mu_);
        held_ = false;
      }
      {
        std::lock_guard<std::mutex> nk(nav_mu_);
        if (nav_) nav_->cancel("link lost");
      }
      abortMission("robot link lost");
    }
    last_link_state_ = ls;
  }
  // A link lost for 3 s is connected again every 3 s until the robot answers (a robot that
  // restarted waits for a new handshake; one whose cable is back may still be open), unless the
  // operator disconnected it.
  if (auto_reconnect_ && ls != LinkState::kConnected && !robot_connecting_ && now - lost_since_ >= kReconnectS &&
      now - last_reconnect_ >= kReconnectS) {
    last_reconnect_ = now;
    log(LogLine::kWarning, "robot: no answer for " + std::to_string(static_cast<int>(now - lost_since_)) +
                               " s — connecting again (a robot that restarted needs a new handshake)");
    connectRobot(robot_port_, robot_baud_);
    return;
  }
  if (!robot_) return;
  const dev::arcos::RobotState rs = robot_->state();
  // Odometry into the filter, once per SIP.
  bool new_sip;
  {
    std::lock_guard<std::mutex> lk2(loc_mu_);
    new_sip = rs.sip_count != last_sip_count_;
    last_sip_count_ = rs.sip_count;
  }
  if (new_sip) applyOdometry(rs.stamp_s, {rs.x_m, rs.y_m, rs.theta_rad}, rs.v_mps);
  // Teleop hold: re-send at the configured period.
  {
    std::lock_guard<std::mutex> tk(teleop_mu_);
    if (held_ && now - last_hold_send_ >= teleop_period_ms_ / 1000.0 - 0.002) {
      if (!robot_->setVelocity(held_v_, held_w_)) held_ = false;
      last_hold_send_ = now;
    }
    if (grasp_pending_ && ((rs.gripstate & dev::arcos::kGripClosedBit) || now - grasp_started_ > 2.0)) {
      grasp_pending_ = false;
      sendOrLog(robot_->gripper(dev::arcos::kLiftUp), "lift");
    }
  }
  // Navigation at 10 Hz.
  if (now - last_nav_t_ >= 0.1) {
    last_nav_t_ = now;
    bool valid = false;
    const loc::Pose2D pose = currentPose(&valid);
    std::lock_guard<std::mutex> nk(nav_mu_);
    if (nav_ && nav_->state() == plan::NavState::kActive) {
      double w;
      {
        std::lock_guard<std::mutex> lk2(loc_mu_);
        w = odom_w_;
      }
      const plan::NavCommand cmd = nav_->update(now, pose, rs.v_mps, w);
      if (cmd.state == plan::NavState::kActive) {
        robot_->setVelocity(cmd.v, cmd.w);
      } else {
        robot_->stop();
        log(cmd.state == plan::NavState::kReached ? LogLine::kInfo : LogLine::kWarning,
            std::string("navigation: ") + plan::navStateName(cmd.state) +
                (cmd.reason.empty() ? "" : " — " + cmd.reason));
      }
    }
    notePose(pose);
  }
}

void ConsoleController::applyOdometry(double stamp_s, const loc::Pose2D& odom, double v) {
  std::lock_guard<std::mutex> lk(loc_mu_);
  // The turn rate from successive headings.
  if (odom_stamp_ > 0 && stamp_s > odom_stamp_) odom_w_ = std::remainder(odom.yaw - odom_.yaw, 2 * M_PI) / (stamp_s - odom_stamp_);
  odom_ = odom;
  odom_stamp_ = stamp_s;
  filter_.addOdometry(stamp_s, odom_);
  if (filter_.odometryResets() != odometry_resets_logged_) {
    odometry_resets_logged_ = filter_.odometryResets();
    log(LogLine::kWarning, "robot: its odometry restarted (a new connection, or a reboot that starts it at the "
                           "origin): the pose is kept and the odometry re-anchored");
  }
  const uint64_t stamp = bus::wallNs(stamp_s);
  bus_.publish(bus::kOdomTopic, stamp, bus::Odometry{odom_, v, odom_w_});
  if (filter_.initialised())
    bus_.publish(bus::kPoseTopic, stamp, bus::FusedPose{filter_.pose(), odom_, filter_.covariance()});
}

void ConsoleController::notePose(const loc::Pose2D& pose) {
  std::lock_guard<std::mutex> lk(loc_mu_);
  if (trajectory_.empty() || std::hypot(trajectory_.back().x - pose.x, trajectory_.back().y - pose.y) > 0.02)
    trajectory_.push_back({pose.x, pose.y});
  if (trajectory_.size() > 20000) trajectory_.erase(trajectory_.begin(), trajectory_.begin() + 5000);
}

bool ConsoleController::holdMotion(double v, double w) {
  if (refuseInReplay("teleop")) return false;
  std::lock_guard<std::mutex> lk(robot_mu_);
  if (!robot_ || robot_->linkState() != LinkState::kConnected) {
    log(LogLine::kWarning, "teleop refused: the robot link is not connected");
    return false;
  }
  {
    std::lock_guard<std::mutex> nk(nav_mu_);
    if (nav_ && nav_->state() == plan::NavState::kActive) nav_->cancel("teleop took over");
  }
  const Status st = robot_->setVelocity(v, w);
  if (!sendOrLog(st, "teleop")) return false;
  publishCommand({"teleop", v, w});
  std::lock_guard<std::mutex> tk(teleop_mu_);
  held_ = true;
  held_v_ = v;
  held_w_ = w;
  last_hold_send_ = steadySeconds();
  return true;
}

void ConsoleController::releaseMotion() {
  bool was_held;
  {
    std::lock_guard<std::mutex> tk(teleop_mu_);
    was_held = held_;
    held_ = false;
  }
  if (!was_held) return;
  publishCommand({"stop"});
  std::lock_guard<std::mutex> lk(robot_mu_);
  if (robot_) robot_->stop();
}

void ConsoleController::estop() {
  // The wire first, under the one lock that nothing slow holds; then everything that could
  // command motion is cancelled (the client refuses motion while the latch holds meanwhile).
  Status st{StatusCode::kIoError, "no robot link"};
  bool have_robot;
  {
    std::lock_guard<std::mutex> ek(estop_mu_);
    have_robot = robot_ != nullptr;
    if (have_robot) st = robot_->estop();
  }
  estop_flag_ = true;
  publishCommand({"estop"});
  {
    std::lock_guard<std::mutex> tk(teleop_mu_);
    held_ = false;
    grasp_pending_ = false;
  }
  abortMission("e-stop");
  {
    std::lock_guard<std::mutex> nk(nav_mu_);
    if (nav_) nav_->cancel("e-stop");
  }
  if (!have_robot) {
    log(LogLine::kError, "E-STOP: no robot link — use the robot's own stop button");
    return;
  }
  log(st ? LogLine::kWarning : LogLine::kError,
      st ? "E-STOP sent; motion refused until the motors are enabled again"
         : "E-STOP could not be sent (" + st.text() + ") — the robot's watchdog stops it when the link is dead");
}

void ConsoleController::enableMotors(bool on) {
  if (refuseInReplay("motors")) return;
  publishCommand({on ? "motors_on" : "motors_off"});
  std::lock_guard<std::mutex> lk(robot_mu_);
  if (robot_) sendOrLog(robot_->enableMotors(on), on ? "motors on" : "motors off");
}

void ConsoleController::gripper(dev::arcos::GripperCmd cmd) {
  if (refuseInReplay("gripper")) return;
  publishCommand({"gripper", 0, 0, 0, 0, std::to_string(static_cast<int>(cmd))});
  std::lock_guard<std::mutex> lk(robot_mu_);
  if (robot_) sendOrLog(robot_->gripper(cmd), "gripper");
}

void ConsoleController::grasp() {
  if (refuseInReplay("grasp")) return;
  publishCommand({"grasp"});
  std::lock_guard<std::mutex> lk(robot_mu_);
  if (!robot_ || !sendOrLog(robot_->gripper(dev::arcos::kGripClose), "grasp")) return;
  std::lock_guard<std::mutex> tk(teleop_mu_);
  grasp_pending_ = true;
  grasp_started_ = steadySeconds();
}

void ConsoleController::publishCommand(bus::OperatorCommand c) {
  bus_.publish(bus::kCommandsTopic, bus::wallNs(steadySeconds()), std::move(c), bus::Delivery::kReliable);
}

}  // namespace waymark::console
