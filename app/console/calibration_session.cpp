#include "console/calibration_session.h"

#include "loc/camera_model.h"

namespace waymark::console {

void CalibrationSession::setBoard(const loc::ChessboardSpec& b) {
  if (b.cols == board_.cols && b.rows == board_.rows && b.square_m == board_.square_m) return;
  board_ = b;
  for (auto& v : views_) v.found = loc::findChessboard(v.gray, board_, v.corners);
  result_ = {};
}

const CalibrationSession::View& CalibrationSession::addView(const cv::Mat& gray) {
  View v;
  v.gray = gray.clone();
  v.found = !gray.empty() && loc::findChessboard(v.gray, board_, v.corners);
  views_.push_back(std::move(v));
  return views_.back();
}

int CalibrationSession::foundViews() const {
  int n = 0;
  for (const auto& v : views_) n += v.found;
  return n;
}

loc::Coverage CalibrationSession::coverage() const {
  std::vector<loc::ViewMeasures> m;
  for (const auto& v : views_)
    if (v.found) m.push_back(loc::measureView(v.corners, board_, v.gray.size()));
  return loc::coverage(m);
}

void CalibrationSession::clear() {
  views_.clear();
  result_ = {};
}

loc::CalibrationResult CalibrationSession::compute(const std::string& camera_name) {
  std::vector<cv::Mat> grays;
  for (const auto& v : views_) grays.push_back(v.gray);
  result_ = loc::calibrateCamera(grays, board_, camera_name);
  for (auto& v : views_) v.rms_px = -1;
  for (size_t i = 0; i < result_.used_views.size() && i < result_.per_view_rms_px.size(); ++i)
    views_[result_.used_views[i]].rms_px = result_.per_view_rms_px[i];
  return result_;
}

Status CalibrationSession::save(const std::string& path) const {
  if (!result_.status) return {StatusCode::kInvalidArgument, "no calibration computed yet"};
  return loc::saveCameraInfo(path, result_.camera);
}

}  // namespace waymark::console
