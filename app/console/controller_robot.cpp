// The console controller, part 2: the robot, through its port (robot_port.h: the local link, a
// remote robot or a replay); the window commands it through the robot drive (robot_drive.h).
#include "console/controller_internal.h"
#include "console/local_robot.h"

namespace waymark::console {

std::unique_ptr<RobotPort> ConsoleController::makeLocalRobot() {
  LocalRobot::Env env;
  env.bus = &bus_;
  env.link = &link_;
  env.nav = &nav_;
  env.loc = &loc_;
  env.mission = &mission_;
  env.log = [this](LogLine::Level l, const std::string& s) { log(l, s); };
  env.has_front_camera = [this] {
    bool has_front = false;
    for (const auto& c : cameras_) has_front = has_front || c->role() == CameraRole::kFront;
    return has_front;
  };
  return std::make_unique<LocalRobot>(std::move(env));
}

RobotSnapshot ConsoleController::robot() const {
  return drive_->port().snapshot();
}
MissionSnapshot ConsoleController::mission() const {
  return drive_->port().mission();
}
bool ConsoleController::missionActive() const {
  return drive_->port().missionActive();
}

}  // namespace waymark::console
