// The console controller, remote: the console attached to a robot over the network (waymark
// --agent ws://HOST:PORT), through the remote robot port (remote_robot.h). The robot's frames go
// through the cameras' own loops and pipelines here, its odometry and scans into localization and
// the map, as a replay's do (the feed sink); the port sends the operator's commands and every
// parameter changed in the tuning forms back to it.
#include "console/controller_internal.h"
#include "console/parameter_tables.h"
#include "console/remote_robot.h"
#include "sim/world.h"

namespace waymark::console {

Status ConsoleController::startRemote(cv::Rect2d& bounds, double& robot_radius_m) {
  RemoteRobot::Env env;
  if (Status st = parseRemoteTopics(opt_.agent_topics, env.topics); !st) return st;
  sim::World world;
  if (Status st = useReferenceWorld(world, bounds, robot_radius_m); !st) return st;
  for (const auto& [camera, topic] : env.topics.cameras) addFedCamera(camera, "remote", world);
  env.bus = &bus_;
  env.url = opt_.agent_url;
  env.other_agents = opt_.other_agents;
  env.token = opt_.agent_token;
  env.tls = TlsTrust{opt_.agent_tls_ca, opt_.agent_tls_fingerprint};
  env.teleop_period_ms = opt_.teleop_period_ms;
  env.log = [this](LogLine::Level l, const std::string& s) { log(l, s); };
  env.sink = feed_sink_.get();
  env.lost = [this] {
    // The robot's deadman has stopped it; the console's own motion ends with the link.
    nav_.cancel("link lost");
    loc_.restart();
  };
  env.picked = [this] {
    nav_.cancel("another robot picked");
    loc_.restart();
    loc_.restartOdometry();
  };
  env.get_parameters = [this] { return ParameterAccess(tuning()).get({}); };
  env.set_parameter = [this](const std::string& name, double v) {
    return ParameterAccess(tuning()).set(name, v);
  };
  drive_->setPort(std::make_unique<RemoteRobot>(std::move(env)));
  return Status::ok();
}

}  // namespace waymark::console
