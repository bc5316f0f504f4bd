// The console controller, part 2: the robot, through its port (robot_port.h: the local link, a
// remote robot or a replay), and the E-STOP's policy over every service that commands motion.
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

void ConsoleController::connectRobot(const std::string& port, int baud) { robot_->connect(port, baud); }
void ConsoleController::disconnectRobot() { robot_->disconnect(); }
RobotSnapshot ConsoleController::robot() const { return robot_->snapshot(); }
dev::arcos::RobotModel ConsoleController::robotModel() const { return link_.model(); }
std::vector<SentCommand> ConsoleController::sentCommandsSince(double since) const { return link_.sentSince(since); }
std::string ConsoleController::simRobotPort() const { return sim_.robotPort(); }
std::string ConsoleController::simLaserPort() const { return sim_.laserPort(); }

bool ConsoleController::holdMotion(double v, double w) { return robot_->hold(v, w); }
void ConsoleController::releaseMotion() { robot_->release(); }

void ConsoleController::estop(EstopScope scope) {
  // The wire first, under the one lock that nothing slow holds; then everything that could
  // command motion is cancelled (the client refuses motion while the latch holds meanwhile).
  bool have_robot = false;
  const Status st = robot_->estop(scope, have_robot);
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

std::vector<bool> ConsoleController::robotLatches() const { return robot_->latches(); }
void ConsoleController::enableMotors(bool on) { robot_->enableMotors(on); }
void ConsoleController::gripper(dev::arcos::GripperCmd cmd) { robot_->gripper(cmd); }
void ConsoleController::grasp() { robot_->grasp(); }

}  // namespace waymark::console
