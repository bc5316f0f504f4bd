// The robot client against the simulated robot over in-memory and pseudo-terminal links (its
// framing and messages: arcos_test.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <thread>

#include "arcos/messages.h"
#include "arcos/packet.h"
#include "arcos/robot_client.h"
#include "sim/simulation.h"
#include "testkit/scripted_robot.h"
#include "testkit/sim_harness.h"
#include "transport/byte_stream.h"
#include "transport/loopback.h"
#include "transport/pty_pair.h"

namespace waymark::dev::arcos {
namespace {

using testkit::spinFor;

// A simulated robot on one end of a link, stepped in real time on its own thread.
struct SimHarness : testkit::SimHarness {
  explicit SimHarness(ByteStream& server_end) : testkit::SimHarness(&server_end, nullptr) {}
};

TEST(ArcosClient, HandshakeDriveGripperAndDisconnectOverLoopback) {
  auto [a, b] = makeLoopback();
  SimHarness h(*b);
  RobotClient c(*a);
  std::string id;
  ASSERT_TRUE(c.connect(&id)) << "handshake";
  EXPECT_EQ(id, "Waymark/Pioneer/p3dx-sh");
  EXPECT_EQ(c.linkState(), LinkState::kConnected);
  ASSERT_TRUE(c.enableMotors(true));
  const sim::Pose2 start = h.pose();
  ASSERT_TRUE(c.setVelocity(0.3, 0.0));
  spinFor(c, 1.5);
  ASSERT_TRUE(c.stop());
  spinFor(c, 0.8);
  const sim::Pose2 end = h.pose();
  const double moved = std::hypot(end.x - start.x, end.y - start.y);
  EXPECT_GT(moved, 0.25);
  const RobotState s = c.state();
  EXPECT_NEAR(std::hypot(s.x_m, s.y_m), moved, 0.05);  // odometry follows (with its drift)
  EXPECT_TRUE(s.motors_enabled);
  EXPECT_GT(s.sip_count, 15u);
  const LinkStats st = c.stats();
  EXPECT_NEAR(st.sip_rate_hz, 10, 2);
  EXPECT_EQ(st.bad_checksum, 0u);
  // Gripper: close on nothing, then the SIP reports closed.
  ASSERT_TRUE(c.gripper(kGripClose));
  spinFor(c, 2.5);
  EXPECT_TRUE(c.state().gripstate & kGripClosedBit);
  c.disconnect();
  EXPECT_EQ(c.linkState(), LinkState::kDisconnected);
  spinFor(c, 0.3);
  EXPECT_FALSE(h.with([](sim::Simulation& s) { return s.arcos()->open(); }));
}

TEST(ArcosClient, SilentClientIsStoppedByTheRobotsWatchdog) {
  auto [a, b] = makeLoopback();
  SimHarness h(*b);
  RobotClient c(*a);
  ASSERT_TRUE(c.connect());
  ASSERT_TRUE(c.enableMotors(true));
  ASSERT_TRUE(c.setVelocity(0.2, 0.0));
  spinFor(c, 0.5);
  EXPECT_GT(h.with([](sim::Simulation& s) { return s.robot().v(); }), 0.1);
  // The console dies: nothing more is sent. Within the 2 s watchdog (+ deceleration) it stops.
  std::this_thread::sleep_for(std::chrono::milliseconds(2600));
  EXPECT_TRUE(h.with([](sim::Simulation& s) { return s.arcos()->watchdogTripped(); }));
  EXPECT_NEAR(h.with([](sim::Simulation& s) { return s.robot().v(); }), 0.0, 1e-6);
}

TEST(ArcosClient, WatchdogFeedKeepsTheRobotMovingAndLinkLossIsReported) {
  auto [a, b] = makeLoopback();
  auto h = std::make_unique<SimHarness>(*b);
  RobotClient c(*a);
  ASSERT_TRUE(c.connect());
  ASSERT_TRUE(c.enableMotors(true));
  ASSERT_TRUE(c.setVelocity(0.2, 0.0));
  spinFor(c, 3.0);  // longer than the watchdog: the client's re-sends keep it going
  EXPECT_FALSE(h->with([](sim::Simulation& s) { return s.arcos()->watchdogTripped(); }));
  EXPECT_GT(h->with([](sim::Simulation& s) { return s.robot().v(); }), 0.1);
  // Pull the cable: the simulated robot vanishes.
  h.reset();
  spinFor(c, 1.3);
  EXPECT_EQ(c.linkState(), LinkState::kLost);
  EXPECT_FALSE(c.setVelocity(0.1, 0));  // motion refused while the link is lost
}

TEST(ArcosClient, RecoversFromAServerLeftOpenAndWorksOverARealPty) {
  Status st;
  auto pair = PtyPair::create(st);
  ASSERT_TRUE(pair) << st.text();
  SimHarness h(pair->master());
  {
    std::unique_ptr<ByteStream> link;
    ASSERT_TRUE(openTransport(pair->slavePath(), {}, link));
    RobotClient first(*link);
    ASSERT_TRUE(first.connect());
    // Exit without CLOSE: the server keeps streaming SIPs.
  }
  std::unique_ptr<ByteStream> link;
  ASSERT_TRUE(openTransport(pair->slavePath(), {}, link)) << "pty chosen from the path";
  RobotClient second(*link);
  ASSERT_TRUE(second.connect()) << "CLOSE-and-restart recovery";
  spinFor(second, 0.5);
  EXPECT_GT(second.state().sip_count, 2u);
}

}  // namespace
}  // namespace waymark::dev::arcos
