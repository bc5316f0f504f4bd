// A simulated world on its own thread, in real time, with the robot and/or laser servers on the
// given links; with() runs a function on the simulation thread and returns its result.
#pragma once

#include <atomic>
#include <chrono>
#include <thread>

#include "sim/simulation.h"

namespace waymark::testkit {

struct SimHarness {
  SimHarness(dev::ByteStream* robot_link, dev::ByteStream* laser_link,
             sim::World world = sim::defaultWorld(), double speed = 1.0)
      : sim(std::move(world)), runner(sim, speed, 0.002) {
    if (robot_link) sim.attachRobotLink(robot_link);
    if (laser_link) sim.attachLaserLink(laser_link);
    runner.start();
  }
  ~SimHarness() { runner.stop(); }

  template <class F>
  auto with(F f) {
    std::atomic<bool> done{false};
    decltype(f(sim)) r{};
    runner.post([&](sim::Simulation& s) {
      r = f(s);
      done = true;
    });
    while (!done) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    return r;
  }
  sim::Pose2 pose() {
    return with([](sim::Simulation& s) { return s.robot().truePose(); });
  }

  sim::Simulation sim;
  sim::RealTimeRunner runner;
};

}  // namespace waymark::testkit
