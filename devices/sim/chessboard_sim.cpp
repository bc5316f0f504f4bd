#include "sim/chessboard_sim.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace waymark::sim {

cv::Mat renderChessboardView(const loc::ChessboardSpec& board, const cv::Matx33d& K,
                             const std::vector<double>& dist, const cv::Vec3d& rvec,
                             const cv::Vec3d& tvec, cv::Size size) {
  cv::Mat img(size, CV_8UC1, cv::Scalar(235));
  // (cols + 1) × (rows + 1) squares give cols × rows inner corners at (i·s, j·s).
  const int steps = 8;
  for (int y = -1; y < board.rows; ++y)
    for (int x = -1; x < board.cols; ++x) {
      if ((x + y) % 2 != 0) continue;
      std::vector<cv::Point3f> sq;
      auto P = [&](double u, double v) {
        return cv::Point3f(static_cast<float>(u * board.square_m), static_cast<float>(v * board.square_m), 0);
      };
      for (int i = 0; i < steps; ++i) sq.push_back(P(x + double(i) / steps, y));
      for (int i = 0; i < steps; ++i) sq.push_back(P(x + 1, y + double(i) / steps));
      for (int i = 0; i < steps; ++i) sq.push_back(P(x + 1 - double(i) / steps, y + 1));
      for (int i = 0; i < steps; ++i) sq.push_back(P(x, y + 1 - double(i) / steps));
      std::vector<cv::Point2f> px;
      cv::projectPoints(sq, rvec, tvec, K, dist, px);
      std::vector<cv::Point> poly;
      for (const auto& q : px) poly.push_back(cv::Point(cvRound(q.x * 16), cvRound(q.y * 16)));
      cv::fillPoly(img, std::vector<std::vector<cv::Point>>{poly}, cv::Scalar(20), cv::LINE_AA, 4);
    }
  return img;
}

void chessboardPose(int k, cv::Vec3d& rvec, cv::Vec3d& tvec) {
  k %= 9;
  const double rx = -0.45 + 0.45 * (k / 3), ry = -0.4 + 0.4 * (k % 3);
  rvec = cv::Vec3d(rx, ry, 0.15 * (k % 3) - 0.15);
  tvec = cv::Vec3d(-0.11 + 0.02 * (k % 3), -0.075 + 0.015 * (k / 3), 0.5 + 0.03 * k);
}

}  // namespace waymark::sim
