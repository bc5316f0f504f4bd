// Navigation driving the simulated robot through the real ARCOS client: commands go out as
// VEL/RVEL, and an e-stop in the middle of a mission stops the robot and the mission.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "arcos/robot_client.h"
#include "plan/navigator.h"
#include "sim/scip_server.h"
#include "sim/sim_nav.h"
#include "testkit/sim_harness.h"
#include "transport/loopback.h"

namespace waymark {
namespace {

TEST(NavigationOverArcos, DrivesTowardsTheGoalAndEstopStopsEverything) {
  auto [a, b] = dev::makeLoopback();
  testkit::SimHarness h(b.get(), nullptr);
  dev::arcos::RobotClient client(*a);
  ASSERT_TRUE(client.connect());
  ASSERT_TRUE(client.enableMotors(true));
  const sim::World& w = h.sim.world();
  plan::Navigator nav(sim::navigatorParamsFor(w), w.bounds);
  nav.setGoal({4.5, 1.0});
  const sim::Pose2 start = h.pose();
  const auto t0 = std::chrono::steady_clock::now();
  auto now = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  bool estopped = false;
  double estop_time = 0;
  while (now() < 4.0) {
    // Truth pose and a ray-cast scan from the simulation thread; odometry speeds from the SIPs.
    const auto [q, scan] = h.with([&](sim::Simulation& s) {
      const sim::Pose2 p = s.robot().truePose();
      return std::make_pair(p, sim::simulatedScan(s.world(), p, nullptr));
    });
    nav.addScan(scan, sim::laserPose(w, q));
    const dev::arcos::RobotState rs = client.state();
    const plan::NavCommand cmd = nav.update(now(), {q.x, q.y, q.th}, rs.v_mps, 0);
    if (!estopped && now() > 2.5) {
      nav.cancel("e-stop");
      ASSERT_TRUE(client.estop());
      estopped = true;
      estop_time = now();
    }
    // A command computed just before the e-stop is refused: the e-stop latches in the client.
    const Status sent = client.setVelocity(cmd.v, cmd.w);
    if (!estopped) {
      ASSERT_TRUE(sent) << sent.text();
    } else {
      EXPECT_FALSE(sent);
    }
    const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(100);
    while (std::chrono::steady_clock::now() < until) client.spinOnce(10);
  }
  ASSERT_TRUE(estopped);
  EXPECT_EQ(nav.state(), plan::NavState::kStopped);
  EXPECT_EQ(nav.update(now(), {}, 0, 0).v, 0.0);  // a stopped mission commands nothing
  const sim::Pose2 end = h.pose();
  EXPECT_GT(end.x - start.x, 0.3) << "the mission drove towards the goal before the e-stop";
  EXPECT_NEAR(h.with([](sim::Simulation& s) { return s.robot().v(); }), 0.0, 1e-9);
  EXPECT_LT(now() - estop_time, 2.0);
  // Re-arming takes an explicit motor enable.
  ASSERT_TRUE(client.enableMotors(true));
  EXPECT_TRUE(client.setVelocity(0, 0));
}

}  // namespace
}  // namespace waymark
