#include "sim/chessboard_sim.h"

#include <opencv2/calib3d.hpp>

#include <cmath>
#include <opencv2/imgproc.hpp>

namespace waymark::sim {

cv::Mat renderChessboardView(const loc::ChessboardSpec& board, const cv::Matx33d& K,
                             const std::vector<double>& dist, const cv::Vec3d& rvec,
                             const cv::Vec3d& tvec, cv::Size size) {
  // Drawn at 4 × 4 the size and averaged down: a sensor integrates light over each pixel, and
  // that is what sub-pixel corner refinement expects of an edge.
  constexpr int kSuper = 4;
  const cv::Matx33d Ks(K(0, 0) * kSuper, 0, (K(0, 2) + 0.5) * kSuper - 0.5, 0, K(1, 1) * kSuper,
                       (K(1, 2) + 0.5) * kSuper - 0.5, 0, 0, 1);
  cv::Mat img(size * kSuper, CV_8UC1, cv::Scalar(235));
  // (cols + 1) × (rows + 1) squares give cols × rows inner corners at (i·s, j·s).
  const int steps = 8;
  for (int y = -1; y < board.rows; ++y)
    for (int x = -1; x < board.cols; ++x) {
      if ((x + y) % 2 != 0) continue;
      std::vector<cv::Point3f> sq;
      auto P = [&](double u, double v) {
        return cv::Point3f(static_cast<float>(u * board.square_m),
                           static_cast<float>(v * board.square_m), 0);
      };
      for (int i = 0; i < steps; ++i) sq.push_back(P(x + double(i) / steps, y));
      for (int i = 0; i < steps; ++i) sq.push_back(P(x + 1, y + double(i) / steps));
      for (int i = 0; i < steps; ++i) sq.push_back(P(x + 1 - double(i) / steps, y + 1));
      for (int i = 0; i < steps; ++i) sq.push_back(P(x, y + 1 - double(i) / steps));
      std::vector<cv::Point2f> px;
      cv::projectPoints(sq, rvec, tvec, Ks, dist, px);
      std::vector<cv::Point> poly;
      for (const auto& q : px) poly.push_back(cv::Point(cvRound(q.x * 16), cvRound(q.y * 16)));
      cv::fillPoly(img, std::vector<std::vector<cv::Point>>{poly}, cv::Scalar(20), cv::LINE_AA, 4);
    }
  cv::Mat out;
  cv::resize(img, out, size, 0, 0, cv::INTER_AREA);
  return out;
}

void chessboardSweep(int k, const loc::ChessboardSpec& board, const cv::Matx33d& K, cv::Size size,
                     cv::Vec3d& rvec, cv::Vec3d& tvec) {
  struct Step {
    double u, v;        // where the board's centre lands, fractions of the image
    double width;       // the board's width in the image, fraction of the image width
    double rx, ry, rz;  // tilt about the board's x and y axes and turn in its plane, rad
  };
  static const Step kSchedule[] = {
      {0.50, 0.50, 0.85, 0.00, 0.00, 0.00},    {0.28, 0.28, 0.45, 0.50, -0.50, 0.10},
      {0.72, 0.28, 0.45, 0.50, 0.50, -0.10},   {0.72, 0.72, 0.45, -0.50, 0.50, 0.10},
      {0.28, 0.72, 0.45, -0.50, -0.50, -0.10}, {0.50, 0.18, 0.32, 0.75, 0.00, 0.00},
      {0.82, 0.50, 0.32, 0.00, 0.75, 0.00},    {0.50, 0.82, 0.32, -0.75, 0.00, 0.00},
      {0.18, 0.50, 0.32, 0.00, -0.75, 0.00},   {0.22, 0.23, 0.30, 0.40, -0.40, 0.30},
      {0.78, 0.77, 0.30, -0.40, -0.40, -0.30}, {0.80, 0.20, 0.30, 0.40, -0.50, 0.20},
      {0.20, 0.80, 0.30, -0.40, 0.50, -0.20},  {0.50, 0.50, 0.40, 0.30, 0.80, 0.00},
      {0.50, 0.50, 0.75, 0.20, -0.20, 0.25},
  };
  constexpr int n = sizeof kSchedule / sizeof kSchedule[0];
  Step s = kSchedule[k % n];
  if (k >= n) {  // a second round: the same places, a little off
    const int r = k / n;
    s.u += 0.03 * ((k * 7 + r) % 3 - 1);
    s.v += 0.03 * ((k * 5 + r) % 3 - 1);
    s.rz += 0.1 * ((k + r) % 3 - 1);
  }
  rvec = cv::Vec3d(s.rx, s.ry, s.rz);
  cv::Matx33d R;
  cv::Rodrigues(rvec, R);
  const double board_w = (board.cols + 1) * board.square_m;
  const double depth = K(0, 0) * board_w / (s.width * size.width);
  // The centre's ray through the pinhole, at that depth; then back to corner 0.
  const cv::Vec3d centre((s.u * size.width - K(0, 2)) / K(0, 0) * depth,
                         (s.v * size.height - K(1, 2)) / K(1, 1) * depth, depth);
  const cv::Vec3d half((board.cols - 1) * board.square_m / 2, (board.rows - 1) * board.square_m / 2,
                       0);
  tvec = centre - R * half;
}

void chessboardPose(int k, cv::Vec3d& rvec, cv::Vec3d& tvec) {
  k %= 9;
  const double rx = -0.45 + 0.45 * (k / 3), ry = -0.4 + 0.4 * (k % 3);
  rvec = cv::Vec3d(rx, ry, 0.15 * (k % 3) - 0.15);
  tvec = cv::Vec3d(-0.11 + 0.02 * (k % 3), -0.075 + 0.015 * (k / 3), 0.5 + 0.03 * k);
}

}  // namespace waymark::sim
