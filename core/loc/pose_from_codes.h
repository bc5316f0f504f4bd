// The robot's pose from the ceiling codes in one image.
//  • paper: the paper's equation (its eq. 2) — the code centre's pixel offset from the image
//    centre, scaled by metres-per-pixel from the calibration and the ceiling distance, rotated by
//    the code's orientation in the image; one code, no lens or tilt model.
//  • full: every corner of every code undistorted, its ray taken through the camera mount (tilt
//    included) to the ceiling plane at the known height, and one weighted least-squares 2-D rigid
//    fit of all corners to their world positions; codes inconsistent with the others (or with
//    their own known size) are rejected.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "common/params.h"
#include "common/status.h"
#include "loc/camera_model.h"
#include "loc/landmark.h"
#include "vision/qr_pipeline.h"

namespace waymark::loc {

struct Pose2D {
  double x = 0, y = 0, yaw = 0;  // m, m, rad (world frame, REP-103)
};

/// A decoded code as the vision pipeline reports it.
struct CodeObservation {
  std::string text;
  /// Symbol corners TL, TR, BR, BL in the pipeline's pixel-edge convention (pixel i covers
  /// [i, i+1)); converted to the camera model's pixel-centre convention inside.
  std::array<cv::Point2f, 4> corners;
  bool mirrored = false;
  /// Finder centres TL, TR, BL (same convention) and the symbol size in modules; when dim > 0
  /// they join the fit (they are the code's best-measured points).
  std::array<cv::Point2f, 3> finder_centres{};
  int dim = 0;
  bool corners_extrapolated = false;  // then only the finder centres position the code
};

/// The decoded symbols of a pipeline run as observations (corners, finder centres, size).
std::vector<CodeObservation> observationsFrom(const std::vector<vision::DecodedSymbol>& decoded);

/// A code's measured points: its 4 corners, then its 3 finder centres when its size in modules is
/// known, in the camera model's pixel-centre convention; the same points on the landmark `lm`
/// (world frame); and their weights in a fit (a finder centre, averaged over many scan hits,
/// counts twice a corner; an extrapolated corner not at all).
struct SymbolPoints {
  std::vector<cv::Point2d> px, world;
  std::vector<double> weight;
};
SymbolPoints symbolPoints(const CodeObservation& c, const Landmark& lm);

/// Pixels (pixel-centre convention) through the lens and the mount to the ceiling plane at
/// `ceiling_height_m` above the floor: points in the robot base frame. False when a ray does not
/// rise to the ceiling.
bool pixelsOnCeiling(const std::vector<cv::Point2d>& px, const CameraInfo& cam, const Mount& mount,
                     double ceiling_height_m, std::vector<cv::Point2d>& base);

/// Weighted 2-D rigid fit: world ≈ R(yaw)·p + t.
Pose2D rigidFit(const std::vector<cv::Point2d>& p, const std::vector<cv::Point2d>& w,
                const std::vector<double>& wt);

struct PoseParams {
  double ceiling_height_m = 2.45;
  /// A code whose corners miss the common fit by more than this RMS is rejected, m. Typical 0.006
  /// (corner noise is about 1–2 mm).
  double max_residual_m = 0.006;
  /// A code whose measured side differs from its known size by more than this share is
  /// rejected (wrong height, wrong size, a misread). Typical 0.1.
  double max_size_error = 0.10;
  /// What no number of frames averages away: the error a code pose shares with the frames before
  /// and after it (the landmark map's survey, the camera's mount and calibration, the ceiling's
  /// height), as a standard deviation added to each pose's covariance; m and degrees. Without
  /// it, the filter standing under the same codes grows sure of its pose to the tenth of a
  /// millimetre, and a frame a millimetre off looks like a robot that was moved. Typical 0.01 m
  /// and 0.5°.
  double shared_error_m = 0.01;
  double shared_error_deg = 0.5;
};

const ParamGroup<PoseParams>& poseParamGroup();

/// One code's own say: the robot's pose from that code alone, and how far its payload's position
/// is from the map's (when the payload carries one and the map holds the code).
struct SingleCodePose {
  long id = 0;
  Pose2D pose;
  double distance_m = 0;      // from the robot's centre to the code's, on the ceiling plane
  double payload_off_m = -1;  // < 0: nothing to compare
  double payload_off_rad = 0;
};

struct PoseEstimate {
  Status status;
  /// Every code that reached the ceiling plane at its known size, inconsistent ones included:
  /// what the map check (survey/map_check) compares.
  std::vector<SingleCodePose> single;
  Pose2D pose;
  int codes_used = 0;
  std::vector<long> used_ids, rejected_ids;
  std::vector<std::string> notes;  // rejections and map disagreements, for the operator
  double rms_m = 0;                // corner residual of the fit
  cv::Matx33d covariance = cv::Matx33d::eye();  // x, y, yaw
};

PoseEstimate poseFromCodesFull(const std::vector<CodeObservation>& codes, const CameraInfo& cam,
                               const Mount& mount, const LandmarkMap* map, const PoseParams& p);

PoseEstimate poseFromCodesPaper(const std::vector<CodeObservation>& codes, const CameraInfo& cam,
                                const Mount& mount, const LandmarkMap* map, const PoseParams& p);

}  // namespace waymark::loc
