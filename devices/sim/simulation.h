// The whole simulated world in one object: robot, ARCOS and SCIP servers on whatever links are
// attached, both cameras. step(dt) advances simulation time without waiting (batch use runs far
// faster than real time); RealTimeRunner paces it against the wall clock for live use.
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>

#include "sim/arcos_server.h"
#include "sim/camera_sim.h"
#include "sim/scip_server.h"
#include "sim/sim_robot.h"
#include "sim/world.h"

namespace waymark::sim {

class Simulation {
 public:
  explicit Simulation(World world);

  void attachRobotLink(dev::ByteStream* link);  // nullptr detaches
  void attachLaserLink(dev::ByteStream* link);

  /// Advances by dt seconds (sub-stepped at 10 ms): robot kinematics, then both servers.
  void step(double dt);
  double time() const { return t_; }

  SimRobot& robot() { return robot_; }
  const World& world() const { return world_; }
  ArcosServer* arcos() { return arcos_.get(); }
  ScipServer* scip() { return scip_.get(); }

  /// Renders a frame of the upward / forward camera at the current time and pose.
  SimFrame renderCeiling();
  SimFrame renderFront();
  CameraSim& ceilingCamera() { return ceiling_; }
  CameraSim& frontCamera() { return front_; }

 private:
  World world_;
  SimRobot robot_;
  CameraSim ceiling_, front_;
  std::unique_ptr<ArcosServer> arcos_;
  std::unique_ptr<ScipServer> scip_;
  double t_ = 0;
};

/// Runs a Simulation against the wall clock on its own thread (speed 1 = real time). Work that
/// must touch the simulation runs through post(), on the simulation thread.
class RealTimeRunner {
 public:
  RealTimeRunner(Simulation& sim, double speed = 1.0, double tick_s = 0.005);
  ~RealTimeRunner();
  void start();
  void stop();
  /// Runs fn(sim) on the simulation thread at the next tick.
  void post(std::function<void(Simulation&)> fn);
  /// Called on the simulation thread after every tick (e.g. to render cameras at their rate).
  void setTickHook(std::function<void(Simulation&)> fn);

 private:
  void loop();
  Simulation& sim_;
  double speed_, tick_s_;
  std::atomic<bool> running_{false};
  std::thread thread_;
  std::mutex mu_;
  std::vector<std::function<void(Simulation&)>> posted_;
  std::function<void(Simulation&)> hook_;
};

}  // namespace waymark::sim
