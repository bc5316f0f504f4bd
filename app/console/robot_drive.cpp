// The robot drive (robot_drive.h): the E-STOP's policy over every service that commands motion.
#include "console/robot_drive.h"

namespace waymark::console {

void RobotDrive::estop(EstopScope scope) {
  // The wire first, under the one lock that nothing slow holds; then everything that could
  // command motion is cancelled (the client refuses motion while the latch holds meanwhile).
  bool have_robot = false;
  const Status st = port_->estop(scope, have_robot);
  mission_.estop();
  nav_.cancel("e-stop");
  // The fleet's vehicles on the map stop too (VDA 5050 has no E-STOP to send: a pause).
  if (scope == EstopScope::kFleet && also_on_estop_) also_on_estop_();
  if (!have_robot) {
    log(LogLine::kError, "E-STOP: no robot link — use the robot's own stop button");
    return;
  }
  log(st ? LogLine::kWarning : LogLine::kError,
      st ? "E-STOP sent; motion refused until the motors are enabled again"
         : "E-STOP could not be sent (" + st.text() +
               ") — the robot's watchdog stops it when the link is dead");
}

}  // namespace waymark::console
