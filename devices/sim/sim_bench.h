// The simulator's own benchmark: headless, as fast as it goes, with both cameras at 30 Hz and the
// laser at 10 Hz, the robot driving a loop. Prints the real-time factor and the camera render
// times (median) — the figures the devices/simulator issue asks for.
#pragma once

#include <ostream>

#include "sim/world.h"

namespace waymark::sim {

/// Runs `seconds` of simulated time; returns false if the world is unusable.
bool runSimBenchmark(const World& world, double seconds, std::ostream& out);

}  // namespace waymark::sim
