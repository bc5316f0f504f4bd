#include "loc/pose_filter.h"

#include <cmath>

namespace waymark::loc {

const ParamGroup<PoseFilterParams>& poseFilterParamGroup() {
  using P = PoseFilterParams;
  static const ParamGroup<P> g{
      "fusion",
      "Odometry fusion",
      {paramField(&P::odo_trans_noise,
                  {"odo_trans_noise", "Translation noise", "share", 0.001, 0.5, 0.001,
                   "Odometry error after 1 m, m (grows with the root of distance). Typical 0.02."}),
       paramField(&P::odo_rot_noise, {"odo_rot_noise", "Rotation noise", "share", 0.001, 0.5, 0.001,
                                      "Heading error after turning 1 rad, rad. Typical 0.02."}),
       paramField(&P::odo_rot_per_m, {"odo_rot_per_m", "Rotation per metre", "rad/m", 0, 0.5, 0.001,
                                      "Heading error after 1 m travelled, rad. Typical 0.01."}),
       paramField(&P::gate_chi2, {"gate_chi2", "Gate", "chi2", 1, 1000, 1,
                                  "Measurements further than this are outliers. Typical 25."}),
       paramField(&P::history_s, {"history_s", "History", "s", 0.1, 30, 0.1,
                                  "Odometry kept for late measurements. Typical 2."}),
       paramField(&P::relocalize_after, {"relocalize_after", "Relocalize after", "codes", 1, 50, 1,
                                         "Agreeing outliers in a row that restart the filter from "
                                         "the codes (the robot was moved). Typical 3."}),
       paramField(
           &P::odo_jump_m,
           {"odo_jump_m", "Odometry jump", "m", 0.05, 10, 0.05,
            "An odometry step longer than this is a restart (reboot), not motion. Typical 0.5."}),
       paramField(&P::odo_jump_rad,
                  {"odo_jump_rad", "Odometry turn jump", "rad", 0.1, 3.2, 0.05,
                   "An odometry turn larger than this is a restart, not motion. Typical 1."}),
       paramField(&P::stamp_sigma_s,
                  {"stamp_sigma_s", "Stamp uncertainty", "s", 0, 1, 0.01,
                   "How far a frame's time may be off the odometry's (SIPs arrive late): a turning "
                   "robot's headings count for less, the gate widens with speed. Typical 0.05."})}};
  return g;
}

Pose2D compose(const Pose2D& a, const Pose2D& b) {
  const double c = std::cos(a.yaw), s = std::sin(a.yaw);
  return {a.x + c * b.x - s * b.y, a.y + s * b.x + c * b.y,
          std::remainder(a.yaw + b.yaw, 2 * M_PI)};
}

Pose2D between(const Pose2D& a, const Pose2D& b) {
  const double c = std::cos(a.yaw), s = std::sin(a.yaw);
  const double dx = b.x - a.x, dy = b.y - a.y;
  return {c * dx + s * dy, -s * dx + c * dy, std::remainder(b.yaw - a.yaw, 2 * M_PI)};
}

void PoseFilter::propagate(const Pose2D& d, cv::Matx33d& P, Pose2D& x) const {
  const double c = std::cos(x.yaw), s = std::sin(x.yaw);
  // Jacobians of x ⊕ d with respect to x and to d.
  const cv::Matx33d F(1, 0, -s * d.x - c * d.y, 0, 1, c * d.x - s * d.y, 0, 0, 1);
  const cv::Matx33d G(c, -s, 0, s, c, 0, 0, 0, 1);
  // Odometry error grows like a random walk: variance proportional to distance and angle.
  const double dist = std::hypot(d.x, d.y);
  const double vt = p_.odo_trans_noise * p_.odo_trans_noise * dist + 1e-10;
  const double vr = p_.odo_rot_noise * p_.odo_rot_noise * std::abs(d.yaw) +
                    p_.odo_rot_per_m * p_.odo_rot_per_m * dist + 1e-12;
  const cv::Matx33d Q(vt, 0, 0, 0, vt, 0, 0, 0, vr);
  P = F * P * F.t() + G * Q * G.t();
  x = compose(x, d);
}

bool PoseFilter::odometryAt(double t, Pose2D& out) const {
  if (odo_.empty() || t < odo_.front().first - 1e-9) return false;
  if (t >= odo_.back().first) {
    out = odo_.back().second;
    return true;
  }
  for (size_t i = 1; i < odo_.size(); ++i)
    if (odo_[i].first >= t) {
      const auto& [t0, a] = odo_[i - 1];
      const auto& [t1, b] = odo_[i];
      const double f = t1 > t0 ? (t - t0) / (t1 - t0) : 0;
      const Pose2D d = between(a, b);
      out = compose(a, {d.x * f, d.y * f, d.yaw * f});
      return true;
    }
  return false;
}

bool PoseFilter::odometryRates(double t, double& v, double& w) const {
  if (odo_.size() < 2) return false;
  size_t i = 1;
  while (i + 1 < odo_.size() && odo_[i].first < t) ++i;
  const auto& [t0, a] = odo_[i - 1];
  const auto& [t1, b] = odo_[i];
  if (t1 <= t0) return false;
  const Pose2D d = between(a, b);
  v = std::hypot(d.x, d.y) / (t1 - t0);
  w = d.yaw / (t1 - t0);
  return true;
}

bool PoseFilter::odometryAhead(double t, Pose2D& out, double max_ahead_s) const {
  if (odo_.empty() || t < odo_.back().first) return odometryAt(t, out);
  const double ahead = t - odo_.back().first;
  if (ahead > max_ahead_s) return false;
  if (odo_.size() < 2) {
    out = odo_.back().second;
    return true;
  }
  const auto& [t0, a] = odo_[odo_.size() - 2];
  const auto& [t1, b] = odo_.back();
  const double f = t1 > t0 ? ahead / (t1 - t0) : 0;
  const Pose2D d = between(a, b);
  out = compose(b, {d.x * f, d.y * f, d.yaw * f});
  return true;
}

void PoseFilter::addOdometry(double t, const Pose2D& o) {
  if (!odo_.empty()) {
    if (t <= odo_.back().first) return;  // out of order: ignored
    const Pose2D d = between(odo_.back().second, o);
    const double dt = t - odo_.back().first;
    if (std::hypot(d.x, d.y) > p_.odo_jump_m + 3.0 * dt ||
        std::abs(d.yaw) > p_.odo_jump_rad + 6.0 * dt) {
      // The odometry restarted (a reboot resets it to the origin): no robot moves like that.
      restartOdometry();
    } else if (initialised_) {
      propagate(d, P_, x_);
    }
  }
  odo_.push_back({t, o});
  t_ = t;
  while (odo_.size() > 2 && odo_.front().first < t - p_.history_s) odo_.pop_front();
}

void PoseFilter::restartOdometry() {
  // The pose keeps; the history, in the old odometry frame, goes.
  if (odo_.empty()) return;
  ++odometry_resets_;
  odo_.clear();
  streak_ = 0;
}

bool PoseFilter::addMeasurement(double t, const Pose2D& z, const cv::Matx33d& R) {
  // Carry the measurement from its exposure time to the filter's time with the odometry between.
  Pose2D zk = z;
  cv::Matx33d Rk = R, skew = cv::Matx33d::zeros();
  Pose2D om, ok;
  if (!odo_.empty()) {
    // A frame newer than the last SIP is carried back by the odometry extrapolated to it (up
    // to odometryAhead's limit; past it, from the last SIP).
    if (!odometryAhead(t, om) && !odometryAt(t, om)) return false;  // older than the history
    ok = odo_.back().second;
    propagate(between(om, ok), Rk, zk);
    // The frame's time against the odometry's: a turn's heading counts for less; the distance
    // driven in that time only widens the gate (the update keeps the codes' full weight in
    // translation, where they are what makes the pose accurate).
    double v = 0, w = 0;
    if (odometryRates(t, v, w)) {
      const double s2 = p_.stamp_sigma_s * p_.stamp_sigma_s;
      Rk(2, 2) += w * w * s2;
      skew(0, 0) = skew(1, 1) = v * v * s2;
    }
  }
  if (!initialised_) {
    x_ = zk;
    P_ = Rk;
    initialised_ = true;
    if (odo_.empty()) t_ = t;
    return true;
  }
  cv::Vec3d y(zk.x - x_.x, zk.y - x_.y, std::remainder(zk.yaw - x_.yaw, 2 * M_PI));
  const cv::Matx33d S = P_ + Rk;
  const cv::Matx33d Si = S.inv();
  const double d2 = (y.t() * (S + skew).inv() * y)(0);
  if (d2 > p_.gate_chi2) {
    // An outlier, or the robot is elsewhere. Outliers disagree with one another; a robot that
    // was moved gives codes that agree with one another and not with the filter.
    bool agrees = false;
    if (streak_ > 0) {
      Pose2D prev = rejected_;
      cv::Matx33d Rp = rejected_cov_;
      propagate(between(rejected_odo_, ok), Rp, prev);
      const cv::Vec3d e(zk.x - prev.x, zk.y - prev.y, std::remainder(zk.yaw - prev.yaw, 2 * M_PI));
      agrees = (e.t() * (Rp + Rk + skew).inv() * e)(0) <= p_.gate_chi2;
    }
    streak_ = agrees ? streak_ + 1 : 1;
    rejected_ = zk;
    rejected_cov_ = Rk;
    rejected_odo_ = ok;
    if (streak_ < p_.relocalize_after) return false;
    jump_m_ = std::hypot(zk.x - x_.x, zk.y - x_.y);
    jump_rad_ = std::abs(std::remainder(zk.yaw - x_.yaw, 2 * M_PI));
    x_ = zk;  // relocalized from the codes
    P_ = Rk;
    streak_ = 0;
    ++relocalizations_;
    return true;
  }
  streak_ = 0;
  const cv::Matx33d K = P_ * Si;
  const cv::Vec3d dx = K * y;
  x_.x += dx[0];
  x_.y += dx[1];
  x_.yaw = std::remainder(x_.yaw + dx[2], 2 * M_PI);
  P_ = (cv::Matx33d::eye() - K) * P_;
  return true;
}

Pose2D PoseFilter::predictAt(double t) const {
  if (odo_.size() < 2 || t <= t_) return x_;
  const auto& [t0, a] = odo_[odo_.size() - 2];
  const auto& [t1, b] = odo_.back();
  if (t1 <= t0) return x_;
  const Pose2D d = between(a, b);
  const double f = (t - t1) / (t1 - t0);
  return compose(x_, {d.x * f, d.y * f, d.yaw * f});
}

}  // namespace waymark::loc
