// The ceiling survey: the landmark map built from the robot's own views, with no tape measure.
// A factor graph over the robot's poses at its ceiling frames and the codes' poses:
//  • odometry between consecutive frames, with the odometry's scale errors (distance and turn)
//    estimated with the map: a 0.5 % wheel-radius error is what puts a tape-free map off most;
//  • every measured point of every code seen (4 corners and 3 finder centres, on the ceiling plane
//    in the robot's base frame), through a robust loss, so that a misread counts for little;
//  • the anchors: codes whose pose is given, or else the first code seen, which fixes the frame;
//  • optionally the payloads' positions as priors of a given σ (a tape measure).
// Solved with Ceres; every code gets its covariance, scaled by the residuals' own spread.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "common/status.h"
#include "loc/camera_model.h"
#include "loc/landmark.h"
#include "loc/pose_from_codes.h"

namespace waymark::survey {

/// One code in one image: its measured points on the ceiling plane in the robot's base frame, and
/// where the same points lie on the code itself (its own frame: the centre, x along its reading
/// direction), with their weights.
struct Sighting {
  long id = 0;
  double size_m = loc::kDefaultLandmarkSizeM;
  std::vector<cv::Point2d> base, local;
  std::vector<double> weight;
  std::optional<loc::Landmark> payload;  // the pose its payload carries, when it carries one
};

/// A ceiling frame: the odometry pose at its exposure and the codes it saw.
struct Frame {
  double t = 0;
  loc::Pose2D odom;
  std::vector<Sighting> codes;
};

/// The sightings of one image's decoded codes: every landmark payload (WM:id, with or without a
/// position) whose points reach the ceiling plane. The size comes from `sizes` when it holds the
/// code, else the default. What is refused is said in `notes`.
std::vector<Sighting> sightingsFrom(const std::vector<loc::CodeObservation>& codes,
                                    const loc::CameraInfo& cam, const loc::Mount& mount,
                                    double ceiling_height_m, const loc::LandmarkMap* sizes,
                                    std::vector<std::string>* notes = nullptr);

struct Anchor {
  long id = 0;
  loc::Pose2D pose;
};

/// Parses "ID=x,y,yaw" (metres, degrees).
Status parseAnchor(const std::string& text, Anchor& out);

struct SurveyParams {
  /// A measured point on the ceiling, per axis, before the residuals rescale it; m.
  double point_sigma_m = 0.0015;
  /// Odometry noise, a random walk: translation σ grows with the square root of the distance
  /// (m/√m), heading σ with the square roots of the turn (rad/√rad) and of the distance (rad/√m);
  /// a floor for standing still. The residuals rescale them too.
  double odo_sigma_per_sqrt_m = 0.003;
  double odo_yaw_sigma_per_sqrt_rad = 0.003;
  double odo_yaw_sigma_per_sqrt_m = 0.001;
  double odo_floor_m = 0.0005, odo_floor_rad = 0.0005;
  /// The odometry's scale errors are estimated, with this prior σ (share); 0: taken as exact.
  double odo_scale_prior = 0.05;
  /// A sighting whose points miss by more than this many σ counts linearly (Huber), not squared.
  double robust_sigmas = 3.0;
  /// > 0: every payload position joins as a prior of this σ (m; yaw: tapeYawSigma). 0: the
  /// payloads only start the estimate, and the report says how far they are from the survey.
  double payload_sigma_m = 0;
  /// What each code's views share and no number of views averages away: how the detector reads
  /// that code's pattern, its print, its flatness. Measured in the simulator: the mean error of
  /// one code's views spreads by 0.26 mm and 0.044° from code to code. It is added to every
  /// code's covariance, and an anchor's own views carry it: through the anchor's heading it turns
  /// the whole map (1 mrad is 6 mm at 6 m), the survey's main error with one anchor.
  double code_sigma_m = 0.00026;
  double code_sigma_deg = 0.044;
  /// Codes fixed where given. None: the first code seen is fixed at its payload's pose (or at
  /// the origin, heading 0, when it carries only an id).
  std::vector<Anchor> anchors;
  /// The covariances are scaled by the a posteriori variance factor (the residuals' spread
  /// against the σ given): the noise model's scale comes from the data.
  bool scale_by_residuals = true;
  int max_iterations = 100;
};

struct SurveyedCode {
  long id = 0;
  loc::Landmark landmark;  // the surveyed pose, with its σ
  cv::Matx33d covariance = cv::Matx33d::zeros();
  int views = 0;                // frames that saw it
  int outlier_views = 0;        // sightings down-weighted by the robust loss
  int sides = 0;                // of the four quadrants around it, those it was seen from
  double rms_m = 0, max_m = 0;  // its points' residuals
  bool anchored = false;
  std::optional<loc::Landmark> payload;
  std::string advice;  // "" when nothing is wanted; else what to drive
};

/// A tape measure's heading error for its position error: the heading of a code placed by hand,
/// measured from two marks a metre apart, is off by about σ / 1 m radians.
inline double tapeYawSigma(double sigma_m) {
  return sigma_m / 1.0;
}

struct SurveyResult {
  Status status;
  std::vector<SurveyedCode> codes;          // by id
  double odo_scale = 0, odo_yaw_scale = 0;  // odometry = (1 + scale) · truth
  double variance_factor = 1;               // the residuals' spread against the σ given (σ0²)
  int frames = 0, sightings = 0, iterations = 0;
  double solve_ms = 0, covariance_ms = 0;
  double final_cost = 0;
  std::vector<std::string> notes;
  loc::LandmarkMap map() const;
};

SurveyResult solveSurvey(const std::vector<Frame>& frames, const SurveyParams& p);

}  // namespace waymark::survey
