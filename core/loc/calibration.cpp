#include "loc/calibration.h"

#include <cmath>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace waymark::loc {

bool findChessboard(const cv::Mat& gray, const ChessboardSpec& b, std::vector<cv::Point2f>& corners) {
  corners.clear();
  if (gray.empty() || b.cols < 2 || b.rows < 2) return false;
  try {
    if (!cv::findChessboardCorners(gray, cv::Size(b.cols, b.rows), corners,
                                   cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE))
      return false;
    cv::cornerSubPix(gray, corners, cv::Size(11, 11), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 40, 1e-3));
  } catch (const cv::Exception&) {
    corners.clear();
    return false;
  }
  return true;
}

CalibrationResult calibrateCamera(const std::vector<cv::Mat>& grays, const ChessboardSpec& b,
                                  const std::string& name) {
  CalibrationResult r;
  std::vector<std::vector<cv::Point3f>> object;
  std::vector<std::vector<cv::Point2f>> image;
  std::vector<cv::Point3f> board;
  for (int y = 0; y < b.rows; ++y)
    for (int x = 0; x < b.cols; ++x)
      board.push_back({static_cast<float>(x * b.square_m), static_cast<float>(y * b.square_m), 0});
  cv::Size size;
  for (size_t i = 0; i < grays.size(); ++i) {
    std::vector<cv::Point2f> c;
    if (!grays[i].empty() && (size.width == 0 || grays[i].size() == size) &&
        findChessboard(grays[i], b, c)) {
      size = grays[i].size();
      image.push_back(c);
      object.push_back(board);
      r.used_views.push_back(static_cast<int>(i));
    } else {
      r.failed_views.push_back(static_cast<int>(i));
    }
  }
  if (image.size() < 3) {
    r.status = {StatusCode::kNotFound,
                "the board was found in " + std::to_string(image.size()) + " views; at least 3 needed",
                "calibration"};
    return r;
  }
  cv::Mat K, D;
  std::vector<cv::Mat> rv, tv;
  try {
    r.rms_px = cv::calibrateCamera(object, image, size, K, D, rv, tv);
  } catch (const cv::Exception& e) {
    r.status = {StatusCode::kCorrupt, std::string("calibration failed: ") + e.err, "calibration"};
    return r;
  }
  for (size_t i = 0; i < image.size(); ++i) {
    std::vector<cv::Point2f> proj;
    cv::projectPoints(object[i], rv[i], tv[i], K, D, proj);
    double s = 0;
    for (size_t k = 0; k < proj.size(); ++k) s += std::pow(cv::norm(proj[k] - image[i][k]), 2);
    r.per_view_rms_px.push_back(std::sqrt(s / proj.size()));
  }
  r.camera.width = size.width;
  r.camera.height = size.height;
  r.camera.name = name;
  r.camera.fx = K.at<double>(0, 0);
  r.camera.fy = K.at<double>(1, 1);
  r.camera.cx = K.at<double>(0, 2);
  r.camera.cy = K.at<double>(1, 2);
  for (int k = 0; k < 5 && k < static_cast<int>(D.total()); ++k) r.camera.dist[k] = D.at<double>(k);
  r.status = Status::ok();
  return r;
}

}  // namespace waymark::loc
