// Intrinsic calibration from chessboard views (OpenCV): corners found and refined per view, the
// plumb_bob model fitted, RMS and per-view reprojection errors reported, failed views listed.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "common/status.h"
#include "loc/camera_model.h"

namespace waymark::loc {

struct ChessboardSpec {
  int cols = 9, rows = 6;    // inner corners
  double square_m = 0.025;
};

/// Finds and refines the inner corners of the board in an 8-bit gray view.
bool findChessboard(const cv::Mat& gray, const ChessboardSpec& board,
                    std::vector<cv::Point2f>& corners);

struct CalibrationResult {
  Status status;
  CameraInfo camera;
  double rms_px = 0;
  std::vector<double> per_view_rms_px;    // for the views used, in order
  std::vector<int> used_views;            // indices into the input
  std::vector<int> failed_views;          // no board found
};

CalibrationResult calibrateCamera(const std::vector<cv::Mat>& grays, const ChessboardSpec& board,
                                  const std::string& camera_name = "camera");

}  // namespace waymark::loc
