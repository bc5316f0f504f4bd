// The simulator's controls, for the window's fault buttons, the soak and the tests: the cables
// pulled or spoiled, a laser or a camera in trouble, the robot's controller rebooted, the robot
// kidnapped or placed before the wall target; and what the simulator knows that the console does
// not (the true pose, the collisions). Each does nothing (false) without the simulator.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "console/camera_service.h"
#include "console/localization.h"
#include "console/robot_link.h"
#include "console/sim_host.h"

namespace waymark::console {

class SimControls {
 public:
  SimControls(SimHost& sim, RobotLink& link, Localization& loc,
              const std::vector<std::unique_ptr<CameraService>>& cameras,
              std::function<void(LogLine::Level, const std::string&)> log)
      : sim_(sim), link_(link), loc_(loc), cameras_(cameras), log_(std::move(log)) {}
  SimControls(const SimControls&) = delete;
  SimControls& operator=(const SimControls&) = delete;

  std::string simRobotPort() const {
    return sim_.robotPort();
  }  // the simulator's pty for the robot ("" on hardware)
  std::string simLaserPort() const { return sim_.laserPort(); }
  /// Pulls (true) or re-plugs (false) the simulated robot's cable.
  void setRobotCableCut(bool cut);
  /// Spoils the simulated robot's cable: bit errors per byte in both directions (0 = clean).
  void setRobotCableNoise(double bit_error_rate);
  dev::LinkFaults robotCableFaults() const { return sim_.robotCableFaults(); }
  /// Simulator: a camera that repeats its last frame (1), is disconnected (2), delivers every
  /// frame 300 ms late (3), delivers each pair of frames in the wrong order (4), or works (0).
  void setSimCameraFault(CameraRole role, int fault);
  /// Pulls (true) or re-plugs (false) the simulated laser's cable.
  void setLaserCableCut(bool cut);
  /// The simulated laser in trouble: it stops measuring and answers with this SCIP status
  /// ("50": hardware trouble) until it is given "" (healthy again).
  void setSimLaserError(const std::string& status);
  std::optional<loc::Pose2D> simTruePose() const { return loc_.truth(); }
  /// The simulated robot's collisions with walls and obstacles so far (as of the last frame).
  int simCollisions() const { return sim_.collisions(); }
  /// The simulator's world (nullptr on hardware).
  const sim::World* simWorld() const { return sim_.running() ? &sim_.world() : nullptr; }
  /// The simulated robot's controller restarts: silent for `boot_s`, then waiting for a new
  /// handshake with its odometry at the origin (the console reconnects on its own).
  void simRebootRobot(double boot_s = 1.0);
  /// Moves the simulated robot without telling the console (a kidnap: picked up and put down).
  void simKidnap(const loc::Pose2D& to);
  /// Places the simulated robot `distance_m` in front of the wall target (SIM_SET_POSE over
  /// the robot link) and restarts the pose filter.
  bool placeBeforeTarget(double distance_m, double lateral_m = 0, double heading_deg = 0);

 private:
  void log(LogLine::Level l, const std::string& s) const {
    if (log_) log_(l, s);
  }

  SimHost& sim_;
  RobotLink& link_;
  Localization& loc_;
  const std::vector<std::unique_ptr<CameraService>>& cameras_;
  std::function<void(LogLine::Level, const std::string&)> log_;
};

}  // namespace waymark::console
