// The console controller, remote: the console attached to a robot over the network (waymark
// --agent ws://HOST:PORT), through the remote link service (remote_link.h). The robot's frames
// go through the cameras' own loops and pipelines here, its odometry and scans into localization
// and the map, as a replay's do (the feed sink); the operator's commands go back to it: teleop
// as a re-sent Twist (the robot's deadman stops it when they stop), E-STOP, goals, the mission's
// and the recorder's services, and every parameter changed in the tuning forms.
#include "console/controller_internal.h"
#include "console/parameter_tables.h"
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
  remote_ = std::make_unique<RemoteLink>(bus_, opt_.agent_url, opt_.agent_token, topics, opt_.teleop_period_ms);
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
  log(LogLine::kInfo, "remote: attaching to the robot at " + opt_.agent_url +
                          (opt_.agent_token.empty() ? " (no token: this console watches)" : ""));
  remote_->start(std::move(h));
  return Status::ok();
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

RemoteStatus ConsoleController::remoteStatus() const { return remote_ ? remote_->status() : RemoteStatus{}; }

bool ConsoleController::callRobotService(const std::string& service) {
  if (!remote_) {
    log(LogLine::kWarning, service + " refused: the console is not attached to a remote robot");
    return false;
  }
  return sendOrLog(remote_->call(service), service.c_str());
}

}  // namespace waymark::console
