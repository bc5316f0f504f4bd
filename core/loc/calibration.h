// Intrinsic calibration from chessboard views (OpenCV): corners found and refined per view, the
// coverage of the views (where in the image, at which sizes and tilts), the plumb_bob model fitted
// with only the distortion terms the data supports, each parameter's uncertainty, RMS and
// per-view reprojection errors, failed views listed.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "common/status.h"
#include "loc/camera_model.h"

namespace waymark::loc {

struct ChessboardSpec {
  int cols = 9, rows = 6;  // inner corners
  double square_m = 0.025;
};

/// Finds and refines the inner corners of the board in an 8-bit gray view.
bool findChessboard(const cv::Mat& gray, const ChessboardSpec& board,
                    std::vector<cv::Point2f>& corners);

// --- Coverage: what the views show of the image, as the ROS calibration tool measures it ---

/// One view's board as the coverage bars see it, each in [0, 1]: where its centre lies across
/// (x) and down (y) the image, how large it is (square root of its area over the image's), and
/// how skewed (the outer corner angle's departure from 90°, 1 at 45° and beyond).
struct ViewMeasures {
  double x = 0, y = 0, size = 0, skew = 0;
};
ViewMeasures measureView(const std::vector<cv::Point2f>& corners, const ChessboardSpec& board,
                         cv::Size image);

struct CoverageParams {
  /// The spread each bar asks for (max − min of the views' measures): across, down, size, skew.
  /// The ROS calibration tool's: 0.7, 0.7, 0.4, 0.5.
  double x_span = 0.7, y_span = 0.7, size_span = 0.4, skew_span = 0.5;
  /// At least this many views, however well spread.
  int min_views = 10;
};

struct Coverage {
  double x = 0, y = 0, size = 0, skew = 0;  // each bar's fill, 0 … 1
  int views = 0;
  bool complete = false;  // every bar full and enough views
  std::string missing;    // what the operator should show next, in words
};
Coverage coverage(const std::vector<ViewMeasures>& views, const CoverageParams& p = {});

// --- The fit ---

/// Which distortion terms the fit may use. kAuto fits k1 k2, and adds k3, and the tangential
/// terms, each only when the data asks for it: the RMS falls by more than `min_rms_gain` (a
/// fraction), or a new term stands more than `min_term_sigmas` standard deviations from zero.
/// A model the data supports, not the largest one OpenCV offers.
enum class DistortionTerms { kAuto, kRadial2, kRadial3, kRadial2Tangential, kFull };
const char* distortionTermsName(DistortionTerms t);

struct CalibrationParams {
  DistortionTerms terms = DistortionTerms::kAuto;
  double min_rms_gain = 0.10;
  double min_term_sigmas = 4.0;
  /// A result is flagged when a parameter's standard deviation from the fit exceeds these:
  /// focal lengths as a fraction, the principal point in px, radial terms absolutely.
  double max_focal_sigma = 0.005, max_centre_sigma_px = 2.0, max_radial_sigma = 0.05;
};

/// One standard deviation of each intrinsic from the fit (OpenCV's estimate from the Jacobian).
struct IntrinsicSigmas {
  double fx = 0, fy = 0, cx = 0, cy = 0, k1 = 0, k2 = 0, p1 = 0, p2 = 0, k3 = 0;
};

struct CalibrationResult {
  Status status;
  CameraInfo camera;
  double rms_px = 0;
  DistortionTerms terms = DistortionTerms::kRadial2;  // the terms fitted
  IntrinsicSigmas sigma;
  /// Parameters whose uncertainty is too large to trust, in words; empty when all is well.
  std::vector<std::string> warnings;
  bool trustworthy() const { return status && warnings.empty(); }
  std::vector<double> per_view_rms_px;  // for the views used, in order
  std::vector<int> used_views;          // indices into the input
  std::vector<int> failed_views;        // no board found
  std::vector<ViewMeasures> measures;   // for the views used, in order
  Coverage coverage;
};

CalibrationResult calibrateCamera(const std::vector<cv::Mat>& grays, const ChessboardSpec& board,
                                  const std::string& camera_name = "camera",
                                  const CalibrationParams& params = {});

/// The result for the operator, one item a line: RMS and views, the terms fitted, every
/// intrinsic with its standard deviation, then each warning ("NOT TRUSTED: …").
std::string describeCalibration(const CalibrationResult& r);

}  // namespace waymark::loc
