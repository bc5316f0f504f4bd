// The simulator's controls (sim_controls.h): each fault through the simulator host, said in the
// log.
#include "console/sim_controls.h"

#include <algorithm>

#include "common/stats.h"
#include "scip/scip.h"
#include "sim/wall_trial.h"
#include "sim/world.h"

namespace waymark::console {

void SimControls::setRobotCableCut(bool cut) {
  if (!sim_.setRobotCableCut(cut)) return;
  log(LogLine::kWarning,
      cut ? "simulator: robot cable pulled" : "simulator: robot cable plugged back in");
}

void SimControls::setRobotCableNoise(double rate) {
  if (!sim_.setRobotCableNoise(rate)) return;
  log(LogLine::kWarning,
      rate > 0 ? "simulator: noisy robot cable (" + std::to_string(rate) + " bit errors per byte)"
               : "simulator: robot cable clean again");
}

void SimControls::setLaserCableCut(bool cut) {
  if (!sim_.setLaserCableCut(cut)) return;
  log(LogLine::kWarning,
      cut ? "simulator: laser cable pulled" : "simulator: laser cable plugged back");
}

void SimControls::setSimLaserError(const std::string& status) {
  if (!sim_.setLaserError(status)) return;
  log(LogLine::kWarning, status.empty()
                             ? "simulator: the laser works again"
                             : "simulator: the laser is in trouble (it answers status " + status +
                                   ", " + dev::scip::statusMeaning(status) + ")");
}

void SimControls::setSimCameraFault(CameraRole role, int fault) {
  for (auto& c : cameras_)
    if (c->role() == role && !c->source()) c->setSimFault(fault);
  static const char* what[] = {"working again", "frozen", "disconnected",
                               "late (every frame 300 ms after it was taken)",
                               "delivering frames out of order"};
  log(LogLine::kWarning, std::string("simulator: ") +
                             (role == CameraRole::kCeiling ? "ceiling" : "front") + " camera " +
                             what[std::clamp(fault, 0, 4)]);
}

bool SimControls::placeBeforeTarget(double distance_m, double lateral_m, double heading_deg) {
  if (!sim_.running() || sim_.world().targets.empty()) return false;
  sim::WallTrialSpec spec;
  spec.distance_m = distance_m;
  spec.lateral_m = lateral_m;
  spec.heading_deg = heading_deg;
  const sim::Pose2 p = sim::wallTrialStart(sim_.world(), spec);
  if (const Status st = link_.simSetPose(p.x, p.y, p.th); !st) {
    log(LogLine::kWarning, "placing the robot refused: " + st.text());
    return false;
  }
  // The pose takes effect on the simulator's tick that reads the command; frames taken before
  // still show the old place, and a filter started from one of them would "relocalize" when the
  // next frames show the new one (as it did on a busy machine). Start again from the first
  // frame taken once the robot is there.
  loc_.restart();  // the old pose is no longer the robot's
  Localization& loc = loc_;
  sim_.whenRobotAt({p.x, p.y, p.th}, 2.0, [&loc](double t) {
    if (t >= 0) loc.restart(t);
  });
  log(LogLine::kInfo, "simulator: robot placed " + std::to_string(distance_m).substr(0, 4) +
                          " m before the wall target");
  return true;
}

void SimControls::simRebootRobot(double boot_s) {
  if (!sim_.rebootRobot(boot_s)) return;
  log(LogLine::kWarning, "simulator: the robot's controller restarts");
}

void SimControls::simKidnap(const loc::Pose2D& to) {
  if (!sim_.kidnap(to)) return;
  log(LogLine::kWarning,
      "simulator: the robot was picked up and put down elsewhere (the console is not told)");
}

}  // namespace waymark::console
