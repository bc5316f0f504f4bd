// libFuzzer: the SCIP 2.0 client reading a scanner's replies from the input (connect, laser on,
// continuous scans), and the simulated scanner reading command lines from it.
#include <cstdint>

#include "fuzz_input.h"
#include "scip/scip.h"
#include "sim/scip_server.h"
#include "sim/sim_robot.h"
#include "sim/world.h"

using namespace waymark;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  {
    fuzz::ScriptedStream link(data, size);
    dev::scip::ScipClient c(link, 1);
    if (c.connect() && c.laserOn() && c.startContinuous()) {
      dev::scip::LaserScan scan;
      for (int i = 0; i < 64 && !link.exhausted(); ++i) (void)c.nextScan(scan, 1);
    }
    dev::scip::LaserScan scan;
    (void)c.singleScan(scan);
  }
  {
    static const sim::World world = sim::defaultWorld();
    static const sim::SimRobot robot(world);
    fuzz::ScriptedStream link(data, size);
    sim::ScipServer server(world, robot, link);
    for (int i = 0; i < 256 && !link.exhausted(); ++i) server.poll(i * 0.01);
  }
  return 0;
}
