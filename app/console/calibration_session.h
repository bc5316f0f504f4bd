// A calibration session for the console's panel: views captured from the live camera (or rendered
// by the simulator's board), the board found in each, the OpenCV calibration over them, and the
// ROS camera_info YAML written out. Same core code as `waymark-cli calibrate`.
#pragma once

#include <string>
#include <vector>

#include "loc/calibration.h"

namespace waymark::console {

class CalibrationSession {
 public:
  struct View {
    cv::Mat gray;
    bool found = false;
    std::vector<cv::Point2f> corners;
    double rms_px = -1;  // after compute(), for views used
  };
  void setBoard(const loc::ChessboardSpec& b);
  const loc::ChessboardSpec& board() const { return board_; }
  /// Detects the board in the view and keeps it (even when not found, so the operator sees it).
  const View& addView(const cv::Mat& gray);
  const std::vector<View>& views() const { return views_; }
  int foundViews() const;
  /// What the views with a board cover of the image (the coverage bars).
  loc::Coverage coverage() const;
  void clear();
  /// Calibrates over the views with a board (needs ≥ 3).
  loc::CalibrationResult compute(const std::string& camera_name = "camera");
  const loc::CalibrationResult& result() const { return result_; }
  Status save(const std::string& path) const;

 private:
  loc::ChessboardSpec board_;
  std::vector<View> views_;
  loc::CalibrationResult result_;
};

}  // namespace waymark::console
