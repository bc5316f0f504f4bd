// The map check, always on during localization: does each code sit where the landmark map puts
// it? One view of one code cannot say (the pose it gives fits it exactly), but two codes can: the
// pose the robot had under code P, carried by the odometry to the moment it sees code Q, against
// the pose Q gives. A disagreement between a pair is either code's fault; a code that disagrees,
// the same way, with at least two of its neighbours, and with more of them than it agrees with,
// is the one that moved. Turned codes are found the same way on the heading. A payload whose
// position disagrees with the map is flagged at once.
#pragma once

#include <deque>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "loc/landmark.h"
#include "loc/pose_from_codes.h"

namespace waymark::survey {

struct MapCheckParams {
  /// A pair disagrees beyond this many σ of what its comparison can tell, and by at least
  /// min_offset_m (min_yaw_deg on the heading).
  double sigmas = 3.0;
  double min_offset_m = 0.03;
  double min_yaw_deg = 3.0;
  /// One code's pose from one view, m and degrees (per axis): its heading's error also moves the
  /// position by the distance to the code.
  double view_sigma_m = 0.003;
  double view_sigma_deg = 0.5;
  /// The odometry between the two views: drift per metre travelled (share), heading drift per
  /// radian turned (share) and per metre (rad/m).
  double odo_share = 0.007;
  double odo_yaw_share = 0.01;
  double odo_yaw_per_m = 0.003;
  /// Views further apart than this in odometry are not compared, m.
  double max_gap_m = 3.0;
  /// A payload position further than this from the map's is flagged, m.
  double payload_min_m = 0.02;
  /// A pair further apart than this is not a code stuck off (nobody misplaces a sticker by half
  /// a metre): the robot was moved, or its odometry slipped. Not evidence; m and degrees.
  double max_offset_m = 0.5;
  double max_yaw_deg = 30;
};

struct MapFlag {
  long id = 0;
  bool position = false, heading = false, payload = false;
  double offset_m = 0, towards_deg = 0;  // where the code is, from where the map puts it
  double turn_deg = 0;                   // its heading, from the map's
  double payload_off_m = 0;
  int neighbours = 0;  // the codes it disagrees with
  std::string text;    // "code 7 is 8.1 cm from where the map puts it"
};

class MapCheck {
 public:
  explicit MapCheck(MapCheckParams p = {}) : p_(p) {}
  /// A new map: every flag and all evidence go.
  void reset();
  /// The robot was moved (or a replay seeked): the views before are not compared with those
  /// after. The flags and the evidence stay, but for what the last `discard_frames` frames
  /// brought: a jump found only after a few frames (the pose filter relocalizes on the third)
  /// has already been compared.
  void jumped(int discard_frames = 0);
  /// One ceiling frame: the odometry at its exposure and each code's own pose (PoseEstimate::
  /// single). Returns what this frame newly flagged (a code is flagged once, until reset()).
  std::vector<MapFlag> frame(const loc::Pose2D& odom,
                             const std::vector<loc::SingleCodePose>& codes);
  const std::map<long, MapFlag>& flags() const { return flags_; }
  bool flagged(long id) const { return flags_.count(id) > 0; }
  /// The pose with flagged codes down-weighted: when codes the check trusts are in view, the
  /// pose is theirs (the mean of their own poses); when only flagged ones are, the covariance
  /// grows by their disagreement, so that odometry carries the pose past them.
  loc::PoseEstimate downWeighted(const loc::PoseEstimate& e) const;

 private:
  struct View {
    loc::Pose2D z, odom;
    double s = 0, turn = 0, sigma_m = 0;
  };
  struct Comparison {  // the offset of the higher id relative to the lower, once
    long frame = 0;
    cv::Point2d off{0, 0};
    double yaw = 0, var_m = 0, var_yaw = 0;
  };
  using Pair = std::deque<Comparison>;  // the last kMaxComparisons
  static constexpr size_t kMaxComparisons = 300;
  void compare(long q, const View& now, long p, const View& then);
  void evaluate(long id, std::vector<MapFlag>& raised);
  MapCheckParams p_;
  std::map<long, View> last_;
  std::map<std::pair<long, long>, Pair> pairs_;
  std::map<long, MapFlag> flags_;
  std::map<long, long> flagged_frame_;  // when each flag was raised
  long frame_ = 0;
  loc::Pose2D prev_odom_;
  bool have_prev_ = false;
  double s_ = 0, turn_ = 0;
};

}  // namespace waymark::survey
