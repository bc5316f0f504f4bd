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

}  // namespace waymark::map
