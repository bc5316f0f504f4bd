#include "console/localization.h"

#include <algorithm>

#include <cmath>
#include <cstdio>

#include "bus/topics.h"
#include "common/stats.h"

namespace waymark::console {

bool Localization::newSip(uint64_t count) {
  std::lock_guard<std::mutex> lk(mu_);
  const bool fresh = count != last_sip_count_;
  last_sip_count_ = count;
  return fresh;
}

void Localization::odometry(double stamp_s, const loc::Pose2D& odom, double v) {
  if (tap_) tap_(stamp_s, odom);
  std::lock_guard<std::mutex> lk(mu_);
  if (odom_stamp_ > 0 && stamp_s > odom_stamp_)
    odom_w_ = std::remainder(odom.yaw - odom_.yaw, 2 * M_PI) / (stamp_s - odom_stamp_);
  odom_ = odom;
  odom_stamp_ = stamp_s;
  filter_.addOdometry(stamp_s, odom_);
  if (filter_.odometryResets() != odometry_resets_logged_) {
    odometry_resets_logged_ = filter_.odometryResets();
    log(LogLine::kWarning,
        "robot: its odometry restarted (a new connection, or a reboot that starts it at the "
        "origin): the pose is kept and the odometry re-anchored");
  }
  const uint64_t stamp = bus::wallNs(stamp_s);
  bus_.publish(bus::kOdomTopic, stamp, bus::Odometry{odom_, v, odom_w_});
  if (filter_.initialised())
    bus_.publish(bus::kPoseTopic, stamp,
                 bus::FusedPose{filter_.pose(), odom_, filter_.covariance()});
}

void Localization::restartOdometry() {
  std::lock_guard<std::mutex> lk(mu_);
  last_sip_count_ = 0;
  odom_stamp_ = 0;  // no turn rate across the restart
  filter_.restartOdometry();
}

void Localization::measurement(double t, const loc::PoseEstimate& e) {
  if (!e.status) return;
  std::lock_guard<std::mutex> lk(mu_);
  if (t < exposed_after_) return;  // taken before the pose jumped
  loc::Pose2D odom_then;
  if (filter_.odometryAhead(t, odom_then))
    for (const survey::MapFlag& f : check_.frame(odom_then, e.single))
      log(LogLine::kWarning, "map check: " + f.text +
                                 "; it counts for little until the map is "
                                 "surveyed again (waymark-cli survey)");
  const loc::PoseEstimate used = check_.downWeighted(e);
  if (!filter_.addMeasurement(t, used.pose, used.covariance)) ++epoch_;  // the codes dispute it
  if (filter_.confident()) confirmed_t_ = std::max(confirmed_t_, t);
  measured_at_ = steadySeconds();
  seen_ids_ = used.used_ids;
  ++seq_;
  if (filter_.relocalizations() != relocalizations_logged_) {
    relocalizations_logged_ = filter_.relocalizations();
    // The frames that found the jump were compared with the views before it.
    check_.jumped(2 * filter_.params().relocalize_after + 10);
    ++epoch_;  // what was queued before was taken at the pose the codes refused
    trajectory_.clear();
    char jump[96];
    std::snprintf(jump, sizeof jump, "%.2f m and %.0f°", filter_.lastJumpM(),
                  filter_.lastJumpRad() * 180 / M_PI);
    log(LogLine::kWarning,
        std::string("pose: the codes agree on a pose the robot could not have driven to (it was "
                    "moved): relocalized from them, ") +
            jump + " from where odometry had it; the map waited meanwhile");
  }
}

void Localization::restart(double exposed_after) {
  std::lock_guard<std::mutex> lk(mu_);
  exposed_after_ = exposed_after;
  filter_ = loc::PoseFilter(filter_.params());
  check_.jumped();  // the odometry between views before and after a jump means nothing
  confirmed_t_ = -1e300;
  ++epoch_;
  relocalizations_logged_ = odometry_resets_logged_ = 0;
  odom_stamp_ = 0;
  trajectory_.clear();
  ++seq_;
}

void Localization::setScan(std::vector<cv::Point2d> pts) {
  std::lock_guard<std::mutex> lk(mu_);
  scan_world_ = std::move(pts);
  ++seq_;
}

void Localization::notePose(const loc::Pose2D& pose) {
  std::lock_guard<std::mutex> lk(mu_);
  if (trajectory_.empty() ||
      std::hypot(trajectory_.back().x - pose.x, trajectory_.back().y - pose.y) > 0.02)
    trajectory_.push_back({pose.x, pose.y});
  if (trajectory_.size() > 20000)
    trajectory_.erase(trajectory_.begin(), trajectory_.begin() + 5000);
}

void Localization::setTruth(const loc::Pose2D& pose) {
  std::lock_guard<std::mutex> lk(mu_);
  truth_ = pose;
}

std::optional<loc::Pose2D> Localization::truth() const {
  std::lock_guard<std::mutex> lk(mu_);
  return truth_;
}

loc::Pose2D Localization::pose(bool* valid) const {
  std::lock_guard<std::mutex> lk(mu_);
  if (valid) *valid = filter_.initialised();
  return filter_.initialised() ? filter_.pose() : odom_;
}

bool Localization::confident() const {
  std::lock_guard<std::mutex> lk(mu_);
  return filter_.confident();
}

double Localization::confirmedUntil() const {
  std::lock_guard<std::mutex> lk(mu_);
  return confirmed_t_;
}

uint64_t Localization::epoch() const {
  std::lock_guard<std::mutex> lk(mu_);
  return epoch_;
}

double Localization::sinceMeasurementS() const {
  std::lock_guard<std::mutex> lk(mu_);
  return steadySeconds() - measured_at_;
}

double Localization::turnRate() const {
  std::lock_guard<std::mutex> lk(mu_);
  return odom_w_;
}

int Localization::relocalizations() const {
  std::lock_guard<std::mutex> lk(mu_);
  return filter_.relocalizations();
}

int Localization::odometryResets() const {
  std::lock_guard<std::mutex> lk(mu_);
  return filter_.odometryResets();
}

loc::PoseFilterParams Localization::filterParams() const {
  std::lock_guard<std::mutex> lk(mu_);
  return filter_.params();
}

void Localization::setFilterParams(const loc::PoseFilterParams& p) {
  std::lock_guard<std::mutex> lk(mu_);
  filter_.setParams(p);
}

std::shared_ptr<const loc::LandmarkMap> Localization::landmarkMap() const {
  std::lock_guard<std::mutex> lk(map_mu_);
  return current_ ? current_ : std::make_shared<const loc::LandmarkMap>(landmarks_);
}

void Localization::freezeLandmarks() {
  std::lock_guard<std::mutex> lk(map_mu_);
  if (!current_) current_ = std::make_shared<const loc::LandmarkMap>(landmarks_);
}

void Localization::useLandmarks(const loc::LandmarkMap& m) {
  {
    std::lock_guard<std::mutex> lk(map_mu_);
    current_ = std::make_shared<const loc::LandmarkMap>(m);
  }
  std::lock_guard<std::mutex> lk(mu_);
  check_.reset();
  ++seq_;
}

bool Localization::odometryAt(double t, loc::Pose2D& out) const {
  std::lock_guard<std::mutex> lk(mu_);
  return filter_.odometryAhead(t, out);
}

void Localization::fill(map::MapScene& m) const {
  for (const auto& [id, l] : landmarkMap()->all()) m.landmarks.push_back(l);
  std::lock_guard<std::mutex> lk(mu_);
  m.seq = seq_;
  m.pose_valid = filter_.initialised();
  m.pose = m.pose_valid ? filter_.pose() : odom_;
  if (m.pose_valid) m.covariance = filter_.covariance();
  m.truth = truth_;
  m.trajectory = trajectory_;
  m.scan = scan_world_;
  m.seen_ids = seen_ids_;
  for (const auto& [id, f] : check_.flags()) m.flagged.push_back({id, f.text});
}

std::map<long, survey::MapFlag> Localization::mapFlags() const {
  std::lock_guard<std::mutex> lk(mu_);
  return check_.flags();
}

}  // namespace waymark::console
