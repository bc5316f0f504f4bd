// The remote robot port (remote_robot.h): commands to the robot over the network, the fleet's
// picks and E-STOP, its parameters both ways, and its mission's events for the Mission panel.
#include "console/remote_robot.h"

#include "common/stats.h"
#include "console/view_topics.h"

namespace waymark::console {

RemoteRobot::RemoteRobot(Env env) : env_(std::move(env)) {
  {
    std::lock_guard<std::mutex> lk(params_mu_);
    for (const auto& [name, v] : env_.get_parameters()) params_[name] = v;
  }
  link_ = std::make_unique<RemoteLink>(*env_.bus, env_.url, tokenFor(env_.url), env_.topics,
                                       env_.teleop_period_ms, env_.tls);
}

void RemoteRobot::start() {
  RemoteLink::Hooks h;
  h.log = env_.log;
  h.sink = env_.sink;
  h.lost = env_.lost;
  h.parameters = [this](const Values& values) { takeParameters(values); };
  h.mission = [this](const bus::MissionEvent& e) { missionEvent(e); };
  log(LogLine::kInfo, "remote: attaching to the robot at " + env_.url +
                          (env_.token.empty() ? " (no token: this console watches)" : ""));
  link_->start(std::move(h));
  if (!env_.other_agents.empty()) {
    for (const std::string& url : robots()) {
      watches_.push_back(std::make_unique<RemotePoseWatch>(url, tokenFor(url), env_.tls));
      watches_.back()->start();
    }
    log(LogLine::kInfo, "remote: " + std::to_string(watches_.size()) +
                            " robots on the map; the panels show " + env_.url);
  }
}

void RemoteRobot::stop() {
  link_->stop();
  for (auto& w : watches_) w->stop();
}

void RemoteRobot::takeParameters(const Values& values) {
  // The robot's values become the forms' (and the local pipeline's, for the streamed frames),
  // and what was last sent to it; nothing goes back.
  std::lock_guard<std::mutex> lk(params_mu_);
  applying_params_ = true;
  int differ = 0;
  for (const auto& [name, v] : values) {
    const auto it = params_.find(name);
    if (it == params_.end()) continue;  // not one of ours (another robot's)
    if (it->second != v && env_.set_parameter(name, v).empty()) ++differ;
  }
  for (const auto& [name, v] : env_.get_parameters()) params_[name] = v;
  applying_params_ = false;
  log(LogLine::kInfo, "remote: " + std::to_string(values.size()) + " parameters from the robot, " +
                          std::to_string(differ) + " differing from this console's");
}

void RemoteRobot::missionEvent(const bus::MissionEvent& e) {
  MissionSnapshot m;
  {
    std::lock_guard<std::mutex> lk(mission_mu_);
    MissionSnapshot& r = mission_;
    for (int k = 0; k <= static_cast<int>(servo::MissionState::kFailed); ++k)
      if (e.state == servo::missionStateName(static_cast<servo::MissionState>(k)))
        r.state = static_cast<servo::MissionState>(k);
    const bool over = r.state == servo::MissionState::kDone ||
                      r.state == servo::MissionState::kFailed ||
                      r.state == servo::MissionState::kIdle;
    if (!r.active && !over) r.history.clear();  // a new mission
    r.active = !over;
    r.controller = "on the robot";
    r.reason = e.text;
    r.history.push_back({e.mission_time_s, r.state, e.text});
    if (r.history.size() > 200) r.history.erase(r.history.begin());
    m = r;
  }
  env_.bus->publish(kMissionViewTopic, bus::wallNs(steadySeconds()), std::move(m),
                    bus::Delivery::kState);
}

bool RemoteRobot::sendOrLog(const Status& st, const std::string& what) const {
  if (!st) log(LogLine::kWarning, what + " refused: " + st.text());
  return static_cast<bool>(st);
}

void RemoteRobot::connect(const std::string&, int) {
  log(LogLine::kWarning, "connecting a robot refused: the console is attached to " + env_.url);
}

bool RemoteRobot::hold(double v, double w) {
  if (link_->estopLatched()) {
    log(LogLine::kWarning, "teleop refused: E-STOP latched (Motors on to drive again)");
    return false;
  }
  if (!sendOrLog(link_->hold(v, w), "teleop")) return false;
  publish({bus::CommandKind::kTeleop, v, w});
  return true;
}

void RemoteRobot::release() {
  if (link_->release()) publish({bus::CommandKind::kStop, 0, 0, 0, 0, "teleop released"});
}

Status RemoteRobot::estop(EstopScope scope, bool& had_robot) {
  const Status st = link_->estop();
  had_robot = true;
  // The fleet's stop: every other robot on its own connection (the picked one's is above).
  for (size_t i = 0; scope == EstopScope::kFleet && i < watches_.size(); ++i) {
    if (static_cast<int>(i) == active_robot_) continue;
    if (Status w = watches_[i]->estop(); !w)
      log(LogLine::kError, "E-STOP robot " + std::to_string(i + 1) + ": " + w.text());
  }
  publish({bus::CommandKind::kEstop});  // (every robot's stop is out before anything else)
  return st;
}

void RemoteRobot::enableMotors(bool on) {
  if (on && static_cast<size_t>(active_robot_) < watches_.size())
    watches_[active_robot_]->clearLatch();
  publish({on ? bus::CommandKind::kMotorsOn : bus::CommandKind::kMotorsOff});
  sendOrLog(link_->enableMotors(on), on ? "motors on" : "motors off");
}

void RemoteRobot::gripper(dev::arcos::GripperCmd cmd) {
  const std::string name = dev::arcos::gripperCommandName(cmd);
  if (name.empty())
    log(LogLine::kWarning, "gripper refused: that command is not offered over the network");
  else if (sendOrLog(link_->gripper(name), "gripper"))
    publish({bus::CommandKind::kGripper, 0, 0, 0, 0, std::to_string(static_cast<int>(cmd))});
}

void RemoteRobot::grasp() {
  if (sendOrLog(link_->gripper("grasp"), "grasp")) publish({bus::CommandKind::kGrasp});
}

void RemoteRobot::goal(cv::Point2d goal, std::optional<double> /*yaw_rad*/) {
  // The robot's own navigation takes it (Waymark's agent; /goal_pose is also Nav2's).
  if (sendOrLog(link_->goal(goal.x, goal.y), "goal"))
    publish({bus::CommandKind::kGoal, 0, 0, goal.x, goal.y});
}

void RemoteRobot::cancelGoal(const std::string& why) {
  if (sendOrLog(link_->call(bus::kGoalCancel), "cancelling the goal"))
    publish({bus::CommandKind::kCancelGoal, 0, 0, 0, 0, why});
}

bool RemoteRobot::startMission(servo::ControllerKind controller) {
  // The mission runs on the robot, by its forward camera and its own settings.
  if (controller != servo::ControllerKind::kProportional)
    log(LogLine::kWarning, "mission: the robot runs its own controller (proportional), not " +
                               std::string(servo::controllerName(controller)));
  if (!call(bus::kMissionStart)) return false;
  publish({bus::CommandKind::kMissionStart, 0, 0, 0, 0,
           servo::controllerName(servo::ControllerKind::kProportional)});
  return true;
}

MissionSnapshot RemoteRobot::mission() const {
  std::lock_guard<std::mutex> lk(mission_mu_);
  return mission_;
}

bool RemoteRobot::missionActive() const {
  std::lock_guard<std::mutex> lk(mission_mu_);
  return mission_.active;
}

void RemoteRobot::parametersChanged() {
  if (applying_params_) return;  // (the flag: set under the lock, on this thread)
  std::lock_guard<std::mutex> lk(params_mu_);
  for (const auto& [name, v] : env_.get_parameters()) {
    double& sent = params_[name];
    if (sent == v) continue;
    sent = v;
    link_->setParameter(name, v);
  }
}

std::string RemoteRobot::tokenFor(const std::string& url) const {
  return url.find("token=") != std::string::npos ? std::string() : env_.token;
}

std::vector<std::string> RemoteRobot::robots() const {
  std::vector<std::string> all{env_.url};
  all.insert(all.end(), env_.other_agents.begin(), env_.other_agents.end());
  return all;
}

void RemoteRobot::selectRobot(int index) {
  const std::vector<std::string> all = robots();
  if (index < 0 || index >= static_cast<int>(all.size()) || index == active_robot_) return;
  // The latch stays with its robot: the one left keeps it on the map and in the picker.
  const bool was_latched = link_->estopLatched();
  if (was_latched && static_cast<size_t>(active_robot_) < watches_.size())
    if (const Status st = watches_[active_robot_]->estop(); !st)
      log(LogLine::kWarning, "E-STOP robot " + std::to_string(active_robot_ + 1) +
                                 " (kept latched here): " + st.text());
  // The robot picked comes with its own latch (its agent holds it too).
  const bool latched = static_cast<size_t>(index) < watches_.size() && watches_[index]->latched();
  active_robot_ = index;
  link_->retarget(all[index], tokenFor(all[index]), latched);
  // The pose starts again from the new robot's codes; its track is its own. The map is the one
  // landmark map's, and grows with the new robot's scans.
  if (env_.picked) env_.picked();
  log(LogLine::kInfo, "remote: the panels show, and the operator drives, robot " +
                          std::to_string(index + 1) + " at " + all[index]);
}

std::vector<bool> RemoteRobot::latches() const {
  std::vector<bool> out;
  for (size_t i = 0; i < watches_.size(); ++i)
    out.push_back(static_cast<int>(i) == active_robot_ ? link_->estopLatched()
                                                       : watches_[i]->latched());
  return out;
}

void RemoteRobot::fillOthers(map::MapScene& m) const {
  for (size_t i = 0; i < watches_.size(); ++i) {
    if (static_cast<int>(i) == active_robot_) continue;
    map::OtherRobot o;
    if (!watches_[i]->pose(o.pose, o.live)) continue;
    o.name = "robot " + std::to_string(i + 1);
    o.colour = static_cast<int>(i);
    m.others.push_back(std::move(o));
  }
}

}  // namespace waymark::console
