// The simulator host: the built-in simulator (its world, the robot and laser servers on
// pseudo-terminals behind cables that can be pulled or spoiled, the real-time runner) and its
// cameras' frames with their faults. The console's devices reach it only through the ptys, as
// they would reach a robot; the simulator-only controls (faults, reboot, kidnap) are here.
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "camera/capture.h"
#include "common/status.h"
#include "loc/pose_from_codes.h"
#include "transport/faulty_link.h"

namespace waymark::sim {
class Simulation;
class RealTimeRunner;
struct World;
}  // namespace waymark::sim
namespace waymark::dev {
class PtyPair;
}

namespace waymark::console {

/// The simulator's ground truth: the robot's true pose at a time (steady seconds).
struct TruthAt {
  double stamp_s = 0;
  loc::Pose2D pose;
};

/// How late the simulator's "late camera" fault delivers each frame, s.
constexpr double kSimLateS = 0.3;

/// A camera's next frame; `truth` receives the simulator's ground truth when there is one.
using GrabFn = std::function<Status(dev::CameraFrame&, std::optional<TruthAt>&)>;

class SimHost {
 public:
  SimHost();
  ~SimHost();
  /// Builds and starts the simulator of `world` at `speed` times real time.
  Status start(const sim::World& world, double speed);
  void stop();
  bool running() const { return runner_ != nullptr; }
  const sim::World& world() const { return *world_; }
  std::string robotPort() const;
  std::string laserPort() const;
  /// The robot's collisions with walls and obstacles (as of the last camera frame).
  int collisions() const { return collisions_; }

  /// A simulated camera's frames, rendered on the simulation thread, with the fault `fault`
  /// names: 0 none, 1 frozen, 2 disconnected, 3 late (kSimLateS), 4 each pair out of order.
  GrabFn camera(bool ceiling, const std::atomic<int>* fault);

  /// Pulls (true) or re-plugs the robot's cable; its bit errors per byte; the laser's cable.
  bool setRobotCableCut(bool cut);
  bool setRobotCableNoise(double bit_error_rate);
  bool setLaserCableCut(bool cut);
  dev::LinkFaults robotCableFaults() const;
  /// The laser answers this SCIP status ("" healthy); the robot's controller restarts; the robot
  /// is put down elsewhere.
  bool setLaserError(const std::string& status);
  bool rebootRobot(double boot_s);
  bool kidnap(const loc::Pose2D& to);
  /// Calls `fn(t)` on the simulation thread at the first tick whose robot is within 1 cm and 1.5°
  /// of `at` (t: that tick's steady time), or after `timeout_s` with t < 0. Returns at once.
  void whenRobotAt(const loc::Pose2D& at, double timeout_s, std::function<void(double t)> fn);

 private:
  std::unique_ptr<sim::World> world_;
  std::unique_ptr<sim::Simulation> sim_;
  std::unique_ptr<sim::RealTimeRunner> runner_;
  std::unique_ptr<dev::PtyPair> robot_pty_, laser_pty_;
  std::unique_ptr<dev::FaultyLink> robot_cable_, laser_cable_;
  std::atomic<int> collisions_{0};
};

}  // namespace waymark::console
