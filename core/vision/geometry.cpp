#include "vision/geometry.h"

#include <algorithm>
#include <cmath>

namespace waymark::vision {

bool fitLine(const std::vector<cv::Point2f>& pts, Line2& line, double* rms) {
  if (pts.size() < 2) return false;
  double mx = 0, my = 0;
  for (const auto& p : pts) {
    mx += p.x;
    my += p.y;
  }
  mx /= pts.size();
  my /= pts.size();
  double sxx = 0, sxy = 0, syy = 0;
  for (const auto& p : pts) {
    const double dx = p.x - mx, dy = p.y - my;
    sxx += dx * dx;
    sxy += dx * dy;
    syy += dy * dy;
  }
  if (sxx + syy <= 0) return false;
  const double theta = 0.5 * std::atan2(2 * sxy, sxx - syy);  // principal axis
  line.point = {static_cast<float>(mx), static_cast<float>(my)};
  line.dir = {static_cast<float>(std::cos(theta)), static_cast<float>(std::sin(theta))};
  if (rms) {
    double s = 0;
    for (const auto& p : pts) {
      const double d = line.signedDistance(p);
      s += d * d;
    }
    *rms = std::sqrt(s / pts.size());
  }
  return true;
}

bool intersect(const Line2& a, const Line2& b, cv::Point2f& out) {
  const double det = a.dir.x * b.dir.y - a.dir.y * b.dir.x;
  if (std::abs(det) < 1e-3) return false;
  const cv::Point2f d = b.point - a.point;
  const double t = (d.x * b.dir.y - d.y * b.dir.x) / det;
  out = a.point + a.dir * static_cast<float>(t);
  return true;
}

float grayAtBorder(const cv::Mat& g, float x, float y) {
  // Beyond one pixel outside, every lookup clamps to the border anyway.
  const int x0 = floorInt(x, -1.0f, static_cast<float>(g.cols)),
            y0 = floorInt(y, -1.0f, static_cast<float>(g.rows));
  const float fx = std::clamp(x - x0, 0.0f, 1.0f), fy = std::clamp(y - y0, 0.0f, 1.0f);
  auto at = [&](int xx, int yy) {
    xx = std::clamp(xx, 0, g.cols - 1);
    yy = std::clamp(yy, 0, g.rows - 1);
    return static_cast<float>(g.ptr<uint8_t>(yy)[xx]);
  };
  return (at(x0, y0) * (1 - fx) + at(x0 + 1, y0) * fx) * (1 - fy) +
         (at(x0, y0 + 1) * (1 - fx) + at(x0 + 1, y0 + 1) * fx) * fy;
}

}  // namespace waymark::vision
