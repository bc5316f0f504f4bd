// Fusion of odometry and code poses over time: an extended Kalman filter on (x, y, yaw).
// Odometry predicts; each code pose is applied at its exposure time and carried forward to the
// filter's time with the odometry travelled since (latency at 2.5 m/s would otherwise cost
// centimetres); dead reckoning when no code is seen; covariance out.
#pragma once

#include <deque>

#include <opencv2/core.hpp>

#include "common/params.h"
#include "loc/pose_from_codes.h"

namespace waymark::loc {

struct PoseFilterParams {
  /// Odometry noise as a random walk: the standard deviation after 1 m travelled, m (it grows
  /// with the square root of the distance). Typical 0.02.
  double odo_trans_noise = 0.02;
  /// Heading standard deviation after turning 1 rad, rad. Typical 0.02.
  double odo_rot_noise = 0.02;
  /// Heading standard deviation after 1 m travelled, rad. Typical 0.01.
  double odo_rot_per_m = 0.01;
  /// Measurements whose Mahalanobis distance² exceeds this are rejected (once initialised).
  double gate_chi2 = 25;
  /// Odometry history kept for carrying late measurements forward, s. Typical 2.
  double history_s = 2.0;
  /// This many gated-out measurements in a row that agree with one another mean the robot is not
  /// where the filter thinks (picked up and moved, or odometry that slipped): the filter restarts
  /// from the codes. Typical 3.
  int relocalize_after = 3;
  /// An odometry step longer than this (plus 3 m/s over the time since the last reading), or a
  /// turn over odo_jump_rad (plus 6 rad/s), is the odometry restarting (a robot reboot), not
  /// motion: the pose keeps and the odometry frame re-anchors. Typical 0.5 m, 1 rad.
  double odo_jump_m = 0.5;
  double odo_jump_rad = 1.0;
  /// How far a frame's time may be off the odometry's, s: SIPs are stamped when they arrive,
  /// late by the serial line and a busy machine's scheduling. The turn in that time is added to a
  /// measurement's heading variance, and the distance driven in it widens the gate. Typical 0.05.
  double stamp_sigma_s = 0.05;
};

const ParamGroup<PoseFilterParams>& poseFilterParamGroup();

class PoseFilter {
 public:
  explicit PoseFilter(PoseFilterParams p = {}) : p_(p) {}
  /// New tunables, from the next odometry or measurement on; the state is kept.
  void setParams(const PoseFilterParams& p) { p_ = p; }
  const PoseFilterParams& params() const { return p_; }

  /// An odometry reading (the robot's own pose in its odometry frame) at time t (s).
  void addOdometry(double t, const Pose2D& odom);
  /// The odometry's source restarted (a new connection to the robot, which counts from its own
  /// origin again): the pose keeps, and the next reading re-anchors the odometry frame. Counted
  /// as an odometry reset when there was odometry before.
  void restartOdometry();
  /// A pose from codes for an exposure at time t, with its covariance. Returns false when it was
  /// gated out (an outlier) or is older than the odometry history.
  bool addMeasurement(double t, const Pose2D& z, const cv::Matx33d& cov);

  bool initialised() const { return initialised_; }
  /// Initialised, and the last measurement agreed with the pose (map updates wait otherwise).
  bool confident() const { return initialised_ && streak_ == 0; }
  /// How often the filter restarted from the codes, and how often the odometry restarted.
  int relocalizations() const { return relocalizations_; }
  /// How far the last relocalization moved the pose: metres, and radians of heading.
  double lastJumpM() const { return jump_m_; }
  double lastJumpRad() const { return jump_rad_; }
  int odometryResets() const { return odometry_resets_; }
  double time() const { return t_; }
  Pose2D pose() const { return x_; }
  const cv::Matx33d& covariance() const { return P_; }
  /// The pose extrapolated to time t ≥ time() with the last odometry velocity.
  Pose2D predictAt(double t) const;
  /// The odometry at time t: interpolated in the history kept, or, up to `max_ahead_s` past the
  /// last reading (a camera frame comes between the robot's 10 Hz readings), extrapolated at the
  /// last reading's velocity; false outside that.
  bool odometryAhead(double t, Pose2D& out, double max_ahead_s = 0.25) const;

 private:
  /// The same, without extrapolation: past the last reading, the last reading.
  bool odometryAt(double t, Pose2D& out) const;
  /// The odometry's speed (m/s) and turn rate (rad/s) at time t: over the two readings around
  /// t, or the last two; false with fewer than two.
  bool odometryRates(double t, double& v, double& w) const;
  void propagate(const Pose2D& delta, cv::Matx33d& P, Pose2D& x) const;

  PoseFilterParams p_;
  bool initialised_ = false;
  double t_ = 0;
  Pose2D x_;
  cv::Matx33d P_ = cv::Matx33d::eye();
  std::deque<std::pair<double, Pose2D>> odo_;  // time-stamped odometry history
  // The run of rejected measurements: the last one (carried to the filter's time) and the
  // odometry it was carried to.
  int streak_ = 0;
  Pose2D rejected_, rejected_odo_;
  cv::Matx33d rejected_cov_ = cv::Matx33d::eye();
  int relocalizations_ = 0, odometry_resets_ = 0;
  double jump_m_ = 0, jump_rad_ = 0;
};

/// a ⊕ b: the pose b expressed in a's frame, composed.
Pose2D compose(const Pose2D& a, const Pose2D& b);
/// a⁻¹ ⊕ b: the motion from a to b, in a's frame.
Pose2D between(const Pose2D& a, const Pose2D& b);

}  // namespace waymark::loc
