// The console controller, remote: the console attached to a robot over the network (waymark
// --agent ws://HOST:PORT), through the remote link service (remote_link.h). The robot's frames
// go through the cameras' own loops and pipelines here, its odometry and scans into localization
// and the map, as a replay's do (the feed sink); the operator's commands go back to it: teleop
// as a re-sent Twist (the robot's deadman stops it when they stop), E-STOP, goals, the mission's
// and the recorder's services, and every parameter changed in the tuning forms.
#include "console/controller_internal.h"
#include "common/stats.h"
#include "console/parameter_tables.h"
#include "console/view_topics.h"
#include "sim/world.h"

namespace waymark::console {

Status ConsoleController::startRemote(cv::Rect2d& bounds, double& robot_radius_m) {
  RemoteTopics topics;
  if (Status st = parseRemoteTopics(opt_.agent_topics, topics); !st) return st;
  sim::World world;
  if (Status st = useReferenceWorld(world, bounds, robot_radius_m); !st) return st;
  for (const auto& [camera, topic] : topics.cameras) addFedCamera(camera, "remote", world);
  {
    std::lock_guard<std::mutex> lk(remote_params_mu_);
    for (const auto& [name, v] : ParameterAccess(*this).get({})) remote_params_[name] = v;
  }
  const TlsTrust tls{opt_.agent_tls_ca, opt_.agent_tls_fingerprint};
  remote_ = std::make_unique<RemoteLink>(bus_, opt_.agent_url, tokenFor(opt_.agent_url), topics, opt_.teleop_period_ms, tls);
  RemoteLink::Hooks h;
  h.log = [this](LogLine::Level l, const std::string& s) { log(l, s); };
  h.sink = feed_sink_.get();
  h.lost = [this] {
    // The robot's deadman has stopped it; the console's own motion ends with the link.
    nav_.cancel("link lost");
    loc_.restart();
  };
  h.parameters = [this](const std::vector<std::pair<std::string, double>>& values) {
    // The robot's values become the forms' (and the local pipeline's, for the streamed frames),
    // and what was last sent to it; nothing goes back.
    std::lock_guard<std::mutex> lk(remote_params_mu_);
    applying_remote_params_ = true;
    ParameterAccess access(*this);
    int differ = 0;
    for (const auto& [name, v] : values) {
      const auto it = remote_params_.find(name);
      if (it == remote_params_.end()) continue;  // not one of ours (another robot's)
      if (it->second != v && access.set(name, v).empty()) ++differ;
    }
    for (const auto& [name, v] : access.get({})) remote_params_[name] = v;
    applying_remote_params_ = false;
    log(LogLine::kInfo, "remote: " + std::to_string(values.size()) + " parameters from the robot, " +
                            std::to_string(differ) + " differing from this console's");
  };
  h.mission = [this](const bus::MissionEvent& e) {
    // The Mission panel follows the robot's mission.
    MissionSnapshot m;
    {
      std::lock_guard<std::mutex> lk(remote_mission_mu_);
      MissionSnapshot& r = remote_mission_;
      for (int k = 0; k <= static_cast<int>(servo::MissionState::kFailed); ++k)
        if (e.state == servo::missionStateName(static_cast<servo::MissionState>(k)))
          r.state = static_cast<servo::MissionState>(k);
      const bool over = r.state == servo::MissionState::kDone || r.state == servo::MissionState::kFailed ||
                        r.state == servo::MissionState::kIdle;
      if (!r.active && !over) r.history.clear();  // a new mission
      r.active = !over;
      r.controller = "on the robot";
      r.reason = e.text;
      r.history.push_back({e.mission_time_s, r.state, e.text});
      if (r.history.size() > 200) r.history.erase(r.history.begin());
      m = r;
    }
    bus_.publish(kMissionViewTopic, bus::wallNs(steadySeconds()), std::move(m), bus::Delivery::kState);
  };
  log(LogLine::kInfo, "remote: attaching to the robot at " + opt_.agent_url +
                          (opt_.agent_token.empty() ? " (no token: this console watches)" : ""));
  remote_->start(std::move(h));
  if (!opt_.other_agents.empty()) {
    for (const std::string& url : robots()) {
      watches_.push_back(std::make_unique<RemotePoseWatch>(url, tokenFor(url), TlsTrust{opt_.agent_tls_ca, opt_.agent_tls_fingerprint}));
      watches_.back()->start();
    }
    log(LogLine::kInfo, "remote: " + std::to_string(watches_.size()) + " robots on the map; the panels show " + opt_.agent_url);
  }
  return Status::ok();
}

std::string ConsoleController::tokenFor(const std::string& url) const {
  return url.find("token=") != std::string::npos ? std::string() : opt_.agent_token;
}

std::vector<std::string> ConsoleController::robots() const {
  std::vector<std::string> all;
  if (!remote_) return all;
  all.push_back(opt_.agent_url);
  all.insert(all.end(), opt_.other_agents.begin(), opt_.other_agents.end());
  return all;
}

void ConsoleController::selectRobot(int index) {
  const std::vector<std::string> all = robots();
  if (index < 0 || index >= static_cast<int>(all.size()) || index == active_robot_) return;
  nav_.cancel("another robot picked");
  // The latch stays with its robot: the one left keeps it on the map and in the picker.
  const bool was_latched = remote_->estopLatched();
  if (was_latched && static_cast<size_t>(active_robot_) < watches_.size()) watches_[active_robot_]->estop();
  const bool latched = static_cast<size_t>(index) < watches_.size() && watches_[index]->latched();
  active_robot_ = index;
  remote_->retarget(all[index], tokenFor(all[index]));
  if (latched) remote_->estop();
  // The pose starts again from the new robot's codes; its track is its own. The map is the one
  // landmark map's, and grows with the new robot's scans.
  loc_.restart();
  loc_.restartOdometry();
  log(LogLine::kInfo, "remote: the panels show, and the operator drives, robot " + std::to_string(index + 1) + " at " +
                          all[index]);
}

void ConsoleController::fillOtherRobots(MapSnapshot& m) const {
  m.colour = active_robot_;
  for (size_t i = 0; i < watches_.size(); ++i) {
    if (static_cast<int>(i) == active_robot_) continue;
    widgets::OtherRobot o;
    if (!watches_[i]->pose(o.pose, o.live)) continue;
    o.name = "robot " + std::to_string(i + 1);
    o.colour = static_cast<int>(i);
    m.others.push_back(std::move(o));
  }
}

void ConsoleController::pushRemoteParameters() {
  if (!remote_ || applying_remote_params_) return;  // (the flag: set under the lock, on this thread)
  std::lock_guard<std::mutex> lk(remote_params_mu_);
  for (const auto& [name, v] : ParameterAccess(*this).get({})) {
    double& sent = remote_params_[name];
    if (sent == v) continue;
    sent = v;
    remote_->setParameter(name, v);
  }
}

MissionSnapshot ConsoleController::mission() const {
  if (!remote_) return mission_.snapshot();
  std::lock_guard<std::mutex> lk(remote_mission_mu_);
  return remote_mission_;
}

bool ConsoleController::missionActive() const {
  if (!remote_) return mission_.active();
  std::lock_guard<std::mutex> lk(remote_mission_mu_);
  return remote_mission_.active;
}

RemoteStatus ConsoleController::remoteStatus() const { return remote_ ? remote_->status() : RemoteStatus{}; }

bool ConsoleController::callRobotService(const std::string& service) {
  if (!remote_) {
    log(LogLine::kWarning, service + " refused: the console is not attached to a remote robot");
    return false;
  }
  return sendOrLog(remote_->call(service), service.c_str());
}

}  // namespace waymark::console
