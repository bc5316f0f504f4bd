// The console controller, part 3: the wall-target mission, through the mission runner service
// (mission_runner.h); here only what the console checks before a start, and the runner's view of
// the other services.
#include "console/controller_internal.h"

#include "common/stats.h"

namespace waymark::console {

using dev::arcos::LinkState;

void ConsoleController::setupMission() {
  MissionRunner::Env env;
  env.log = [this](LogLine::Level l, const std::string& s) { log(l, s); };
  env.sense = [this] {
    const RobotSnapshot r = robot();
    servo::RobotSense s;
    s.w = loc_.turnRate();
    s.link_ok = r.link == LinkState::kConnected;
    s.v = r.state.v_mps;
    const dev::arcos::GripperStatus g = dev::arcos::gripperStatus(r.state);
    s.gripper_present = g.present;
    s.paddles_open = g.open;
    s.paddles_closed = g.closed;
    s.lift_up = g.lift_up;
    s.lift_down = g.lift_down;
    s.beam_broken = g.inner_beam || g.outer_beam;
    s.nav = navState();
    return s;
  };
  env.pipeline = [this] { return params(); };
  env.go = [this](cv::Point2d goal, std::optional<double> yaw) { nav_.setGoal(goal, yaw); };
  env.cancel_navigation = [this](const std::string& why) { nav_.cancel(why); };
  mission_.setEnv(std::move(env));
}

bool ConsoleController::startMission(servo::ControllerKind controller) {
  if (refuseInReplay("mission")) return false;
  if (remote_) {
    // The mission runs on the robot, by its forward camera and its own settings.
    if (controller != servo::ControllerKind::kProportional)
      log(LogLine::kWarning, "mission: the robot runs its own controller (proportional), not " +
                                 std::string(servo::controllerName(controller)));
    return callRobotService("/mission/start");
  }
  bool has_front = false;
  for (const auto& c : cameras_) has_front = has_front || c->role() == CameraRole::kFront;
  if (!has_front) {
    log(LogLine::kWarning, "mission refused: no forward camera");
    return false;
  }
  if (!link_.connected()) {
    log(LogLine::kWarning, "mission refused: the robot link is not connected");
    return false;
  }
  link_.release();  // the mission has the wheels now
  publishCommand({bus::CommandKind::kMissionStart, 0, 0, 0, 0, servo::controllerName(controller)});
  mission_.start(controller);
  return true;
}

void ConsoleController::abortMission(const std::string& why) {
  if (remote_) sendOrLog(remote_->call("/mission/abort"), "aborting the mission");
  mission_.abort(why);
}

void ConsoleController::setMissionTuning(const MissionTuning& t) {
  mission_.setTuning(t);
  pushRemoteParameters();
}

}  // namespace waymark::console
