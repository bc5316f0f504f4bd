#include "sim/sim_bench.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

#include "common/stats.h"
#include "sim/scip_server.h"
#include "sim/simulation.h"

namespace waymark::sim {
bool runSimBenchmark(const World& world, double seconds, std::ostream& out) {
  using clock = std::chrono::steady_clock;
  Simulation sim(world);
  sim.robot().enable(true);
  sim.robot().setVelocity(0.6);
  sim.robot().setRotVelocity(0.35);  // a circle of ~1.7 m radius
  std::vector<double> ceil_ms, front_ms, laser_ms;
  const double dt = 0.01;
  double next_cam = 0, next_laser = 0;
  size_t checksum = 0;  // keeps the renders from being optimised away
  const auto t0 = clock::now();
  for (double t = 0; t < seconds; t += dt) {
    sim.step(dt);
    if (sim.time() + 1e-9 >= next_cam) {
      next_cam += 1.0 / 30;
      auto a = clock::now();
      checksum += sim.renderCeiling().image.total();
      auto b = clock::now();
      checksum += sim.renderFront().image.total();
      auto c = clock::now();
      ceil_ms.push_back(std::chrono::duration<double, std::milli>(b - a).count());
      front_ms.push_back(std::chrono::duration<double, std::milli>(c - b).count());
    }
    if (sim.time() + 1e-9 >= next_laser) {
      next_laser += 0.1;
      auto a = clock::now();
      checksum += castLaser(sim.world(), sim.robot().truePose(), world.laser.amin, world.laser.amax,
                            nullptr)
                      .size();
      laser_ms.push_back(std::chrono::duration<double, std::milli>(clock::now() - a).count());
    }
  }
  const double wall = std::chrono::duration<double>(clock::now() - t0).count();
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "simulated %.1f s in %.2f s wall: %.1fx real time (target >= 10x)\n"
                "ceiling camera %dx%d: %zu frames, median %.2f ms/frame (target <= 5 ms)\n"
                "front camera %dx%d: %zu frames, median %.2f ms/frame (target <= 5 ms)\n"
                "laser: %zu scans, median %.3f ms/scan\n",
                sim.time(), wall, sim.time() / wall, world.ceiling_camera.info.width,
                world.ceiling_camera.info.height, ceil_ms.size(), median(ceil_ms),
                world.front_camera.info.width, world.front_camera.info.height, front_ms.size(),
                median(front_ms), laser_ms.size(), median(laser_ms));
  out << buf << "(" << checksum % 7 << ")\n";
  return true;
}

}  // namespace waymark::sim
