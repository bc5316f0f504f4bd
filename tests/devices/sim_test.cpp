// The simulated world: kinematics against closed-form arcs, collisions, gripper, world files,
// and rendered camera frames that the seed backend decodes.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include <opencv2/imgproc.hpp>

#include "sim/simulation.h"
#include "sim/sonar_sim.h"
#include "vision/qr_pipeline.h"

namespace waymark::sim {
namespace {

TEST(SimKinematics, ConstantVelocitiesFollowTheClosedFormArc) {
  World w = defaultWorld();
  w.robot.x = 2;
  w.robot.y = 2;
  w.robot.odo_noise = 0;
  w.robot.odo_scale_error = 0;
  w.obstacles.clear();
  SimRobot r(w);
  r.enable(true);
  const double v = 0.4, om = 0.5;
  r.setVelocity(v);
  r.setRotVelocity(om);
  // Run until both accelerations are done, then compare 2 s of motion with the arc.
  r.step(3.0);
  const Pose2 a = r.truePose();
  r.step(2.0);
  const Pose2 b = r.truePose();
  const double R = v / om;
  const double ex = a.x + R * (std::sin(a.th + om * 2) - std::sin(a.th));
  const double ey = a.y - R * (std::cos(a.th + om * 2) - std::cos(a.th));
  EXPECT_NEAR(b.x, ex, 1e-3);
  EXPECT_NEAR(b.y, ey, 1e-3);
  EXPECT_NEAR(std::remainder(b.th - (a.th + om * 2), 2 * M_PI), 0, 1e-6);
  // Without drift, odometry equals the true motion.
  EXPECT_NEAR(r.odometry().x + 2, b.x, 1e-6);
}

TEST(SimKinematics, AccelerationLimitsAndCollisionStall) {
  World w = defaultWorld();
  SimRobot r(w);
  r.enable(true);
  r.setVelocity(1.0);
  r.step(0.5);
  EXPECT_NEAR(r.v(), w.robot.accel_mps2 * 0.5, 1e-9);
  // Drive at the wall at x = 6.3 until the bumpers hit.
  r.step(30);
  EXPECT_EQ(r.v(), 0);
  EXPECT_TRUE(r.stallLeft());
  EXPECT_EQ(r.frontBumpers(), 0x1F);
  EXPECT_GE(r.collisions(), 1);
  EXPECT_LE(r.truePose().x, 6.3 - w.robot.radius_m + 1e-6);
}

TEST(SimKinematics, EstopStopsAtMaximumDecelerationAndIgnoresMotionUntilStopped) {
  World w = defaultWorld();
  SimRobot r(w);
  r.enable(true);
  r.setVelocity(0.5);
  r.step(2.0);
  r.estop();
  r.setVelocity(0.5);  // ignored
  r.step(0.1);
  EXPECT_NEAR(r.v(), 0.5 - 2.0 * 0.1, 1e-9);  // 2 m/s², the drive's maximum deceleration
  r.step(0.2);
  EXPECT_EQ(r.v(), 0);
  r.setVelocity(0.3);  // accepted again once stopped
  r.step(0.2);
  EXPECT_GT(r.v(), 0);
}

TEST(SimKinematics, EachModelStopsAtItsOwnDecelerationAndEstopsAtItsTop) {
  for (const char* name : {"p3dx-sh", "p3at", "amigo"}) {
    World w = defaultWorld();
    w.obstacles.clear();
    dev::arcos::RobotModel m;
    ASSERT_TRUE(dev::arcos::findRobotModel(name, m));
    applyRobotModel(w.robot, m);
    SimRobot r(w);
    r.enable(true);
    r.setVelocity(0.5);
    r.step(3.0);
    ASSERT_NEAR(r.v(), 0.5, 1e-9) << name;
    r.stop();
    r.step(0.1);
    EXPECT_NEAR(r.v(), 0.5 - m.trans_decel_mmps2 / 1000 * 0.1, 1e-9)
        << name << ": STOP at TransDecel";
    r.setVelocity(0.5);
    r.step(3.0);
    r.estop();
    r.step(0.1);
    EXPECT_NEAR(r.v(), std::max(0.0, 0.5 - m.trans_acc_top_mmps2 / 1000 * 0.1), 1e-9) << name;
  }
}

TEST(SimWorld, TheWorldNarrowsTheModelsLimitsButNeverRaisesThem) {
  World w = defaultWorld();
  EXPECT_EQ(w.robot.model.subtype, "p3dx-sh");
  EXPECT_DOUBLE_EQ(w.robot.max_vel_mps, 2.2) << "the default robot is its model, limits and all";
  EXPECT_DOUBLE_EQ(w.robot.radius_m, 0.25);
  const std::string f = testing::TempDir() + "/narrow_world.yaml";
  std::ofstream(f) << "format: waymark-world\nversion: 1\n"
                      "robot: {max_vel_mps: 1.0, max_rotvel_dps: 900, accel_mps2: 0.2}\n";
  ASSERT_TRUE(loadWorld(f, w));
  EXPECT_DOUBLE_EQ(w.robot.max_vel_mps, 1.0);
  EXPECT_DOUBLE_EQ(w.robot.max_rotvel_dps, 500) << "900 is past the model's 500";
  EXPECT_DOUBLE_EQ(w.robot.accel_mps2, 0.2);
  EXPECT_DOUBLE_EQ(w.robot.decel_mps2, 0.6);
  // Another model later (--robot-model) keeps what the world asked.
  dev::arcos::RobotModel amigo;
  ASSERT_TRUE(dev::arcos::findRobotModel("amigo", amigo));
  applyRobotModel(w.robot, amigo);
  EXPECT_DOUBLE_EQ(w.robot.max_vel_mps, 1.0);
  EXPECT_DOUBLE_EQ(w.robot.max_rotvel_dps, 300);
  EXPECT_DOUBLE_EQ(w.robot.radius_m, 0.18);
  std::ofstream(f) << "format: waymark-world\nversion: 1\nrobot: {max_vel_mps: -1}\n";
  EXPECT_EQ(loadWorld(f, w).code(), StatusCode::kCorrupt);
}

TEST(SimSonar, TheConeSeesTheNearestPointWithinItsBeam) {
  World w;
  w.walls.push_back({{{2, -5}, {2, 5}}, false});  // a wall across x = 2
  // Straight at it: the foot of the perpendicular, 2 m.
  double inc = -1;
  EXPECT_NEAR(castSonarCone(w, {0, 0}, 0, 15 * M_PI / 180, &inc), 2.0, 1e-12);
  EXPECT_NEAR(inc, 0, 1e-12);
  // Turned 40° from it, a 30° beam sees the wall first along its near edge (25° off normal).
  EXPECT_NEAR(castSonarCone(w, {0, 0}, 40 * M_PI / 180, 15 * M_PI / 180, &inc),
              2.0 / std::cos(25 * M_PI / 180), 1e-9);
  EXPECT_NEAR(inc, 25 * M_PI / 180, 1e-9);
  // Facing away: nothing.
  EXPECT_TRUE(std::isinf(castSonarCone(w, {0, 0}, M_PI, 15 * M_PI / 180)));
  // A post's corner inside the beam is nearer than the wall behind it.
  w.obstacles.push_back({{{1.0, 0.2}, {1.2, 0.2}, {1.2, 0.4}, {1.0, 0.4}}, true});
  EXPECT_NEAR(castSonarCone(w, {0, 0}, 0, 15 * M_PI / 180), std::hypot(1.0, 0.2), 1e-9);
}

TEST(SimSonar, BanksFireOneTransducerEachPerCycleInIndexOrder) {
  World w = defaultWorld();  // p3dx-sh: banks 0–7 and 8–15, 40 ms
  w.robot.sonar.noise_mm = 0;
  w.robot.sonar.specular_miss_prob = 0;
  SonarRing ring(w, 1);
  ring.restart(0);
  ring.poll(0.0, {1, 1, 0});
  auto first = ring.take();
  ASSERT_EQ(first.size(), 2u);
  EXPECT_EQ(first[0].index, 0);
  EXPECT_EQ(first[1].index, 8);
  ring.poll(0.1, {1, 1, 0});  // 40 and 80 ms: transducers 1, 2 and 9, 10
  auto next = ring.take();
  ASSERT_EQ(next.size(), 4u);
  EXPECT_EQ(next[0].index, 1);
  EXPECT_EQ(next[3].index, 10);
  ring.setBanks(0x1);  // SONAR with bit 1: the front bank only
  ring.poll(0.2, {1, 1, 0});
  for (const auto& r : ring.take()) EXPECT_LT(r.index, 8);
  ring.setBanks(0);
  ring.poll(0.5, {1, 1, 0});
  EXPECT_TRUE(ring.take().empty());
}

TEST(SimGripper, ClosesOnTheObjectInFrontAndLiftsIt) {
  World w = defaultWorld();
  const WallTarget& t = w.targets[0];
  // Park the robot facing the object, the object in the gripper mouth.
  const double yaw = t.yaw_deg * M_PI / 180;
  const double ox = t.x + t.object_offset_m * std::cos(yaw),
               oy = t.y + t.object_offset_m * std::sin(yaw);
  w.robot.x = ox + 0.33 * std::cos(yaw);
  w.robot.y = oy + 0.33 * std::sin(yaw);
  w.robot.yaw_deg = t.yaw_deg + 180;
  SimRobot r(w);
  r.step(0.05);
  EXPECT_TRUE(r.gripper().outer_beam);
  r.gripperCommand(2);  // close
  r.step(2.5);
  EXPECT_TRUE(r.gripper().holding);
  EXPECT_GT(r.gripper().paddles, 0.1);  // stopped on the object, not fully closed
  r.gripperCommand(4);                  // lift
  r.step(2.5);
  EXPECT_NEAR(r.gripper().lift, 1.0, 1e-9);
  cv::Point2d where;
  ASSERT_TRUE(r.objectPose(0, where));
  r.enable(true);
  r.setVelocity(-0.3);
  r.step(2.0);
  cv::Point2d after;
  r.objectPose(0, after);
  EXPECT_GT(cv::norm(after - where), 0.3);  // the object travels with the robot
}

TEST(SimWorld, LoadsTheShippedWorldAndRefusesBrokenFiles) {
  World w;
  const Status st = loadWorld(WAYMARK_SOURCE_DIR "/resources/worlds/default.yaml", w);
  ASSERT_TRUE(st) << st.text();
  EXPECT_EQ(w.landmarks.size(), 20u);
  EXPECT_FALSE(w.targets.empty());
  EXPECT_EQ(w.landmarks[0].payload.rfind("WM:1:", 0), 0u);
  const std::string bad = testing::TempDir() + "/bad_world.yaml";
  std::ofstream(bad) << "format: waymark-world\nversion: 1\nobstacles:\n  - {points: [1, 2, 3]}\n";
  EXPECT_EQ(loadWorld(bad, w).code(), StatusCode::kCorrupt);
  std::ofstream(bad) << "format: something-else\n";
  EXPECT_FALSE(loadWorld(bad, w));
  std::ofstream(bad) << "{{{{ not yaml";
  EXPECT_FALSE(loadWorld(bad, w));
  // Found by fuzzing (tests/fuzz/regressions/files): rows × cols overflowed int before the
  // range check; a grid that large is refused.
  std::ofstream(bad) << "format: waymark-world\nversion: 1\nceiling: {height_m: 2.45, grid: {rows: "
                        "2147483647, cols: 5}}\n";
  EXPECT_EQ(loadWorld(bad, w).code(), StatusCode::kCorrupt);
  // A robot model by name, with the world's own radius over the model's.
  std::ofstream(bad) << "format: waymark-world\nversion: 1\nrobot: {model: p3at, radius_m: 0.55}\n";
  ASSERT_TRUE(loadWorld(bad, w));
  EXPECT_EQ(w.robot.model.subtype, "p3at");
  EXPECT_DOUBLE_EQ(w.robot.radius_m, 0.55);
  EXPECT_DOUBLE_EQ(w.robot.max_vel_mps, 1.2);
  std::ofstream(bad) << "format: waymark-world\nversion: 1\nrobot: {model: hoverbot}\n";
  EXPECT_EQ(loadWorld(bad, w).code(), StatusCode::kNotFound);
}

TEST(SimCameras, RenderedCeilingAndWallFramesDecodeWithTheSeedBackend) {
  Simulation sim(defaultWorld());
  sim.robot().setTruePose({1.5, 1.4, 0.3});
  const SimFrame c = sim.renderCeiling();
  ASSERT_EQ(c.image.type(), CV_8UC1);
  EXPECT_EQ(c.image.cols, 640);
  const auto t = vision::runQrPipeline(c.image, vision::QrPipelineParams{});
  ASSERT_EQ(t.decoded.size(), 1u) << t.failure;
  EXPECT_EQ(t.decoded[0].text, "WM:7:160:150");
  EXPECT_NEAR(c.true_pose.x, 1.5, 1e-12);
  sim.robot().setTruePose({5.3, 1.5, 0.0});
  const SimFrame f = sim.renderFront();
  ASSERT_EQ(f.image.type(), CV_8UC3);
  cv::Mat g;
  cv::cvtColor(f.image, g, cv::COLOR_BGR2GRAY);
  const auto tf = vision::runQrPipeline(g, vision::QrPipelineParams{});
  ASSERT_EQ(tf.decoded.size(), 1u) << tf.failure;
  EXPECT_EQ(tf.decoded[0].text, "WMA:cup:goto:1.0,1.5");
}

TEST(SimCameras, LargerCeilingCamerasBehindTheSameLensShowTheSameCode) {
  // 1280x960 and 1920x1080 in place of 640x480: the same field of view across (fx scaled with
  // the width), so the same code is in view, at two or three times the pixels per module.
  for (auto [w, h] : {std::pair{1280, 960}, {1920, 1080}}) {
    World world = defaultWorld();
    const double fx640 = world.ceiling_camera.info.fx;
    ASSERT_TRUE(
        setCameraResolution(world.ceiling_camera, std::to_string(w) + "x" + std::to_string(h)));
    EXPECT_DOUBLE_EQ(world.ceiling_camera.info.fx, fx640 * w / 640.0);
    EXPECT_DOUBLE_EQ(world.ceiling_camera.info.cx, (w - 1) / 2.0);
    Simulation sim(world);
    sim.robot().setTruePose({1.5, 1.4, 0.3});
    const SimFrame c = sim.renderCeiling();
    EXPECT_EQ(c.image.cols, w);
    EXPECT_EQ(c.image.rows, h);
    const auto t = vision::runQrPipeline(c.image, vision::QrPipelineParams{});
    ASSERT_EQ(t.decoded.size(), 1u) << w << "x" << h << ": " << t.failure;
    EXPECT_EQ(t.decoded[0].text, "WM:7:160:150");
  }
  World world = defaultWorld();
  const Status bad = setCameraResolution(world.ceiling_camera, "1280by960");
  EXPECT_FALSE(bad);
  EXPECT_NE(bad.message().find("WxH"), std::string::npos);
  EXPECT_FALSE(setCameraResolution(world.ceiling_camera, 10, 10));
  EXPECT_EQ(world.ceiling_camera.info.width, 640);  // a refused size leaves the camera alone
}

}  // namespace
}  // namespace waymark::sim
