// waymark-cli bench-loc: the ceiling experiment in the simulator. The robot drives a loop under
// the landmark grid; every camera frame is rendered, decoded and localized by the paper's method
// and the full method, and the fused track (odometry + codes, with the processing latency) is
// compared with the ground truth at every frame — all from the same frames, in one run.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <iostream>
#include <sstream>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>

#include "cli/cli_common.h"
#include "cli/commands.h"
#include "cli/sim_mission.h"
#include "common/json.h"
#include "loc/pose_filter.h"
#include "sim/simulation.h"
#include "survey/survey.h"

namespace waymark::cli {
namespace {

struct Stats {
  std::string name;
  int frames = 0, with_code = 0, localized = 0;
  int whole_localized = 0;  // localized frames among those that show a whole code
  double wholeShare() const { return with_code ? 100.0 * whole_localized / with_code : 0; }
  std::vector<double> err_cm, yaw_deg, ms;
  /// One frame: its time, whether a whole code is in view, and the pose (none: not localized).
  void add(bool whole, double frame_ms, const loc::Pose2D* pose, const sim::Pose2& truth) {
    ++frames;
    with_code += whole;
    ms.push_back(frame_ms);
    if (!pose) return;
    ++localized;
    whole_localized += whole;
    err_cm.push_back(100 * std::hypot(pose->x - truth.x, pose->y - truth.y));
    yaw_deg.push_back(std::abs(std::remainder(pose->yaw - truth.th, 2 * M_PI)) * 180 / M_PI);
  }
  double maxCm() const {
    return err_cm.empty() ? 0 : *std::max_element(err_cm.begin(), err_cm.end());
  }
  std::string json() const {
    std::ostringstream o;
    o << "{\"frames\": " << frames << ", \"frames_with_code\": " << with_code
      << ", \"localized\": " << localized
      << ", \"whole_code_localized_pct\": " << jsonNumber(wholeShare(), 2)
      << ", \"mean_cm\": " << jsonNumber(mean(err_cm), 3)
      << ", \"p95_cm\": " << jsonNumber(percentile(err_cm, 95), 3)
      << ", \"max_cm\": " << jsonNumber(maxCm(), 3)
      << ", \"yaw_mean_deg\": " << jsonNumber(mean(yaw_deg), 4)
      << ", \"median_ms\": " << jsonNumber(median(ms), 4)
      << ", \"p99_ms\": " << jsonNumber(percentile(ms, 99), 4) << "}";
    return o.str();
  }
};

// A loop: a rounded rectangle, sampled as a polyline.
std::vector<cv::Point2d> loopPath(cv::Rect2d r, double radius) {
  std::vector<cv::Point2d> p;
  const double x0 = r.x + radius, x1 = r.x + r.width - radius, y0 = r.y + radius,
               y1 = r.y + r.height - radius;
  const cv::Point2d c[4] = {{x1, y0}, {x1, y1}, {x0, y1}, {x0, y0}};
  for (int k = 0; k < 4; ++k)
    for (int i = 0; i <= 20; ++i) {
      const double a = -M_PI / 2 + k * M_PI / 2 + i * (M_PI / 2) / 20;
      p.push_back(c[k] + radius * cv::Point2d(std::cos(a), std::sin(a)));
    }
  return p;
}

// Pure pursuit on the loop: the rotational velocity that steers towards a point `look` ahead.
double pursuit(const std::vector<cv::Point2d>& path, const sim::Pose2& q, double v, double look,
               size_t& idx) {
  const cv::Point2d me(q.x, q.y);
  for (int guard = 0; guard < 200 && cv::norm(path[idx % path.size()] - me) < look; ++guard) ++idx;
  const cv::Point2d t = path[idx % path.size()] - me;
  const double alpha = std::remainder(std::atan2(t.y, t.x) - q.th, 2 * M_PI);
  return 2 * v * std::sin(alpha) / look;
}

/// Ground truth: is a whole code inside the ceiling camera's image, a pixel in from its edges?
bool wholeCodeInView(const sim::World& world, const Eigen::Isometry3d& T_bc,
                     const sim::Pose2& truth) {
  const loc::CameraInfo& ci = world.ceiling_camera.info;
  Eigen::Isometry3d T_wb = Eigen::Isometry3d::Identity();
  T_wb.linear() = Eigen::AngleAxisd(truth.th, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T_wb.translation() = Eigen::Vector3d(truth.x, truth.y, 0);
  const Eigen::Isometry3d T_cw = (T_wb * T_bc).inverse();
  for (const auto& l : world.landmarks) {
    const loc::Landmark lm{l.id, l.x, l.y, l.yaw_deg * M_PI / 180, l.size_m};
    bool in = true;
    for (const auto& c : lm.corners()) {
      cv::Point2d px;
      if (!ci.project(T_cw * Eigen::Vector3d(c.x, c.y, world.ceiling_height_m), px) || px.x < 1 ||
          px.y < 1 || px.x > ci.width - 2 || px.y > ci.height - 2)
        in = false;
    }
    if (in) return true;
  }
  return false;
}

/// The experiment's world: no obstacles, a test rig that turns and stops as fast as it starts,
/// a 1 ms exposure, and the loop under the landmark grid it drives (the robot put on its start).
std::vector<cv::Point2d> prepareLoop(sim::World& world, double speed) {
  world.obstacles.clear();
  world.robot.max_vel_mps = std::max(world.robot.max_vel_mps, speed);
  world.robot.accel_mps2 = world.robot.decel_mps2 = 5;
  world.robot.rot_accel_dps2 = world.robot.rot_decel_dps2 = 2000;
  world.robot.max_rotvel_dps = 400;
  world.ceiling_camera.exposure_ms = 1.0;
  double lx0 = 1e9, ly0 = 1e9, lx1 = -1e9, ly1 = -1e9;
  for (const auto& l : world.landmarks) {
    lx0 = std::min(lx0, l.x);
    ly0 = std::min(ly0, l.y);
    lx1 = std::max(lx1, l.x);
    ly1 = std::max(ly1, l.y);
  }
  const cv::Rect2d area(lx0 + 0.3, ly0 + 0.3, std::max(0.8, lx1 - lx0 - 0.6),
                        std::max(0.8, ly1 - ly0 - 0.6));
  auto path = loopPath(area, std::min({0.7, area.width / 2.5, area.height / 2.5}));
  world.robot.x = path.front().x;
  world.robot.y = path.front().y;
  world.robot.yaw_deg = 0;
  return path;
}

void printTable(const Stats& paper, const Stats& full, const Stats& fused) {
  std::printf("%-7s %7s %10s %10s %7s %9s %8s %8s %11s %10s %8s\n", "method", "frames", "with_code",
              "localized", "whole%", "mean_cm", "p95_cm", "max_cm", "yaw_mean_d", "median_ms",
              "p99_ms");
  for (const Stats* st : {&paper, &full, &fused})
    std::printf("%-7s %7d %10d %10d %7.2f %9.3f %8.3f %8.3f %11.4f %10.4f %8.4f\n",
                st->name.c_str(), st->frames, st->with_code, st->localized, st->wholeShare(),
                mean(st->err_cm), percentile(st->err_cm, 95), st->maxCm(), mean(st->yaw_deg),
                median(st->ms), percentile(st->ms, 99));
  std::printf("paper (reference): 6.02 cm mean, 13.0 cm max, 20-30 ms per localization\n");
  std::printf(
      "targets (issue 15): whole%% >= 99, mean <= 0.2 cm, max <= 1.5 cm; p99 <= 5 ms at 640x480; "
      "median <= 2.5 ms at 1280x960, <= 4 ms at 1920x1080\n");
}

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

struct BenchLocOptions {
  int frames = 0, fps = 0;
  double speed = 0;
  bool json = false, stages = false, map_frame = false;
  std::string save_dir, profile, map;
};

/// The rigid transform that takes the world's frame to the map's: the best fit of the world's
/// codes onto the map's (identity when they share fewer than two).
loc::Pose2D worldToMap(const sim::World& world, const loc::LandmarkMap& map) {
  std::vector<cv::Point2d> from, to;
  for (const auto& l : world.landmarks)
    if (const loc::Landmark* m = map.find(l.id)) {
      from.push_back({l.x, l.y});
      to.push_back({m->x, m->y});
    }
  if (from.size() < 2) return {};
  return loc::rigidFit(from, to, std::vector<double>(from.size(), 1.0));
}

sim::Pose2 transformed(const loc::Pose2D& T, const sim::Pose2& p) {
  const double c = std::cos(T.yaw), s = std::sin(T.yaw);
  return {T.x + c * p.x - s * p.y, T.y + s * p.x + c * p.y, p.th + T.yaw};
}

/// The landmark map localization runs on: the world's own (the truth), a file (a survey's), or
/// "tape:SIGMA_CM[:SEED]", the world's codes as a tape measure gives them (each position off by a
/// Gaussian error of that σ, the heading by survey::tapeYawSigma of it). False after saying why.
bool landmarkMapFor(const std::string& spec, const sim::World& world, loc::LandmarkMap& out) {
  out = landmarkMapOf(world);
  if (spec.empty()) return true;
  if (spec.rfind("tape:", 0) == 0) {
    double sigma_cm = 0;
    int seed = 1;
    const std::string rest = spec.substr(5);
    const size_t colon = rest.find(':');
    if (!parseDouble(rest.substr(0, colon), 0, 100, sigma_cm) ||
        (colon != std::string::npos && !parseInt(rest.substr(colon + 1), 0, 1 << 30, seed))) {
      std::cerr << "waymark-cli bench-loc: --map tape:SIGMA_CM[:SEED], not " << spec << "\n";
      return false;
    }
    cv::RNG rng(static_cast<uint64_t>(seed));
    loc::LandmarkMap taped;
    for (auto [id, l] : out.all()) {
      l.x += rng.gaussian(sigma_cm / 100);
      l.y += rng.gaussian(sigma_cm / 100);
      l.yaw_rad += rng.gaussian(survey::tapeYawSigma(sigma_cm / 100));
      taped.add(l);
    }
    out = taped;
    return true;
  }
  if (const Status st = out.load(spec); !st) {
    std::cerr << "waymark-cli bench-loc: --map: " << st.text() << "\n";
    return false;
  }
  return true;
}

/// bench-loc's options, and its world (the camera at the resolution asked for, behind the same
/// lens); false after saying what is wrong on stderr.
bool readOptions(int argc, char** argv, int first, BenchLocOptions& o, sim::World& world) {
  Args a(argc, argv, first);
  std::string world_path, frames_s = "3000", speed_s = "2.5", res_s = "640x480", fps_s = "120";
  while (!a.done() && a.error.empty()) {
    if (a.option("--world", &world_path) || a.option("--frames", &frames_s) ||
        a.option("--speed-mps", &speed_s) || a.option("--res", &res_s) ||
        a.option("--fps", &fps_s) || a.option("--save", &o.save_dir) ||
        a.option("--profile", &o.profile) || a.option("--map", &o.map))
      continue;
    if (a.flag("--json", o.json)) continue;
    if (a.flag("--stages", o.stages)) continue;
    if (a.flag("--map-frame", o.map_frame)) continue;
    a.error = "unknown argument " + a.peek();
  }
  o.speed = std::atof(speed_s.c_str());
  if (a.error.empty() && !parseInt(frames_s, 10, 10000000, o.frames))
    a.error = "--frames takes 10..10^7";
  if (a.error.empty() && !parseInt(fps_s, 1, 1000, o.fps)) a.error = "--fps takes 1..1000";
  if (a.error.empty() && !(o.speed > 0 && o.speed <= 5)) a.error = "--speed-mps takes (0, 5]";
  loadWorldOption(a, world_path, world);
  // The experiment's geometry; the camera at the resolution asked for, behind the same lens.
  if (a.error.empty())
    if (const Status st = sim::setCameraResolution(world.ceiling_camera, res_s); !st)
      a.error = "--res: " + st.message();
  if (!a.error.empty()) {
    std::cerr << "waymark-cli bench-loc: " << a.error << "\n";
    return false;
  }
  return true;
}

/// The frames worth a look, saved: a whole code not localized, slower than the 5 ms budget, or
/// localized over a centimetre off.
void saveIfWorthALook(const std::string& dir, int k, bool whole, bool localized, double ms,
                      double err_cm, const cv::Mat& image) {
  const bool miss = whole && !localized;
  if (!miss && ms <= 5.0 && err_cm <= 1.0) return;
  char name[96];
  std::snprintf(name, sizeof name, "/%05d-%s-%.1fms-%.2fcm.png", k,
                miss           ? "miss"
                : err_cm > 1.0 ? "far"
                               : "slow",
                ms, err_cm);
  cv::imwrite(dir + name, image);
}

}  // namespace

int runBenchLoc(int argc, char** argv, int first) {
  cv::setNumThreads(1);  // single-threaded: the pose times are one core's
  BenchLocOptions opt;
  sim::World world = sim::defaultWorld();
  if (!readOptions(argc, argv, first, opt, world)) return kExitUsage;
  const int frames = opt.frames, fps = opt.fps;
  const double speed = opt.speed;
  const bool json = opt.json, stages = opt.stages;
  const std::string &save_dir = opt.save_dir, &profile = opt.profile;
  const auto path = prepareLoop(world, speed);
  const loc::CameraInfo& ci = world.ceiling_camera.info;
  sim::Simulation sim(world);
  sim.robot().enable(true);

  loc::LandmarkMap map;
  if (!landmarkMapFor(opt.map, world, map)) return kExitUsage;
  const loc::Pose2D to_map = opt.map_frame ? worldToMap(world, map) : loc::Pose2D{};
  loc::PoseParams pp;
  pp.ceiling_height_m = world.ceiling_height_m;
  vision::QrPipelineParams vp;
  if (!profile.empty() && !applyProfile(profile, vp)) return kExitUsage;
  vp = vision::forPose(vp);
  loc::PoseFilter filter;
  Stats paper{"paper"}, full{"full"}, fused{"fused"};
  StageTable stage_table;
  struct Pending {
    double t_exposure, t_ready;
    loc::Pose2D z;
    cv::Matx33d cov;
  };
  std::deque<Pending> pending;
  const double dt = 1.0 / fps;
  size_t idx = 0;
  const Eigen::Isometry3d T_bc = world.ceiling_camera.mount.transform();
  // Warm-up: reach speed on the loop before measuring.
  for (int i = 0; i < fps * 2; ++i) {
    sim.robot().setVelocity(speed);
    sim.robot().setRotVelocity(pursuit(path, sim.robot().truePose(), speed, 0.5, idx));
    sim.step(dt);
  }
  for (int k = 0; k < frames; ++k) {
    sim.robot().setVelocity(speed);
    sim.robot().setRotVelocity(pursuit(path, sim.robot().truePose(), speed, 0.5, idx));
    sim.step(dt);
    const double t = sim.time();
    const sim::Pose2 true_pose = sim.robot().truePose();
    const sim::Pose2 truth = transformed(to_map, true_pose);  // in the map's frame
    const sim::Pose2 odo = sim.robot().odometry();
    filter.addOdometry(t, {odo.x, odo.y, odo.th});
    // Measurements whose processing has finished by now are applied at their exposure time.
    while (!pending.empty() && pending.front().t_ready <= t) {
      filter.addMeasurement(pending.front().t_exposure, pending.front().z, pending.front().cov);
      pending.pop_front();
    }
    const bool whole = wholeCodeInView(world, T_bc, true_pose);
    const sim::SimFrame f = sim.renderCeiling();
    const auto t0 = std::chrono::steady_clock::now();
    const auto trace = vision::runQrPipeline(f.image, vp);
    const auto obs = loc::observationsFrom(trace.decoded);
    const double decode_ms = msSince(t0);
    auto t1 = std::chrono::steady_clock::now();
    const loc::PoseEstimate ep =
        loc::poseFromCodesPaper(obs, ci, world.ceiling_camera.mount, &map, pp);
    const double paper_ms = decode_ms + msSince(t1);
    t1 = std::chrono::steady_clock::now();
    const loc::PoseEstimate ef =
        loc::poseFromCodesFull(obs, ci, world.ceiling_camera.mount, &map, pp);
    const double full_ms = decode_ms + msSince(t1);
    const double err_cm =
        ef.status ? 100 * std::hypot(ef.pose.x - truth.x, ef.pose.y - truth.y) : 0;
    if (!save_dir.empty())
      saveIfWorthALook(save_dir, k, whole, ef.status.isOk(), full_ms, err_cm, f.image);
    stage_table.add(trace, full_ms - trace.total_ms);
    paper.add(whole, paper_ms, ep.status ? &ep.pose : nullptr, truth);
    full.add(whole, full_ms, ef.status ? &ef.pose : nullptr, truth);
    // Fused: the estimate at this frame's time, before this frame's own measurement is ready.
    const loc::Pose2D q = filter.initialised() ? filter.pose() : loc::Pose2D{};
    fused.add(whole, full_ms, filter.initialised() ? &q : nullptr, truth);
    if (ef.status)
      pending.push_back({f.stamp_s, f.stamp_s + full_ms / 1000.0, ef.pose, ef.covariance});
  }
  if (json) {
    std::cout << "{\"paper\": " << paper.json() << ", \"full\": " << full.json()
              << ", \"fused\": " << fused.json() << "}\n";
    return kExitOk;
  }
  std::printf(
      "ceiling localization: %d frames at %d fps, %dx%d, %.2f m/s, 1 ms exposure, codes %.2f m "
      "on a %.2f m ceiling, camera at %.2f m\n",
      frames, fps, ci.width, ci.height, speed,
      world.landmarks.empty() ? 0 : world.landmarks[0].size_m, world.ceiling_height_m,
      world.ceiling_camera.mount.z);
  printTable(paper, full, fused);
  if (stages) {
    std::printf("\nper stage, method full (pose = observations + full pose):\n");
    stage_table.print();
  }
  return kExitOk;
}

}  // namespace waymark::cli
