// What the map views draw: a plain value (no Qt), filled by the console's controller and drawn
// identically by the VTK view and its QPainter fallback (widgets/map_view.h). It lives in core so
// that the Qt-free console fills it without seeing the widgets.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "loc/landmark.h"
#include "loc/pose_from_codes.h"
#include "plan/navigator.h"

namespace waymark::map {

/// Another robot localizing in the same landmark map (a console watching several): where it says
/// it is, in its own colour.
struct OtherRobot {
  std::string name;
  loc::Pose2D pose;
  bool live = false;  // a pose came in the last second
  int colour = 0;     // robotColour's index
  /// A fleet vehicle's order (VDA 5050): from where it stands along the released nodes, then the
  /// horizon's (map frame, m); empty for none.
  std::vector<cv::Point2d> base, horizon;
};

/// The colour of robot `index` (0: the one the panels show): 0–255 RGB.
cv::Vec3b robotColour(int index);

/// A code as a survey in progress has it (survey/survey.h): its pose and covariance (x, y, yaw),
/// whether it still wants views, whether it fixes the frame.
struct SurveyMark {
  loc::Landmark landmark;
  cv::Matx33d covariance = cv::Matx33d::zeros();
  bool wanted = false, anchored = false;
};

struct MapScene {
  uint64_t seq = 0;
  cv::Mat grid;             // CV_8U: 0 free … 254 occupied, 255 unknown; row 0 = lowest y
  cv::Point2d grid_origin;  // world position of cell (0, 0)'s lower corner
  double resolution_m = 0.05;
  cv::Rect2d bounds{-5, -5, 10, 10};
  std::vector<loc::Landmark> landmarks;
  std::vector<long> seen_ids;  // landmarks used by the last pose
  /// Codes the map check flagged (survey/map_check), with what is wrong: drawn in red.
  std::vector<std::pair<long, std::string>> flagged;
  std::vector<SurveyMark> survey;  // a survey in progress (the console's Survey mode)
  double ceiling_height_m = 2.45;
  bool pose_valid = false;  // fused pose (codes + odometry); false = odometry only
  loc::Pose2D pose;
  cv::Matx33d covariance = cv::Matx33d::eye();
  std::optional<loc::Pose2D> truth;  // simulator ground truth
  double robot_radius_m = 0.26;
  std::vector<cv::Point2d> trajectory;
  std::vector<cv::Point2d> scan;  // latest laser returns, world frame
  std::vector<cv::Point2d> path;  // planned path, start → goal
  std::optional<cv::Point2d> goal;
  plan::NavState nav_state = plan::NavState::kIdle;
  int colour = 0;  // this robot's (robotColour's index)
  std::vector<OtherRobot> others;
};

/// The 1σ… position ellipse of a 2×2 covariance block: semi-axes (m) and the major axis angle.
struct Ellipse2 {
  double a = 0, b = 0, angle_rad = 0;
};
Ellipse2 covarianceEllipse(const cv::Matx33d& cov, double sigmas = 2.0);
/// The ellipse around `centre` as a closed polyline of n + 1 points, its axes at least `min_axis`.
std::vector<cv::Point2d> ellipsePolyline(cv::Point2d centre, const Ellipse2& e, double min_axis,
                                         int n = 48);
/// A survey's ellipses are millimetres: the map draws them this many times larger.
constexpr double kSurveyEllipseScale = 20;

/// The grid as an RGB image for display (unknown gray, free white, occupied black), row 0 = top
/// (highest y), as screens want it.
cv::Mat gridImage(const MapScene& scene);

/// The point nearest `p` (within `search_m`) with no cell the laser's grid holds occupied within
/// `clearance_m`: where a vehicle may be sent. Unknown space counts as clear far from what the
/// laser has seen occupied (the grid is one robot's view, not the building's); within `search_m`
/// of an obstacle only space seen free does (the far side of a box is unknown, not free). `p`
/// itself when it is clear or off the grid; nullopt when no clear point is near.
std::optional<cv::Point2d> nearestFree(const MapScene& scene, cv::Point2d p, double clearance_m,
                                       double search_m);

}  // namespace waymark::map
