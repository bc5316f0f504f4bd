// The localization service: the landmark map, the pose filter that fuses the ceiling codes' poses
// with the odometry, the track, the laser's returns in the world frame and the simulator's truth,
// behind one lock of its own. The fused pose and the odometry go out on the bus.
#pragma once

#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "bus/bus.h"
#include "console/robot_link.h"
#include "loc/landmark.h"
#include "loc/pose_filter.h"
#include "loc/pose_from_codes.h"
#include "map/map_scene.h"
#include "survey/map_check.h"

namespace waymark::console {

class Localization {
 public:
  explicit Localization(bus::Bus& bus) : bus_(bus) {}
  void setLog(std::function<void(LogLine::Level, const std::string&)> log) {
    log_ = std::move(log);
  }

  /// Filled before the cameras start; afterwards the map changes only through useLandmarks().
  loc::LandmarkMap& landmarks() { return landmarks_; }
  /// The landmark map localization runs on now (the cameras take it each frame).
  std::shared_ptr<const loc::LandmarkMap> landmarkMap() const;
  /// The cameras start: landmarks() as filled is the map from now on (once; later calls keep it).
  void freezeLandmarks();
  /// Localization runs on this map from now on (a survey's): the map check starts again.
  void useLandmarks(const loc::LandmarkMap& m);
  /// The odometry at time t, from the filter's history (about 2 s), extrapolated a little past the
  /// last reading; false outside it.
  bool odometryAt(double t, loc::Pose2D& out) const;
  /// A calibrated ceiling camera: the map waits for a pose fixed by a code.
  void setHasCeilingCamera(bool on) { has_ceiling_camera_ = on; }
  bool hasCeilingCamera() const { return has_ceiling_camera_; }

  /// True once per new SIP (`count` is the client's SIP counter).
  bool newSip(uint64_t count);
  /// Odometry (the robot's, or a recording's) at stamp_s; on the bus with the fused pose.
  void odometry(double stamp_s, const loc::Pose2D& odom, double v_mps);
  /// Called with every odometry reading, outside the lock (the survey takes them). Set before
  /// the robot's link starts.
  void setOdometryTap(std::function<void(double stamp_s, const loc::Pose2D&)> tap) {
    tap_ = std::move(tap);
  }
  /// A new connection: the SIPs count from one again, the odometry from the robot's origin.
  void restartOdometry();
  /// The pose a frame's codes gave, at its capture time. The map check sees it first: a code it
  /// flags is logged once and down-weighted from then on.
  void measurement(double t, const loc::PoseEstimate& e);
  /// What the map check has flagged, by code.
  std::map<long, survey::MapFlag> mapFlags() const;
  /// The pose jumped (the robot was placed, a replay seeked): start again from the next code
  /// exposed at `exposed_after` (steady s) or later; frames taken before still show the old place.
  void restart(double exposed_after = -1e300);
  void setScan(std::vector<cv::Point2d> world_points);
  /// The track: a point when the robot moved 2 cm.
  void notePose(const loc::Pose2D& pose);
  void setTruth(const loc::Pose2D& pose);
  std::optional<loc::Pose2D> truth() const;

  /// The fused pose; dead reckoning in the odometry frame until a code is seen.
  loc::Pose2D pose(bool* valid = nullptr) const;
  bool confident() const;
  /// The capture time of the newest code measurement the pose agreed with (scans taken before it
  /// were taken at a pose the codes confirm); -inf before one.
  double confirmedUntil() const;
  /// How long ago (s, now) the last code frame's pose came in: a camera still sending them, if
  /// late, is not out of the codes' sight.
  double sinceMeasurementS() const;
  /// Bumped whenever the codes dispute the pose (a measurement refused) and when the filter
  /// starts again: a scan queued at an older epoch was taken at a pose now in doubt.
  uint64_t epoch() const;
  double turnRate() const;  // from successive odometry headings, rad/s
  int relocalizations() const;
  int odometryResets() const;
  loc::PoseFilterParams filterParams() const;
  void setFilterParams(const loc::PoseFilterParams& p);
  /// Pose, covariance, truth, track, scan, codes used, landmarks and the change counter.
  void fill(map::MapScene& m) const;

 private:
  void log(LogLine::Level l, const std::string& s) const {
    if (log_) log_(l, s);
  }
  bus::Bus& bus_;
  std::function<void(LogLine::Level, const std::string&)> log_;
  std::function<void(double, const loc::Pose2D&)> tap_;
  loc::LandmarkMap landmarks_;
  mutable std::mutex map_mu_;
  std::shared_ptr<const loc::LandmarkMap> current_;  // landmarks_ once the cameras run
  std::atomic<bool> has_ceiling_camera_{false};
  mutable std::mutex mu_;
  loc::PoseFilter filter_;
  survey::MapCheck check_;
  loc::Pose2D odom_;  // latest odometry (the pose until a code is seen)
  double odom_stamp_ = 0, odom_w_ = 0;
  double confirmed_t_ = -1e300;
  double exposed_after_ = -1e300;  // measurements exposed before the last restart's jump: dropped
  double measured_at_ = -1e300;    // steadySeconds() of the last pose from the codes
  uint64_t epoch_ = 0;
  uint64_t last_sip_count_ = 0;
  int relocalizations_logged_ = 0, odometry_resets_logged_ = 0;
  std::vector<long> seen_ids_;
  std::vector<cv::Point2d> trajectory_, scan_world_;
  std::optional<loc::Pose2D> truth_;
  uint64_t seq_ = 0;
};

}  // namespace waymark::console
