#include "sim/sim_robot.h"

#include <algorithm>
#include <cmath>

namespace waymark::sim {
namespace {

double approach(double cur, double target, double step) {
  return cur + std::clamp(target - cur, -step, step);
}

double wrapAngle(double a) {
  return std::remainder(a, 2 * M_PI);
}

// One step of a speed towards its target: `accel` while speeding up in the same direction,
// `decel` while slowing down or reversing (ARCOS applies TransAccel and TransDecel so).
double ramp(double cur, double target, double accel, double decel, double dt) {
  const bool speeding_up = std::abs(target) > std::abs(cur) && target * cur >= 0;
  return approach(cur, target, (speeding_up ? accel : decel) * dt);
}

}  // namespace

double worldClearance(const World& w, cv::Point2d p) {
  double best = 1e9;
  for (const auto* list : {&w.walls, &w.obstacles})
    for (const auto& poly : *list) {
      const size_t n = poly.points.size();
      for (size_t i = 0; i + 1 < n + (poly.closed ? 1 : 0); ++i)
        best = std::min(best, segmentDistance(p, poly.points[i], poly.points[(i + 1) % n]));
    }
  return best;
}

double segmentDistance(cv::Point2d p, cv::Point2d a, cv::Point2d b) {
  const cv::Point2d ab = b - a;
  const double len2 = ab.dot(ab);
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return cv::norm(p - (a + ab * t));
}

SimRobot::SimRobot(const World& world) : world_(world), spec_(world.robot), rng_(world.robot.seed) {
  reset();
}

void SimRobot::reset() {
  pose_ = {spec_.x, spec_.y, spec_.yaw_deg * M_PI / 180};
  odo_ = {};
  v_ = w_ = v_target_ = w_target_ = 0;
  max_v_ = spec_.max_vel_mps;
  max_w_ = spec_.max_rotvel_dps * M_PI / 180;
  accel_ = spec_.accel_mps2;
  decel_ = spec_.decel_mps2;
  rot_accel_ = spec_.rot_accel_dps2 * M_PI / 180;
  rot_decel_ = spec_.rot_decel_dps2 * M_PI / 180;
  mode_ = Mode::kVelRot;
  enabled_ = estop_ = stalled_ = false;
  front_bump_ = rear_bump_ = 0;
  grip_ = {};
  held_target_ = -1;
}

void SimRobot::enable(bool on) {
  enabled_ = on;
  if (!on) v_target_ = w_target_ = 0;
}
void SimRobot::setVelocity(double v) {
  if (estop_) return;
  if (mode_ != Mode::kVelRot && mode_ != Mode::kHeading) w_target_ = 0;
  if (mode_ != Mode::kHeading) mode_ = Mode::kVelRot;
  v_target_ = std::clamp(v, -max_v_, max_v_);
}
void SimRobot::setRotVelocity(double w) {
  if (estop_) return;
  if (mode_ != Mode::kVelRot) v_target_ = mode_ == Mode::kHeading ? v_target_ : 0;
  mode_ = Mode::kVelRot;
  w_target_ = std::clamp(w, -max_w_, max_w_);
}
void SimRobot::setWheels(double l, double r) {
  if (estop_) return;
  mode_ = Mode::kWheels;
  v_target_ = std::clamp((l + r) / 2, -max_v_, max_v_);
  w_target_ = std::clamp((r - l) / spec_.wheel_base_m, -max_w_, max_w_);
}
void SimRobot::setHeading(double th) {
  if (estop_) return;
  mode_ = Mode::kHeading;
  heading_target_ = th;
}
void SimRobot::turnBy(double d) {
  setHeading(odo_.th + d);
}
void SimRobot::move(double d) {
  if (estop_) return;
  mode_ = Mode::kMove;
  move_left_ = d;
}
void SimRobot::stop() {
  mode_ = Mode::kVelRot;
  v_target_ = w_target_ = 0;
}
void SimRobot::estop() {
  stop();
  estop_ = true;
}
void SimRobot::resetOdometry() {
  odo_ = {};
}
void SimRobot::setAccel(double a) {
  // SETA: + sets the acceleration, − the deceleration, each at most the drive's top.
  const double top = spec_.estop_decel_mps2;
  if (a > 0)
    accel_ = std::min(a, top);
  else if (a < 0)
    decel_ = std::min(-a, top);
}
void SimRobot::setRotAccel(double a) {
  const double top = spec_.estop_rot_decel_dps2 * M_PI / 180;
  if (a > 0)
    rot_accel_ = std::min(a, top);
  else if (a < 0)
    rot_decel_ = std::min(-a, top);
}
void SimRobot::setTruePose(const Pose2& p) {
  pose_ = p;
  v_ = w_ = 0;
  stop();
}

void SimRobot::gripperCommand(int cmd) {
  switch (cmd) {
    case 1:
      grip_.paddle_target = 1;
      break;  // open
    case 2:
      grip_.paddle_target = 0;
      break;  // close
    case 3:
      grip_.paddle_target = grip_.paddles;
      break;  // stop
    case 4:
      grip_.lift_target = 1;
      break;  // lift up
    case 5:
      grip_.lift_target = 0;
      break;  // lift down
    case 6:
      grip_.lift_target = grip_.lift;
      break;  // lift stop
    case 7:
      grip_.paddle_target = 0;
      grip_.lift_target = 1;
      break;  // store
    case 8:
      grip_.paddle_target = 1;
      grip_.lift_target = 0;
      break;  // deploy
    case 15:
      grip_.paddle_target = grip_.paddles;
      grip_.lift_target = grip_.lift;
      break;
    default:
      break;
  }
}

bool SimRobot::collides(const Pose2& p) const {
  return worldClearance(world_, {p.x, p.y}) < spec_.radius_m;
}

bool SimRobot::objectPose(size_t t, cv::Point2d& where) const {
  if (t >= world_.targets.size()) return false;
  if (held_target_ == static_cast<int>(t)) {
    const double d = (kMouthNear + kMouthFar) / 2;
    where = {pose_.x + d * std::cos(pose_.th), pose_.y + d * std::sin(pose_.th)};
    return true;
  }
  const WallTarget& wt = world_.targets[t];
  const double yaw = wt.yaw_deg * M_PI / 180;
  where = {wt.x + wt.object_offset_m * std::cos(yaw), wt.y + wt.object_offset_m * std::sin(yaw)};
  return true;
}

void SimRobot::updateGripper(double dt) {
  const double rate = dt / GripperSim::kTravelS;
  // Break beams: an object centre inside the mouth (robot frame).
  grip_.inner_beam = grip_.outer_beam = false;
  int inside = -1;
  for (size_t t = 0; t < world_.targets.size(); ++t) {
    cv::Point2d o;
    objectPose(t, o);
    const double dx = o.x - pose_.x, dy = o.y - pose_.y;
    const double fx = dx * std::cos(pose_.th) + dy * std::sin(pose_.th);
    const double fy = -dx * std::sin(pose_.th) + dy * std::cos(pose_.th);
    if (fx >= kMouthNear && fx <= kMouthFar && std::abs(fy) <= kMouthHalfWidth &&
        grip_.lift < 0.1) {
      inside = static_cast<int>(t);
      grip_.outer_beam = true;
      grip_.inner_beam = fx < (kMouthNear + kMouthFar) / 2 + 0.02;
    }
  }
  if (held_target_ >= 0) grip_.inner_beam = grip_.outer_beam = true;
  // Paddles stop on the object: closed position = object width / mouth width.
  double stop_at = 0;
  if (inside >= 0 || held_target_ >= 0) {
    const int t = held_target_ >= 0 ? held_target_ : inside;
    stop_at = std::clamp(world_.targets[t].object_width_m / (2 * kMouthHalfWidth), 0.0, 1.0);
  }
  const double lo = grip_.paddle_target < grip_.paddles ? std::max(grip_.paddle_target, stop_at)
                                                        : grip_.paddle_target;
  grip_.paddles = approach(grip_.paddles, lo, rate);
  grip_.holding = (inside >= 0 || held_target_ >= 0) && grip_.paddles <= stop_at + 1e-6 &&
                  grip_.paddle_target < stop_at;
  if (grip_.holding && held_target_ < 0 && inside >= 0) held_target_ = inside;
  if (!grip_.holding && grip_.paddles > stop_at + 0.05) held_target_ = -1;
  grip_.lift = approach(grip_.lift, grip_.lift_target, rate);
}

void SimRobot::substep(double dt) {
  const double a = decel_, al = rot_decel_;  // position modes plan their stop on the decel
  double vt = v_target_, wt = w_target_;
  if (mode_ == Mode::kHeading) {
    const double err = wrapAngle(heading_target_ - odo_.th);
    // Decelerate in time: |w| ≤ sqrt(2·α·|err|).
    wt = std::copysign(std::min(max_w_, std::sqrt(2 * al * std::abs(err))), err);
    if (std::abs(err) < 0.002) wt = 0;
  } else if (mode_ == Mode::kMove) {
    vt = std::copysign(std::min(max_v_, std::sqrt(2 * a * std::abs(move_left_))), move_left_);
    if (std::abs(move_left_) < 0.001) vt = 0;
    wt = 0;
  }
  if (!enabled_ || estop_) vt = wt = 0;
  if (estop_) {
    // E-STOP: the drive's top deceleration (the config packet's TransAccTop/RotAccTop).
    const double top = spec_.estop_decel_mps2, rot_top = spec_.estop_rot_decel_dps2 * M_PI / 180;
    v_ = approach(v_, 0, top * dt);
    w_ = approach(w_, 0, rot_top * dt);
    if (std::abs(v_) < 1e-6 && std::abs(w_) < 1e-6) estop_ = false;
  } else {
    v_ = ramp(v_, vt, accel_, decel_, dt);
    w_ = ramp(w_, wt, rot_accel_, rot_decel_, dt);
  }

  Pose2 next = pose_;
  next.th = wrapAngle(pose_.th + w_ * dt);
  const double mid = pose_.th + w_ * dt / 2;
  next.x += v_ * dt * std::cos(mid);
  next.y += v_ * dt * std::sin(mid);
  if (collides(next) && !collides(pose_)) {
    if (!stalled_) ++collisions_;
    stalled_ = true;
    if (v_ > 0)
      front_bump_ = 0x1F;
    else if (v_ < 0)
      rear_bump_ = 0x1F;
    v_ = 0;
    next = pose_;
    next.th = wrapAngle(pose_.th + w_ * dt);  // turning in place stays possible
    if (collides(next)) {
      w_ = 0;
      next = pose_;
    }
  } else {
    stalled_ = false;
    front_bump_ = rear_bump_ = 0;
  }
  // Odometry: wheel travel with a systematic scale error and random slip.
  const double ds = std::hypot(next.x - pose_.x, next.y - pose_.y) * (v_ < 0 ? -1 : 1);
  const double dth = wrapAngle(next.th - pose_.th);
  const double ds_o =
      ds * (1 + spec_.odo_scale_error) + noise_(rng_) * spec_.odo_noise * std::abs(ds);
  const double dth_o =
      dth * (1 + spec_.odo_scale_error) + noise_(rng_) * spec_.odo_noise * std::abs(dth);
  const double omid = odo_.th + dth_o / 2;
  odo_.x += ds_o * std::cos(omid);
  odo_.y += ds_o * std::sin(omid);
  odo_.th += dth_o;
  if (mode_ == Mode::kMove) move_left_ -= ds_o;
  pose_ = next;
  updateGripper(dt);
}

void SimRobot::step(double dt) {
  while (dt > 1e-12) {
    const double h = std::min(dt, 0.01);
    substep(h);
    dt -= h;
  }
}

}  // namespace waymark::sim
