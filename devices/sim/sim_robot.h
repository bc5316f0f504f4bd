// The simulated Pioneer: differential drive with acceleration limits, collisions against the
// world's walls and obstacles (stall and bumpers), odometry with seeded systematic and random
// drift, and a gripper with timed paddle and lift motion and break beams that see the object.
#pragma once

#include <cmath>
#include <random>

#include "sim/world.h"

namespace waymark::sim {

struct Pose2 {
  double x = 0, y = 0, th = 0;
};

/// The gripper's mouth in the robot frame: an object between x ∈ [near, far], |y| ≤ half width
/// breaks the beams and can be grasped.
constexpr double kMouthNear = 0.26, kMouthFar = 0.40, kMouthHalfWidth = 0.09;

struct GripperSim {
  double paddles = 1.0;  // 1 open … 0 closed
  double lift = 0.0;     // 0 down … 1 up
  double paddle_target = 1.0, lift_target = 0.0;
  bool holding = false;                         // an object is clamped between the paddles
  bool inner_beam = false, outer_beam = false;  // broken = something between the paddles
  static constexpr double kTravelS = 2.0;       // full paddle or lift travel

  // What the gripper's switches see (the SIP's GRIPSTATE, the switch byte, the mission's sense).
  bool open() const { return paddles >= 0.999; }
  bool closed() const { return paddles <= 0.001 || holding; }
  bool gripMoving() const { return std::abs(paddles - paddle_target) > 1e-3 && !holding; }
  bool liftUp() const { return lift >= 0.999; }
  bool liftDown() const { return lift <= 0.001; }
  bool liftMoving() const { return std::abs(lift - lift_target) > 1e-3; }
};

class SimRobot {
 public:
  explicit SimRobot(const World& world);

  /// Advances the simulation by dt seconds (any dt; internally sub-stepped at ≤ 10 ms).
  void step(double dt);

  // Commands in SI units (the ARCOS server converts from device units).
  void enable(bool on);
  void setVelocity(double v);     // keeps the rotational target
  void setRotVelocity(double w);  // rad/s; keeps the translational target
  void setWheels(double left, double right);
  void setHeading(double th);  // absolute, odometry frame
  void turnBy(double dth);
  void move(double distance);
  void stop();   // decelerate to zero
  void estop();  // maximum deceleration, motion ignored until stopped
  void resetOdometry();
  void setMaxVelocity(double v) { max_v_ = std::min(v, spec_.max_vel_mps); }
  void setMaxRotVelocity(double w) { max_w_ = std::min(w, spec_.max_rotvel_dps * M_PI / 180); }
  /// SETA (m/s²) and SETRA (rad/s²): positive sets the acceleration, negative the deceleration,
  /// each capped at the drive's top (the E-STOP deceleration).
  void setAccel(double a);
  void setRotAccel(double a);
  void gripperCommand(int cmd);
  void setTruePose(const Pose2& p);
  void reset();

  const Pose2& truePose() const { return pose_; }
  const Pose2& odometry() const { return odo_; }
  double v() const { return v_; }
  double accel() const { return accel_; }
  double decel() const { return decel_; }
  double rotAccel() const { return rot_accel_; }
  double rotDecel() const { return rot_decel_; }
  const World& world() const { return world_; }
  double w() const { return w_; }
  double leftWheel() const { return v_ - w_ * spec_.wheel_base_m / 2; }
  double rightWheel() const { return v_ + w_ * spec_.wheel_base_m / 2; }
  bool enabled() const { return enabled_; }
  bool estopActive() const { return estop_; }
  bool stallLeft() const { return stalled_; }
  bool stallRight() const { return stalled_; }
  uint8_t frontBumpers() const { return front_bump_; }
  uint8_t rearBumpers() const { return rear_bump_; }
  bool moving() const { return std::abs(v_) > 1e-4 || std::abs(w_) > 1e-4; }
  const GripperSim& gripper() const { return grip_; }
  const RobotSpec& spec() const { return spec_; }
  /// Where the gripped object is (world frame) when held; the world's object otherwise.
  bool objectPose(size_t target, cv::Point2d& where) const;
  int collisions() const { return collisions_; }

 private:
  enum class Mode { kVelRot, kWheels, kHeading, kMove };
  void substep(double dt);
  bool collides(const Pose2& p) const;
  void updateGripper(double dt);

  const World& world_;
  RobotSpec spec_;
  Pose2 pose_, odo_;
  double v_ = 0, w_ = 0;
  double v_target_ = 0, w_target_ = 0, heading_target_ = 0, move_left_ = 0;
  double max_v_, max_w_;
  double accel_, decel_, rot_accel_, rot_decel_;  // m/s², rad/s²: in force now
  Mode mode_ = Mode::kVelRot;
  bool enabled_ = false, estop_ = false, stalled_ = false;
  uint8_t front_bump_ = 0, rear_bump_ = 0;
  int collisions_ = 0;
  GripperSim grip_;
  int held_target_ = -1;
  std::mt19937_64 rng_;
  std::normal_distribution<double> noise_{0.0, 1.0};
};

/// Distance from point p to segment ab.
double segmentDistance(cv::Point2d p, cv::Point2d a, cv::Point2d b);
/// Distance from point p to the nearest wall or obstacle edge of the world.
double worldClearance(const World& w, cv::Point2d p);

}  // namespace waymark::sim
