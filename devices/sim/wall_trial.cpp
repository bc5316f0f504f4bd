#include "sim/wall_trial.h"

#include <cmath>
#include <random>

#include <opencv2/imgproc.hpp>

#include "common/stats.h"
#include "decoders/qr_writer.h"
#include "plan/navigator.h"
#include "sim/scip_server.h"
#include "sim/sim_nav.h"
#include "sim/simulation.h"

namespace waymark::sim {

namespace {

/// Distance code → camera at the grasping stand-off: the object midway in the gripper's mouth.
double standoffCameraDistance(const World& world, const WallTarget& t) {
  return t.object_offset_m + (kMouthNear + kMouthFar) / 2 - world.front_camera.mount.x;
}

/// Outer side of the pink border (m): the symbol with its 4-module quiet zone, plus the border.
double borderSide(const WallTarget& t, int dim) { return t.size_m * (dim + 8.0) / dim + 2 * t.border_m; }

int symbolDim(const std::string& payload) {
  qr::BitMatrix m;
  return dev::writeQrLargestModules(payload, m) ? m.dim() : 21;
}

int gripperCmd(servo::GripperRequest r) {
  switch (r) {
    case servo::GripperRequest::kOpen: return 1;
    case servo::GripperRequest::kClose: return 2;
    case servo::GripperRequest::kLiftUp: return 4;
    case servo::GripperRequest::kLiftDown: return 5;
    default: return 0;
  }
}

}  // namespace

Pose2 wallTrialStart(const World& world, const WallTrialSpec& spec) {
  const WallTarget& tgt = world.targets.at(spec.target);
  // On the code's normal at the given camera distance, shifted sideways, turned.
  const double yaw = tgt.yaw_deg * M_PI / 180;
  const cv::Point2d n(std::cos(yaw), std::sin(yaw)), side(-n.y, n.x);
  const double centre_dist = spec.distance_m + world.front_camera.mount.x;
  const cv::Point2d p = cv::Point2d(tgt.x, tgt.y) + n * centre_dist + side * spec.lateral_m;
  const double facing = std::atan2(tgt.y - p.y, tgt.x - p.x);
  return {p.x, p.y, facing + spec.heading_deg * M_PI / 180};
}

servo::MissionParams wallMissionParams(const World& world, size_t target, servo::ControllerKind controller) {
  servo::MissionParams mp;
  const WallTarget& t = world.targets.at(target);
  const loc::CameraInfo& ci = world.front_camera.info;
  mp.servo.controller = controller;
  mp.servo.standoff_m = standoffCameraDistance(world, t);
  mp.servo.expected_size_px = ci.fy * borderSide(t, symbolDim(t.payload)) / mp.servo.standoff_m;
  mp.servo.centre_x_px = ci.cx + 0.5;  // pixel-edge coordinates of the marker box
  mp.servo.fx_px = ci.fx;
  mp.map_area = world.bounds;
  return mp;
}

WallTrialResult runWallTrial(const World& base, const WallTrialSpec& spec, const servo::MissionParams& mp,
                             const marker::MarkerParams& mk, const vision::QrPipelineParams& qr) {
  WallTrialResult r;
  World world = base;
  const WallTarget& tgt = world.targets.at(spec.target);
  const Pose2 start = wallTrialStart(world, spec);
  world.robot.x = start.x;
  world.robot.y = start.y;
  world.robot.yaw_deg = start.th * 180 / M_PI;
  world.robot.seed = spec.seed;
  Simulation sim(world);
  SimRobot& robot = sim.robot();
  robot.enable(true);
  sim.frontCamera().setExposure(spec.exposure_ms);

  qr::BitMatrix truth;
  dev::writeQrLargestModules(tgt.payload, truth);
  servo::Mission mission(mp);
  mission.start(0);
  std::optional<plan::Navigator> nav;
  std::mt19937_64 rng(spec.seed);
  const double dt = 1.0 / spec.frame_hz;
  bool want_read = false;
  int nav_ticks = 0;
  std::string nav_state;
  for (double t = 0; t < spec.max_time_s && mission.active(); t += dt) {
    sim.step(dt);
    servo::MissionInput in;
    in.t = sim.time();
    // The camera matters until the code is read; grasping and acting go by the robot's sensors.
    const bool looking = mission.state() != servo::MissionState::kGrasp && mission.state() != servo::MissionState::kAct;
    SimFrame f;
    marker::MarkerResult m;
    double marker_ms = 0;
    if (looking) {
      f = sim.renderFront();
      ++r.frames;
      in.have_frame = true;
      const double t0 = steadySeconds();
      m = marker::findPinkBorder(f.image, mk);
      marker_ms = (steadySeconds() - t0) * 1000;
      r.marker_ms_total += marker_ms;
    }
    in.marker_found = m.found;
    in.marker_size_px = m.box.height;
    in.marker_centre_x_px = m.box.x + m.box.width / 2.0;
    if (want_read && m.found) {
      // Identification on the border's window only (the paper's "inner region").
      const double t1 = steadySeconds();
      cv::Mat gray;
      cv::cvtColor(f.image(m.inner), gray, cv::COLOR_BGR2GRAY);
      const vision::PipelineTrace tr = vision::runQrPipeline(gray, qr);
      r.read_ms_total += marker_ms + (steadySeconds() - t1) * 1000;
      ++r.read_images;
      in.read_attempted = true;
      if (!tr.decoded.empty()) {
        in.read_text = tr.decoded.front().text;
        if (*in.read_text == tgt.payload) r.identified = true;
        else r.data_error = true;
        // Raw module errors: the sampled grid before Reed–Solomon against the symbol printed.
        const int from = tr.decoded_from.front();
        const vision::CodeTrace& ct = tr.passes[from / 1000].codes[from % 1000];
        const qr::BitMatrix bits = ct.decode.mirrored ? ct.sampling.bits.transposed() : ct.sampling.bits;
        if (bits.dim() == truth.dim()) {
          for (int y = 0; y < truth.dim(); ++y)
            for (int x = 0; x < truth.dim(); ++x) r.raw_module_errors += bits.get(x, y) != truth.get(x, y);
          r.raw_modules += static_cast<long>(truth.dim()) * truth.dim();
        }
      }
    }
    in.v = robot.v();
    in.w = robot.w();
    const GripperSim& g = robot.gripper();
    in.paddles_open = g.paddles >= 0.999;
    in.paddles_closed = g.paddles <= 0.001 || g.holding;
    in.lift_up = g.lift >= 0.999;
    in.lift_down = g.lift <= 0.001;
    in.beam_broken = g.inner_beam || g.outer_beam;
    // Navigation (the goto hand-over) at half the frame rate, ≥ 7.5 Hz: as the console runs it.
    if (nav && (r.frames + ++nav_ticks) % 2 == 0) {
      const Pose2 q = robot.truePose();
      nav->addScan(simulatedScan(sim.world(), q, &rng), laserPose(sim.world(), q));
      const plan::NavCommand cmd = nav->update(in.t, {q.x, q.y, q.th}, robot.v(), robot.w());
      nav_state = plan::navStateName(cmd.state);
      if (cmd.state == plan::NavState::kActive) {
        robot.setVelocity(cmd.v);
        robot.setRotVelocity(cmd.w);
      } else {
        robot.stop();
      }
    }
    in.nav_state = nav_state;
    const servo::MissionOutput out = mission.step(in);
    want_read = out.want_read;
    if (out.stop) robot.stop();
    if (out.drive && !nav) {
      robot.setVelocity(out.v);
      robot.setRotVelocity(out.w);
    }
    if (out.gripper != servo::GripperRequest::kNone) robot.gripperCommand(gripperCmd(out.gripper));
    if (out.start_goto) {
      nav.emplace(navigatorParamsFor(world), world.bounds);
      nav->setGoal(out.start_goto->goal, out.start_goto->goal_yaw_deg
                                             ? std::optional<double>(*out.start_goto->goal_yaw_deg * M_PI / 180)
                                             : std::nullopt);
    }
  }
  if (mission.active()) mission.abort(sim.time(), "trial time cap reached");
  r.final_state = mission.state();
  r.reason = mission.reason();
  r.time_to_align_s = mission.timeToAlign();
  r.reached = r.time_to_align_s >= 0;
  r.acted = r.final_state == servo::MissionState::kDone;
  r.sim_time_s = sim.time();
  for (const auto& e : mission.history())
    if (e.state == servo::MissionState::kAct) r.grasped = true;
  return r;
}

}  // namespace waymark::sim
