#include "sim/wall_trial.h"

#include <cmath>
#include <random>

#include "arcos/robot_client.h"
#include "common/stats.h"
#include "decoders/qr_writer.h"
#include "plan/navigator.h"
#include "servo/mission_driver.h"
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
double borderSide(const WallTarget& t, int dim) {
  return t.size_m * (dim + 8.0) / dim + 2 * t.border_m;
}

int symbolDim(const std::string& payload) {
  qr::BitMatrix m;
  return dev::writeQrLargestModules(payload, m) ? m.dim() : 21;
}

/// The mission's commands to the simulated robot, and its goto to a navigator on the simulator's
/// pose and laser.
class SimActuators : public servo::MissionActuators {
 public:
  SimActuators(SimRobot& robot, const World& world, std::optional<plan::Navigator>& nav)
      : robot_(robot), world_(world), nav_(nav) {}
  void stop() override { robot_.stop(); }
  void drive(double v, double w) override {
    robot_.setVelocity(v);
    robot_.setRotVelocity(w);
  }
  void gripper(servo::GripperRequest r) override {
    robot_.gripperCommand(dev::arcos::gripperCommandFor(r));
  }
  void startGoto(cv::Point2d goal, std::optional<double> yaw) override {
    nav_.emplace(navigatorParamsFor(world_), world_.bounds);
    nav_->setGoal(goal, yaw);
  }

 private:
  SimRobot& robot_;
  const World& world_;
  std::optional<plan::Navigator>& nav_;
};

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

servo::MissionParams wallMissionParams(const World& world, size_t target,
                                       servo::ControllerKind controller) {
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

namespace {

/// A text read at READ, scored: identified or a data error, and the raw module errors (the
/// sampled grid before Reed–Solomon against the symbol printed).
void scoreRead(const servo::CodeRead& read, const std::string& payload, const qr::BitMatrix& truth,
               WallTrialResult& r) {
  if (*read.text == payload)
    r.identified = true;
  else
    r.data_error = true;
  const vision::CodeTrace& ct = *read.trace.decodedCode(0);
  const qr::BitMatrix bits = ct.decode.mirrored ? ct.sampling.bits.transposed() : ct.sampling.bits;
  if (bits.dim() != truth.dim()) return;
  for (int y = 0; y < truth.dim(); ++y)
    for (int x = 0; x < truth.dim(); ++x) r.raw_module_errors += bits.get(x, y) != truth.get(x, y);
  r.raw_modules += static_cast<long>(truth.dim()) * truth.dim();
}

/// What the mission senses of the simulated robot: its speeds and its gripper's switches.
servo::RobotSense senseOf(const SimRobot& robot) {
  servo::RobotSense sense;
  sense.v = robot.v();
  sense.w = robot.w();
  const GripperSim& g = robot.gripper();
  sense.paddles_open = g.open();
  sense.paddles_closed = g.closed();
  sense.lift_up = g.liftUp();
  sense.lift_down = g.liftDown();
  sense.beam_broken = g.inner_beam || g.outer_beam;
  return sense;
}

}  // namespace

WallTrialResult runWallTrial(const World& base, const WallTrialSpec& spec,
                             const servo::MissionParams& mp, const marker::MarkerParams& mk,
                             const vision::QrPipelineParams& qr, const WallTrialObserver& observe) {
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

  // The symbol printed, for the raw module errors; a payload no QR symbol holds is no trial.
  qr::BitMatrix truth;
  if (Status st = dev::writeQrLargestModules(tgt.payload, truth); !st) {
    r.reason = "the target's payload: " + st.text();
    return r;
  }
  // The operator's mission driver, the console's own.
  servo::MissionDriver driver(mp);
  driver.start(0);
  std::optional<plan::Navigator> nav;
  SimActuators act(robot, sim.world(), nav);
  std::mt19937_64 rng(spec.seed);
  const double dt = 1.0 / spec.frame_hz;
  int nav_ticks = 0;
  plan::NavState nav_state = plan::NavState::kIdle;
  for (double t = 0; t < spec.max_time_s && driver.active(); t += dt) {
    sim.step(dt);
    SimFrame f;
    marker::MarkerResult m;
    servo::CodeRead read;
    const bool looking = driver.looking();
    if (looking) {
      f = sim.renderFront();
      ++r.frames;
      const double t0 = steadySeconds();
      m = marker::findPinkBorder(f.image, mk);
      const double marker_ms = (steadySeconds() - t0) * 1000;
      r.marker_ms_total += marker_ms;
      read = servo::MissionDriver::readCode(driver.wantsRead(), f.image, m, qr);
      if (read.attempted) {
        r.read_ms_total += marker_ms + read.ms;
        ++r.read_images;
      }
      if (read.text) scoreRead(read, tgt.payload, truth, r);
    }
    servo::RobotSense sense = senseOf(robot);
    // Navigation (the goto hand-over) at half the frame rate, ≥ 7.5 Hz: as the console runs it.
    if (nav && (r.frames + ++nav_ticks) % 2 == 0) {
      const Pose2 q = robot.truePose();
      nav->addScan(simulatedScan(sim.world(), q, &rng), laserPose(sim.world(), q));
      const plan::NavCommand cmd = nav->update(sim.time(), {q.x, q.y, q.th}, robot.v(), robot.w());
      nav_state = cmd.state;
      if (cmd.state == plan::NavState::kActive) {
        robot.setVelocity(cmd.v);
        robot.setRotVelocity(cmd.w);
      } else {
        robot.stop();
      }
    }
    sense.nav = nav_state;
    const servo::MissionOutput out = driver.step(sim.time(), looking ? &m : nullptr, read, sense);
    servo::MissionDriver::dispatch(out, act);
    if (observe) observe(sim, looking ? &f : nullptr, out, driver.mission());
  }
  if (driver.active()) driver.abort(sim.time(), "trial time cap reached");
  const servo::Mission& mission = driver.mission();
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
