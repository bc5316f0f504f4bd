#include "map/map_scene.h"

#include <cmath>

namespace waymark::map {

Ellipse2 covarianceEllipse(const cv::Matx33d& cov, double sigmas) {
  const double a = cov(0, 0), b = cov(0, 1), c = cov(1, 1);
  const double tr = (a + c) / 2, d = std::sqrt(std::max(0.0, (a - c) * (a - c) / 4 + b * b));
  Ellipse2 e;
  e.a = sigmas * std::sqrt(std::max(0.0, tr + d));
  e.b = sigmas * std::sqrt(std::max(0.0, tr - d));
  e.angle_rad = 0.5 * std::atan2(2 * b, a - c);
  return e;
}

std::vector<cv::Point2d> ellipsePolyline(cv::Point2d centre, const Ellipse2& e, double min_axis,
                                         int n) {
  std::vector<cv::Point2d> out;
  const double a = std::max(e.a, min_axis), b = std::max(e.b, min_axis);
  const double ca = std::cos(e.angle_rad), sa = std::sin(e.angle_rad);
  for (int i = 0; i <= n; ++i) {
    const double t = 2 * M_PI * i / n, u = a * std::cos(t), v = b * std::sin(t);
    out.push_back({centre.x + ca * u - sa * v, centre.y + sa * u + ca * v});
  }
  return out;
}

cv::Vec3b robotColour(int index) {
  // Told apart on the map's grays, and by most colour-blind eyes (Okabe and Ito's palette).
  static const cv::Vec3b palette[] = {{20, 60, 160}, {213, 94, 0},   {0, 158, 115}, {204, 121, 167},
                                      {230, 159, 0}, {86, 180, 233}, {120, 60, 20}, {0, 0, 0}};
  return palette[static_cast<size_t>(std::max(0, index)) % (sizeof palette / sizeof palette[0])];
}

cv::Mat gridImage(const MapScene& scene) {
  if (scene.grid.empty()) return {};
  cv::Mat rgb(scene.grid.rows, scene.grid.cols, CV_8UC3);
  for (int y = 0; y < scene.grid.rows; ++y) {
    const uint8_t* src = scene.grid.ptr<uint8_t>(scene.grid.rows - 1 - y);
    cv::Vec3b* dst = rgb.ptr<cv::Vec3b>(y);
    for (int x = 0; x < scene.grid.cols; ++x) {
      const uint8_t v = src[x];
      if (v == 255)
        dst[x] = cv::Vec3b(200, 200, 205);
      else {
        const uint8_t g = static_cast<uint8_t>(255 - v);
        dst[x] = cv::Vec3b(g, g, g);
      }
    }
  }
  return rgb;
}

std::optional<cv::Point2d> nearestFree(const MapScene& scene, cv::Point2d p, double clearance_m,
                                       double search_m) {
  const cv::Mat& g = scene.grid;
  const double res = scene.resolution_m;
  if (g.empty() || res <= 0) return p;
  const int cx = static_cast<int>(std::floor((p.x - scene.grid_origin.x) / res));
  const int cy = static_cast<int>(std::floor((p.y - scene.grid_origin.y) / res));
  if (cx < 0 || cy < 0 || cx >= g.cols || cy >= g.rows) return p;
  const int clear = static_cast<int>(std::ceil(clearance_m / res));
  const int reach = static_cast<int>(std::ceil(search_m / res));
  auto occupiedWithin = [&](int x, int y, int r) {
    for (int dy = -r; dy <= r; ++dy)
      for (int dx = -r; dx <= r; ++dx) {
        const int u = x + dx, v = y + dy;
        if (dx * dx + dy * dy > r * r || u < 0 || v < 0 || u >= g.cols || v >= g.rows) continue;
        const uint8_t c = g.at<uint8_t>(v, u);
        if (c != 255 && c >= 165) return true;  // occupied (0.65 of 254)
      }
    return false;
  };
  const bool near_obstacle = occupiedWithin(cx, cy, reach);
  auto usable = [&](int x, int y) {
    if (x < 0 || y < 0 || x >= g.cols || y >= g.rows) return false;
    const uint8_t c = g.at<uint8_t>(y, x);
    if (c == 255 ? near_obstacle : c >= 64) return false;
    return !occupiedWithin(x, y, clear);
  };
  auto centre = [&](int x, int y) {
    return cv::Point2d(scene.grid_origin.x + (x + 0.5) * res,
                       scene.grid_origin.y + (y + 0.5) * res);
  };
  if (usable(cx, cy)) return p;
  std::optional<cv::Point2d> best;
  double best_d = 1e18;
  for (int dy = -reach; dy <= reach; ++dy)
    for (int dx = -reach; dx <= reach; ++dx) {
      const double d = dx * dx + dy * dy;
      if (d > reach * reach || d >= best_d || !usable(cx + dx, cy + dy)) continue;
      best_d = d;
      best = centre(cx + dx, cy + dy);
    }
  return best;
}

}  // namespace waymark::map
