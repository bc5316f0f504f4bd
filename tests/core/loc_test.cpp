// Ceiling localization: the payload contract, the landmark map, pose from rendered frames with
// known ground truth, fusion through a gap, and calibration from synthetic chessboard views.
#include <gtest/gtest.h>

#include <random>

#include <cmath>
#include <fstream>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "loc/calibration.h"
#include "loc/landmark.h"
#include "loc/pose_filter.h"
#include "loc/pose_from_codes.h"
#include "sim/chessboard_sim.h"
#include "sim/simulation.h"
#include "vision/qr_pipeline.h"

namespace waymark::loc {
namespace {

TEST(LandmarkPayload, AcceptsTheContractAndRejectsEverythingElseWithAReason) {
  LandmarkPayload p;
  ASSERT_TRUE(parseLandmarkPayload("WM:12:-140:50", p));
  EXPECT_EQ(p.id, 12);
  EXPECT_EQ(p.x_cm, -140);
  EXPECT_EQ(p.y_cm, 50);
  EXPECT_EQ(p.yaw_deg, 0);
  ASSERT_TRUE(parseLandmarkPayload("WM:0:0:0:-90", p));
  EXPECT_EQ(p.yaw_deg, -90);
  EXPECT_EQ(formatLandmarkPayload({7, 160, -20, 45}), "WM:7:160:-20:45");
  // A code that carries only its id: the surveyed landmark map gives its pose.
  ASSERT_TRUE(parseLandmarkPayload("WM:31", p));
  EXPECT_EQ(p.id, 31);
  EXPECT_FALSE(p.has_position);
  EXPECT_EQ(formatLandmarkPayload(p), "WM:31");
  for (const char* bad : {"",
                          "WM",
                          "WM:",
                          "WM:1:",
                          "WM:1:2",
                          "WM:1:2:3:4:5",
                          "wm:1:2:3",
                          "WM:-1:2:3",
                          "WM:1:2:3:360",
                          "WM:1:2:3:-360",
                          "WM:1:+2:3",
                          "WM:1:2.5:3",
                          "WM:1: 2:3",
                          "WM:1:2:3:",
                          "WM:1::3",
                          "WM:1234567890:0:0",
                          "WM:1:100000001:0",
                          "WM:1:2:3\n",
                          "XX:1:2:3",
                          "WM:1:2:3;DROP",
                          "WM:\xC3\xA9:2:3"}) {
    const Status st = parseLandmarkPayload(bad, p);
    EXPECT_FALSE(st) << bad;
    EXPECT_NE(st.message().find("rejected"), std::string::npos) << bad;
  }
  EXPECT_FALSE(parseLandmarkPayload(std::string(200, '9'), p));
}

TEST(LandmarkMap, LoadsOverridesAndFlagsDisagreement) {
  const std::string path = testing::TempDir() + "/lm.yaml";
  std::ofstream(path) << "landmarks:\n  - {id: 3, x: 1.0, y: 2.0, yaw: 90, size: 0.15}\n";
  LandmarkMap m;
  ASSERT_TRUE(m.load(path));
  ResolvedLandmark r = resolveLandmark("WM:3:100:200:90", &m);
  ASSERT_TRUE(r.status);
  EXPECT_FALSE(r.disagrees_with_map);
  EXPECT_DOUBLE_EQ(r.landmark.size_m, 0.15);  // the map completes the size
  r = resolveLandmark("WM:3:140:200:90", &m);
  EXPECT_TRUE(r.disagrees_with_map);
  EXPECT_DOUBLE_EQ(r.landmark.x, 1.0);  // flagged, and the map wins
  std::ofstream(path) << "landmarks:\n  - {id: 3, x: 1, y: 2}\n  - {id: 3, x: 5, y: 2}\n";
  EXPECT_FALSE(m.load(path));
  std::ofstream(path) << "landmarks:\n  - {id: 4, y: 2}\n";
  EXPECT_FALSE(m.load(path));
  // A surveyed map: the standard deviations are kept through save and load.
  LandmarkMap surveyed;
  Landmark l{9, 1.25, -0.5, 0.3, 0.12};
  l.sigma_x = 0.002;
  l.sigma_y = 0.003;
  l.sigma_yaw_rad = 0.004;
  surveyed.add(l);
  ASSERT_TRUE(surveyed.save(path));
  ASSERT_TRUE(m.load(path));
  ASSERT_TRUE(m.find(9));
  EXPECT_NEAR(m.find(9)->sigma_y, 0.003, 1e-6);
  EXPECT_NEAR(m.find(9)->sigma_yaw_rad, 0.004, 1e-4);
  // An id-only code takes its pose from the map, and is refused without one.
  r = resolveLandmark("WM:9", &m);
  ASSERT_TRUE(r.status);
  EXPECT_NEAR(r.landmark.x, 1.25, 1e-9);
  EXPECT_FALSE(resolveLandmark("WM:9", nullptr).status);
  EXPECT_FALSE(resolveLandmark("WM:10", &m).status);
}

// Renders the ceiling at a pose and localizes it.
struct Rig {
  explicit Rig(sim::World w) : world(std::move(w)), sim(world) {
    for (const auto& l : world.landmarks)
      map.add({l.id, l.x, l.y, l.yaw_deg * M_PI / 180, l.size_m});
    pp.ceiling_height_m = world.ceiling_height_m;
  }
  PoseEstimate locate(const sim::Pose2& at, bool full = true) {
    const sim::SimFrame f = sim.ceilingCamera().render(at, {}, 0);
    const auto t = vision::runQrPipeline(f.image, vision::QrPipelineParams{});
    const std::vector<CodeObservation> obs = observationsFrom(t.decoded);
    const auto& cam = world.ceiling_camera;
    return full ? poseFromCodesFull(obs, cam.info, cam.mount, &map, pp)
                : poseFromCodesPaper(obs, cam.info, cam.mount, &map, pp);
  }
  sim::World world;
  sim::Simulation sim;
  LandmarkMap map;
  PoseParams pp;
};

TEST(PoseFromCodes, FullMethodIsMillimetreAccurateAtManyYawsAndPositions) {
  Rig rig(sim::defaultWorld());  // tilted mount and barrel distortion, both known
  int n = 0;
  for (double yaw : {0.0, 0.7, 1.9, 3.0, -2.2})
    for (const auto& [x, y] : {std::pair{1.55, 1.45}, {3.1, 1.6}, {4.3, 2.8}}) {
      const PoseEstimate e = rig.locate({x, y, yaw});
      ASSERT_TRUE(e.status) << x << "," << y << " yaw " << yaw << ": " << e.status.text() << " ("
                            << e.notes.size() << " notes)";
      EXPECT_LT(std::hypot(e.pose.x - x, e.pose.y - y), 0.01) << x << "," << y << " yaw " << yaw;
      // One 40-pixel code per frame: heading to within a degree (the benchmark averages frames).
      EXPECT_LT(std::abs(std::remainder(e.pose.yaw - yaw, 2 * M_PI)), 1.0 * M_PI / 180);
      ++n;
    }
  EXPECT_EQ(n, 15);
}

TEST(PoseFromCodes, TwoCodesInViewAreFittedTogether) {
  sim::World w = sim::defaultWorld();
  Rig rig(w);
  // Midway between landmarks 1 (0.2, 0.1) and 2 (1.6, 0.1): both in the 1.9 m wide view when the
  // image's long side runs along x (robot yaw ±90°).
  const PoseEstimate e = rig.locate({0.9, 0.1, M_PI / 2});
  ASSERT_TRUE(e.status) << e.status.text();
  EXPECT_EQ(e.codes_used, 2);
  EXPECT_LT(std::hypot(e.pose.x - 0.9, e.pose.y - 0.1), 0.01);
}

TEST(PoseFromCodes, PaperMethodIgnoresTiltAndIsOffByCentimetres) {
  Rig rig(sim::defaultWorld());
  const PoseEstimate p = rig.locate({1.55, 1.45, 0.4}, false);
  const PoseEstimate f = rig.locate({1.55, 1.45, 0.4}, true);
  ASSERT_TRUE(p.status);
  ASSERT_TRUE(f.status);
  const double ep = std::hypot(p.pose.x - 1.55, p.pose.y - 1.45);
  const double ef = std::hypot(f.pose.x - 1.55, f.pose.y - 1.45);
  EXPECT_GT(ep, 0.015);  // 1° of tilt at 1.85 m ≈ 3 cm
  EXPECT_LT(ef, ep / 3);
}

TEST(PoseFromCodes, InconsistentAndHostileCodesAreRejected) {
  Rig rig(sim::defaultWorld());
  const sim::SimFrame f = rig.sim.ceilingCamera().render({0.9, 0.1, M_PI / 2}, {}, 0);
  const auto t = vision::runQrPipeline(f.image, vision::QrPipelineParams{});
  ASSERT_EQ(t.decoded.size(), 2u);
  std::vector<CodeObservation> obs = observationsFrom(t.decoded);
  // A third code that claims to be 30 cm away from where its corners put it.
  CodeObservation liar = obs[0];
  liar.text = "WM:99:50:40";
  for (auto& c : liar.corners) c += cv::Point2f(100, 0);
  for (auto& c : liar.finder_centres) c += cv::Point2f(100, 0);
  obs.push_back(liar);
  CodeObservation action = obs[0];
  action.text = "WMA:cup:goto:1,1";  // not a landmark payload
  obs.push_back(action);
  const auto& cam = rig.world.ceiling_camera;
  const PoseEstimate e = poseFromCodesFull(obs, cam.info, cam.mount, nullptr, rig.pp);
  ASSERT_TRUE(e.status) << e.status.text();
  EXPECT_EQ(e.codes_used, 2);
  ASSERT_EQ(e.rejected_ids.size(), 1u);
  EXPECT_EQ(e.rejected_ids[0], 99);
  EXPECT_LT(std::hypot(e.pose.x - 0.9, e.pose.y - 0.1), 0.01);
  EXPECT_GE(e.notes.size(), 2u);
  EXPECT_FALSE(poseFromCodesFull({}, cam.info, cam.mount, nullptr, rig.pp).status);
}

TEST(PoseFilter, BridgesAGapWithOdometryAndRecoversAtTheNextCode) {
  PoseFilter f;
  // Truth: straight along +x at 1 m/s; odometry overestimates distance by 2 % (drift).
  auto truth = [](double t) { return Pose2D{t, 0.5, 0}; };
  auto odo = [](double t) { return Pose2D{1.02 * t, 0, 0}; };
  f.addOdometry(0, odo(0));
  ASSERT_TRUE(f.addMeasurement(0, truth(0), cv::Matx33d::eye() * 1e-6));
  for (int i = 1; i <= 100; ++i) f.addOdometry(i * 0.01, odo(i * 0.01));
  // One second without codes: dead reckoning, the drift shows.
  EXPECT_NEAR(f.pose().x, 1.02, 1e-6);
  EXPECT_GT(f.covariance()(0, 0), 1e-6);
  // A measurement of t = 0.98 arrives late (at t = 1.0): it is carried forward 2 cm of odometry.
  ASSERT_TRUE(f.addMeasurement(0.98, truth(0.98), cv::Matx33d::eye() * 1e-6));
  EXPECT_NEAR(f.pose().x, 0.98 + 0.02 * 1.02, 2e-3);
  EXPECT_NEAR(f.pose().y, 0.5, 1e-6);
  // An outlier 2 m away is gated out.
  EXPECT_FALSE(f.addMeasurement(1.0, {3.0, 0.5, 0}, cv::Matx33d::eye() * 1e-6));
  // A measurement older than the odometry history is refused.
  for (int i = 101; i <= 400; ++i) f.addOdometry(i * 0.01, odo(i * 0.01));
  EXPECT_FALSE(f.addMeasurement(0.5, truth(0.5), cv::Matx33d::eye() * 1e-6));
}

TEST(PoseFilter, AKidnappedRobotIsRelocalizedByAgreeingCodesButMisreadsAreNot) {
  PoseFilter f;
  const cv::Matx33d R = cv::Matx33d::eye() * 1e-4;  // 1 cm
  // Along +x at 0.5 m/s, odometry exact, a code every 0.1 s.
  double t = 0;
  auto step = [&](double x_true_offset, bool code) {
    t += 0.1;
    f.addOdometry(t, {0.5 * t, 0, 0});
    return code ? f.addMeasurement(t, {0.5 * t + x_true_offset, 1.0, 0}, R) : true;
  };
  f.addOdometry(0, {0, 0, 0});
  ASSERT_TRUE(f.addMeasurement(0, {0, 1.0, 0}, R));
  for (int i = 0; i < 10; ++i) ASSERT_TRUE(step(0, true));
  EXPECT_TRUE(f.confident());
  // Misreads: single codes far away, each somewhere else. Gated out, never a relocalization.
  for (int i = 0; i < 6; ++i) {
    t += 0.1;
    f.addOdometry(t, {0.5 * t, 0, 0});
    EXPECT_FALSE(f.addMeasurement(t, {0.5 * t + (i % 2 ? 3.0 : -2.5), 1.0 + i, 0}, R));
    EXPECT_FALSE(f.confident());  // the map waits while codes disagree with the pose
    ASSERT_TRUE(step(0, true));   // a good code in between: confident again
    EXPECT_TRUE(f.confident());
  }
  EXPECT_EQ(f.relocalizations(), 0);
  EXPECT_NEAR(f.pose().y, 1.0, 1e-3);
  // Kidnapped: picked up and put down 2 m further on; odometry knows nothing of it.
  EXPECT_FALSE(step(2.0, true));
  EXPECT_FALSE(step(2.0, true));
  EXPECT_FALSE(f.confident());
  EXPECT_TRUE(step(2.0, true));  // the third agreeing code: relocalized
  EXPECT_EQ(f.relocalizations(), 1);
  EXPECT_TRUE(f.confident());
  EXPECT_NEAR(f.pose().x, 0.5 * t + 2.0, 1e-3);
  EXPECT_TRUE(step(2.0, true));  // and it tracks from there
  EXPECT_NEAR(f.pose().x, 0.5 * t + 2.0, 1e-3);
}

TEST(PoseFilter, ATurningRobotWhoseOdometryArrivesLateIsNotTakenForAMovedOne) {
  // A robot turning on the spot at 40 °/s, as a mission's turn to the target does. Its SIPs come
  // at 10 Hz, stamped on arrival up to 150 ms late (a busy machine's serial reader); the frames
  // at 30 Hz are stamped at their exposure, and some are newer than the last SIP. Their codes
  // are right to a tenth of a degree. In the soak beside two busy processes the filter took such
  // a turn for a robot picked up and moved (a "relocalized" warning, 5° off) while nobody
  // touched it.
  PoseFilter f;
  const double w = 40 * M_PI / 180;
  auto truth = [&](double t) { return Pose2D{1.0, 2.0, std::remainder(w * t, 2 * M_PI)}; };
  const cv::Matx33d R(1e-6, 0, 0, 0, 1e-6, 0, 0, 0, std::pow(0.1 * M_PI / 180, 2));
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> late(0, 0.15);
  double next_sip = 0, last_stamp = -1;
  int taken = 0;
  for (int frame = 0; frame < 30 * 20; ++frame) {
    const double t = frame / 30.0;
    while (next_sip <= t) {  // the SIPs that have arrived by this frame
      last_stamp = std::max(last_stamp + 1e-3, next_sip + late(rng));  // they come in order
      f.addOdometry(last_stamp, {0, 0, std::remainder(w * next_sip, 2 * M_PI)});
      next_sip += 0.1;
    }
    taken += f.addMeasurement(t, truth(t), R);
  }
  EXPECT_EQ(f.relocalizations(), 0);
  EXPECT_GT(taken, 30 * 20 * 9 / 10);
  // The SIPs' mean delay (75 ms) stays in the heading as a lag of about 3°.
  EXPECT_LT(std::abs(std::remainder(f.pose().yaw - truth(20.0 - 1 / 30.0).yaw, 2 * M_PI)),
            6 * M_PI / 180);
}

TEST(PoseFilter, ARebootedRobotsOdometryRestartDoesNotMoveThePose) {
  PoseFilter f;
  f.addOdometry(0, {3.0, 2.0, 1.0});
  ASSERT_TRUE(f.addMeasurement(0, {1.0, 1.0, 0.5}, cv::Matx33d::eye() * 1e-6));
  for (int i = 1; i <= 10; ++i)
    f.addOdometry(0.1 * i, {3.0 + 0.05 * i * std::cos(1.0), 2.0 + 0.05 * i * std::sin(1.0), 1.0});
  const Pose2D before = f.pose();
  EXPECT_NEAR(before.x, 1.0 + 0.5 * std::cos(0.5), 1e-6);
  // The robot reboots: its odometry starts again at the origin.
  f.addOdometry(1.1, {0, 0, 0});
  EXPECT_EQ(f.odometryResets(), 1);
  EXPECT_NEAR(f.pose().x, before.x, 1e-9);
  EXPECT_NEAR(f.pose().y, before.y, 1e-9);
  EXPECT_NEAR(f.pose().yaw, before.yaw, 1e-9);
  // Motion after the restart is followed in the new odometry frame: 0.1 m forward.
  f.addOdometry(1.2, {0.1, 0, 0});
  EXPECT_NEAR(f.pose().x, before.x + 0.1 * std::cos(before.yaw), 1e-6);
  EXPECT_NEAR(f.pose().y, before.y + 0.1 * std::sin(before.yaw), 1e-6);
  // A fast but real step is motion, not a restart: 0.25 m in 0.1 s (2.5 m/s).
  f.addOdometry(1.3, {0.35, 0, 0});
  EXPECT_EQ(f.odometryResets(), 1);
  // After a silence of seconds a restart to a nearby origin looks like motion; the console
  // knows better (a new connection) and says so: the pose keeps again.
  const Pose2D kept = f.pose();
  f.restartOdometry();
  EXPECT_EQ(f.odometryResets(), 2);
  f.addOdometry(6.0, {0, 0, 0});
  EXPECT_NEAR(f.pose().x, kept.x, 1e-9);
  EXPECT_NEAR(f.pose().y, kept.y, 1e-9);
  f.addOdometry(6.1, {0.1, 0, 0});
  EXPECT_NEAR(f.pose().x, kept.x + 0.1 * std::cos(kept.yaw), 1e-6);
}

TEST(Calibration, RecoversKnownIntrinsicsFromSyntheticChessboardViews) {
  const ChessboardSpec board{8, 6, 0.03};
  const cv::Matx33d K(600, 0, 320, 0, 600, 240, 0, 0, 1);
  const std::vector<double> D = {-0.1, 0.02, 0, 0, 0};
  std::vector<cv::Mat> views;
  for (int k = 0; k < 9; ++k) {
    cv::Vec3d rvec, tvec;
    sim::chessboardPose(k, rvec, tvec);
    views.push_back(sim::renderChessboardView(board, K, D, rvec, tvec, {640, 480}));
  }
  views.push_back(cv::Mat(480, 640, CV_8UC1, cv::Scalar(128)));  // no board in this one
  const CalibrationResult r = calibrateCamera(views, board);
  ASSERT_TRUE(r.status) << r.status.text();
  ASSERT_EQ(r.failed_views.size(), 1u);
  EXPECT_EQ(r.failed_views[0], 9);
  EXPECT_LT(r.rms_px, 0.5);
  EXPECT_NEAR(r.camera.fx, 600, 6);
  EXPECT_NEAR(r.camera.fy, 600, 6);
  EXPECT_NEAR(r.camera.cx, 320, 5);
  EXPECT_NEAR(r.camera.cy, 240, 5);
  EXPECT_NEAR(r.camera.dist[0], -0.1, 0.03);
  // The result round-trips through ROS camera_info YAML.
  const std::string path = testing::TempDir() + "/cam.yaml";
  ASSERT_TRUE(saveCameraInfo(path, r.camera));
  CameraInfo back;
  ASSERT_TRUE(loadCameraInfo(path, back));
  EXPECT_NEAR(back.fx, r.camera.fx, 1e-4);
  EXPECT_NEAR(back.dist[0], r.camera.dist[0], 1e-6);
}

// How far apart two calibrations put the source pixel of an undistorted image, each undistorting
// into its own pinhole camera (cv::initUndistortRectifyMap with the camera's own matrix): the
// largest difference over the output pixels `at`, in pixels.
double rectifyMapDisagreementPx(const CameraInfo& a, const CameraInfo& b,
                                const std::vector<cv::Point2d>& at) {
  double worst = 0;
  for (const cv::Point2d& q : at) {
    cv::Point2d sa, sb;
    if (!a.project({(q.x - a.cx) / a.fx, (q.y - a.cy) / a.fy, 1}, sa) ||
        !b.project({(q.x - b.cx) / b.fx, (q.y - b.cy) / b.fy, 1}, sb))
      return 1e9;
    worst = std::max(worst, std::hypot(sa.x - sb.x, sa.y - sb.y));
  }
  return worst;
}

std::vector<cv::Point2d> imageGrid(const CameraInfo& c, int step = 8) {
  std::vector<cv::Point2d> g;
  for (int y = 0; y < c.height; y += step)
    for (int x = 0; x < c.width; x += step) g.push_back({double(x), double(y)});
  for (int y = 0; y < c.height; y += step) g.push_back({double(c.width - 1), double(y)});
  for (int x = 0; x < c.width; x += step) g.push_back({double(x), double(c.height - 1)});
  g.push_back({double(c.width - 1), double(c.height - 1)});
  return g;
}

TEST(Calibration, FifteenViewsAsTheCoverageBarsAskRecoverTheSimulatedCamera) {
  const CameraInfo truth = sim::defaultWorld().ceiling_camera.info;  // fx 623, k1 −0.04, k2 0.01
  const ChessboardSpec board{9, 6, 0.025};                           // the panel's default board
  std::vector<cv::Mat> views;
  std::vector<ViewMeasures> measures;
  std::vector<double> fill;
  for (int k = 0; k < 15; ++k) {
    cv::Vec3d rvec, tvec;
    sim::chessboardSweep(k, board, truth.K(), {truth.width, truth.height}, rvec, tvec);
    std::vector<double> dist(truth.dist.begin(), truth.dist.end());
    views.push_back(
        sim::renderChessboardView(board, truth.K(), dist, rvec, tvec, {truth.width, truth.height}));
    std::vector<cv::Point2f> corners;
    ASSERT_TRUE(findChessboard(views.back(), board, corners))
        << "view " << k << " shows the whole board";
    measures.push_back(measureView(corners, board, {truth.width, truth.height}));
    if (k == 2) {
      const Coverage early = coverage(measures);
      EXPECT_FALSE(early.complete);
      EXPECT_NE(early.missing.find("more views"), std::string::npos) << early.missing;
    }
  }
  const Coverage c = coverage(measures);
  EXPECT_TRUE(c.complete) << "x " << c.x << " y " << c.y << " size " << c.size << " skew " << c.skew
                          << ": " << c.missing;
  const CalibrationResult r = calibrateCamera(views, board);
  ASSERT_TRUE(r.status) << r.status.text();
  EXPECT_EQ(r.used_views.size(), 15u);
  EXPECT_TRUE(r.coverage.complete);
  EXPECT_EQ(r.terms, DistortionTerms::kRadial2)
      << "the data does not ask for k3 or tangential terms";
  EXPECT_TRUE(r.trustworthy()) << (r.warnings.empty() ? "" : r.warnings[0]);
  EXPECT_NEAR(r.camera.fx, truth.fx, truth.fx * 0.005);
  EXPECT_NEAR(r.camera.fy, truth.fy, truth.fy * 0.005);
  EXPECT_NEAR(r.camera.cx, truth.cx, 2.0);
  EXPECT_NEAR(r.camera.cy, truth.cy, 2.0);
  const double worst = rectifyMapDisagreementPx(truth, r.camera, imageGrid(truth));
  EXPECT_LE(worst, 0.3) << "undistortion against the true model over the whole image";
  std::printf(
      "15 swept views: RMS %.3f px, fx %.2f (true %.1f, ±%.2f), fy %.2f, cx %.2f (true %.1f, "
      "±%.2f), "
      "cy %.2f (true %.1f), k1 %.4f k2 %.4f, undistortion within %.3f px\n",
      r.rms_px, r.camera.fx, truth.fx, r.sigma.fx, r.camera.fy, r.camera.cx, truth.cx, r.sigma.cx,
      r.camera.cy, truth.cy, r.camera.dist[0], r.camera.dist[1], worst);
}

TEST(Calibration, TheResultNamesItsCameraAndTheTermsItDidNotFit) {
  CalibrationResult r;
  r.camera.name = "ceiling_camera";
  r.camera.dist = {-0.21, 0.05, 0, 0, 0};
  r.sigma.k1 = 0.002;
  r.sigma.k2 = 0.004;
  r.terms = DistortionTerms::kRadial2;
  const std::string s = describeCalibration(r);
  EXPECT_EQ(s.rfind("camera ceiling_camera (640x480): RMS", 0), 0u) << s;
  EXPECT_NE(s.find("k1 -0.2100 ± 0.0020  k2 0.0500 ± 0.0040  (p1 p2 k3 not fitted: held at 0)"),
            std::string::npos)
      << s;
  EXPECT_EQ(s.find("p1 0.0"), std::string::npos) << s;  // no "0.00000 ± 0.00000"
  r.terms = DistortionTerms::kFull;
  EXPECT_EQ(describeCalibration(r).find("not fitted"), std::string::npos);
}

TEST(Calibration, ViewsNearOnePoseAreFlaggedNotTrusted) {
  // The operator's old mistake: ten views of a board that hardly moves.
  const CameraInfo truth = sim::defaultWorld().ceiling_camera.info;
  const ChessboardSpec board{9, 6, 0.025};
  std::vector<cv::Mat> views;
  for (int k = 0; k < 10; ++k) {
    const cv::Vec3d rvec(0.05 * (k % 3) - 0.05, 0.04 * (k % 2), 0.02 * k),
        tvec(-0.1 + 0.003 * k, -0.06, 0.55);
    std::vector<double> dist(truth.dist.begin(), truth.dist.end());
    views.push_back(
        sim::renderChessboardView(board, truth.K(), dist, rvec, tvec, {truth.width, truth.height}));
  }
  CalibrationParams full;
  full.terms = DistortionTerms::kFull;  // what the old panel fitted: every term
  const CalibrationResult r = calibrateCamera(views, board, "camera", full);
  ASSERT_TRUE(r.status) << r.status.text();
  EXPECT_FALSE(r.coverage.complete);
  EXPECT_FALSE(r.coverage.missing.empty());
  EXPECT_FALSE(r.trustworthy()) << "an ill-conditioned fit must say so";
  EXPECT_FALSE(r.warnings.empty());
}

TEST(Calibration, OpenCvsRealChessboardPhotosKeepTheirResult) {
  // opencv-doc's left01 … left14 (9 × 6 inner corners); left10 is not shipped.
  const std::string dir = "/usr/share/doc/opencv-doc/examples/data/";
  std::vector<cv::Mat> views;
  for (int i = 1; i <= 14; ++i) {
    if (i == 10) continue;
    char name[32];
    std::snprintf(name, sizeof name, "left%02d.jpg", i);
    cv::Mat g = cv::imread(dir + name, cv::IMREAD_GRAYSCALE);
    if (!g.empty()) views.push_back(g);
  }
  if (views.empty()) GTEST_SKIP() << "opencv-doc is not installed";
  const CalibrationResult r = calibrateCamera(views, {9, 6, 0.025});
  ASSERT_TRUE(r.status) << r.status.text();
  EXPECT_EQ(r.used_views.size(), 13u);
  // Before model selection (every term fitted) this set gave fx 536.07 fy 536.02 cx 342.37
  // cy 235.54, k1 −0.2651 k2 −0.0467 p1 0.0018 p2 −0.0003 k3 0.2523, RMS 0.409 px.
  CameraInfo before = r.camera;
  before.fx = 536.073417, before.fy = 536.016331, before.cx = 342.370387, before.cy = 235.536859;
  before.dist = {-0.26508981, -0.04674577, 0.00183302, -0.00031472, 0.25231908};
  EXPECT_NEAR(r.camera.fx, before.fx, before.fx * 0.005);
  EXPECT_NEAR(r.camera.fy, before.fy, before.fy * 0.005);
  EXPECT_NEAR(r.camera.cx, before.cx, 2.0);
  EXPECT_NEAR(r.camera.cy, before.cy, 2.0);
  EXPECT_LT(r.rms_px, 0.409 * 1.1);
  // Where the boards were, both undistort alike (beyond them a sixth-order term only
  // extrapolates).
  std::vector<cv::Point2d> seen;
  for (const cv::Mat& g : views) {
    std::vector<cv::Point2f> corners;
    if (findChessboard(g, {9, 6, 0.025}, corners))
      for (const auto& p : corners) seen.push_back(p);
  }
  const double worst = rectifyMapDisagreementPx(before, r.camera, seen);
  EXPECT_LE(worst, 1.0);
  std::printf(
      "left*.jpg: %s, RMS %.3f px, fx %.2f fy %.2f cx %.2f cy %.2f, undistortion within %.2f px of "
      "the earlier result at every observed corner; %zu warnings\n",
      distortionTermsName(r.terms), r.rms_px, r.camera.fx, r.camera.fy, r.camera.cx, r.camera.cy,
      worst, r.warnings.size());
}

TEST(Files, MalformedYamlIsAnErrorNotACrash) {
  // Found by fuzzing (tests/fuzz/regressions/files): a flow mapping with a stray ':' makes
  // OpenCV's YAML parser throw std::length_error, which used to end the program.
  const std::string path = testing::TempDir() + "/bad_landmarks.yaml";
  {
    std::ofstream f(path);
    const char bytes[] =
        "landmarks:\x0a"
        "  - {id: 1, :x0 .2, y: 0.1, y\xa7"
        "w: 0, size: 0.12}\x0a"
        "  - {id: 2, x: 1.6, y: 0.1, y#aw: 90, size: 0.12}\x0a"
        "";
    f.write(bytes, sizeof bytes - 1);
  }
  LandmarkMap m;
  const Status st = m.load(path);
  EXPECT_EQ(st.code(), StatusCode::kCorrupt) << st.text();
  EXPECT_NE(st.text().find(path), std::string::npos) << "the message names the file";
  CameraInfo c;
  EXPECT_FALSE(loadCameraInfo(path, c));
}

TEST(CameraModel, ProjectAndUndistortAreInverseAndMountsParse) {
  CameraInfo c;
  c.dist = {-0.2, 0.05, 0.001, -0.001, 0};
  for (double x : {-0.4, 0.0, 0.3})
    for (double y : {-0.3, 0.2}) {
      cv::Point2d px;
      ASSERT_TRUE(c.project({x, y, 1}, px));
      const cv::Point2d n = c.undistort(px);
      EXPECT_NEAR(n.x, x, 1e-6);
      EXPECT_NEAR(n.y, y, 1e-6);
    }
  Mount m;
  ASSERT_TRUE(parseMount("0,0,0.60,0,0,90", m));
  // The contract's upward camera: optical z up, image top (−y) towards the robot's front (+x).
  const Eigen::Matrix3d R = m.transform().linear();
  EXPECT_NEAR(R(2, 2), 1, 1e-12);
  EXPECT_NEAR((R * Eigen::Vector3d(0, -1, 0)).x(), 1, 1e-12);
  EXPECT_FALSE(parseMount("1,2,3", m));
  EXPECT_FALSE(parseMount("1,2,3,4,5,nan", m));
}

}  // namespace
}  // namespace waymark::loc
