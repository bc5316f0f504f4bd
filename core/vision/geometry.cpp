#include "vision/geometry.h"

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

}  // namespace waymark::vision
