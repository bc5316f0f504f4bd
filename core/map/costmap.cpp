#include "map/costmap.h"

#include <cmath>

#include <opencv2/imgproc.hpp>

namespace waymark::map {

const ParamGroup<CostmapParams>& costmapParamGroup() {
  using P = CostmapParams;
  static const ParamGroup<P> g{
      "costmap",
      "Costmap",
      {paramField(&P::inflation_radius_m,
                  {"inflation_radius_m", "Inflation radius", "m", 0, 5, 0.05, "ROS default 0.55."}),
       paramField(&P::cost_scaling, {"cost_scaling", "Cost scaling", "1/m", 0.1, 100, 0.5,
                                     "Decay of inflated cost. ROS default 10."}),
       paramField(&P::footprint_radius_m, {"footprint_radius_m", "Footprint radius", "m", 0.05, 2,
                                           0.01, "Robot's inscribed radius. P3-DX 0.26."}),
       paramField(&P::robot_radius_m, {"robot_radius_m", "Bare radius", "m", 0, 2, 0.01,
                                       "Unpadded robot radius (0: the footprint radius)."}),
       paramField(&P::obstacle_range_m, {"obstacle_range_m", "Obstacle range", "m", 0.5, 30, 0.1,
                                         "Scans mark up to here. Typical 4."}),
       paramField(&P::raytrace_range_m, {"raytrace_range_m", "Raytrace range", "m", 0.5, 30, 0.1,
                                         "Scans clear up to here. Typical 5."}),
       paramField(&P::unknown_is_free, {"unknown_is_free", "Unknown is free", "bool", 0, 1, 1,
                                        "Plan through unknown space."})}};
  return g;
}

uint8_t inflatedCost(double d, const CostmapParams& p) {
  if (d <= 0) return kLethalCost;
  if (d <= p.footprint_radius_m) return kInscribedCost;
  if (d > p.inflation_radius_m) return kFreeCost;
  return static_cast<uint8_t>((kInscribedCost - 1) *
                              std::exp(-p.cost_scaling * (d - p.footprint_radius_m)));
}

cv::Point Costmap::cellOf(cv::Point2d w) const {
  return {static_cast<int>(std::floor((w.x - origin_.x) / res_)),
          static_cast<int>(std::floor((w.y - origin_.y) / res_))};
}

cv::Point2d Costmap::centreOf(cv::Point c) const {
  return {origin_.x + (c.x + 0.5) * res_, origin_.y + (c.y + 0.5) * res_};
}

uint8_t Costmap::costAt(cv::Point2d world) const {
  const cv::Point c = cellOf(world);
  return cost(c.x, c.y);
}

double Costmap::distanceAt(cv::Point2d world) const {
  const cv::Point c = cellOf(world);
  if (c.x < 0 || c.y < 0 || c.x >= w_ || c.y >= h_ || dist_.empty()) return 0;
  return dist_[static_cast<size_t>(c.y) * w_ + c.x];
}

void Costmap::setStatic(const OccupancyGrid& g, const CostmapParams& p) {
  p_ = p;
  const bool same = w_ == g.width() && h_ == g.height() && origin_ == g.origin();
  w_ = g.width();
  h_ = g.height();
  res_ = g.resolution();
  origin_ = g.origin();
  static_.assign(static_cast<size_t>(w_) * h_, 0);
  unknown_.assign(static_.size(), 0);
  if (!same) marks_.assign(static_.size(), 0);
  for (int y = 0; y < h_; ++y)
    for (int x = 0; x < w_; ++x) {
      const CellState s = g.state(x, y);
      static_[static_cast<size_t>(y) * w_ + x] = s == CellState::kOccupied;
      unknown_[static_cast<size_t>(y) * w_ + x] = s == CellState::kUnknown;
    }
}

void Costmap::updateObstacles(const Scan& scan, const loc::Pose2D& s) {
  if (w_ == 0) return;
  const cv::Point2d o(s.x, s.y);
  for (size_t i = 0; i < scan.ranges_m.size(); ++i) {
    const float r = scan.ranges_m[i];
    const bool hit = std::isfinite(r) && r > 0 && r <= p_.obstacle_range_m;
    const double d = std::min<double>(hit ? r : p_.raytrace_range_m, p_.raytrace_range_m);
    const double a = s.yaw + scan.angle_min + i * scan.angle_increment;
    const cv::Point2d end = o + d * cv::Point2d(std::cos(a), std::sin(a));
    // Clear along the beam, then mark the end.
    const cv::Point c1 = cellOf(end);
    const std::vector<cv::Point> cells = lineCells(cellOf(o), c1);
    for (size_t k = 0; k + 1 < cells.size(); ++k) {
      const cv::Point c = cells[k];
      if (c.x < 0 || c.y < 0 || c.x >= w_ || c.y >= h_) continue;
      const size_t idx = static_cast<size_t>(c.y) * w_ + c.x;
      marks_[idx] = 0;
      unknown_[idx] = 0;
    }
    if (hit && c1.x >= 0 && c1.y >= 0 && c1.x < w_ && c1.y < h_)
      marks_[static_cast<size_t>(c1.y) * w_ + c1.x] = 1;
  }
}

void Costmap::inflate() {
  if (w_ == 0) return;
  // Distance of every cell to the nearest lethal cell (exact Euclidean transform).
  cv::Mat free(h_, w_, CV_8U);
  for (int y = 0; y < h_; ++y)
    for (int x = 0; x < w_; ++x) {
      const size_t k = static_cast<size_t>(y) * w_ + x;
      free.at<uint8_t>(y, x) = (static_[k] || marks_[k]) ? 0 : 255;
    }
  cv::Mat dist;
  cv::distanceTransform(free, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  cost_.assign(static_cast<size_t>(w_) * h_, 0);
  dist_.assign(cost_.size(), 0.f);
  for (int y = 0; y < h_; ++y)
    for (int x = 0; x < w_; ++x) {
      const size_t k = static_cast<size_t>(y) * w_ + x;
      dist_[k] = static_cast<float>(dist.at<float>(y, x) * res_);
      const uint8_t c = inflatedCost(dist_[k], p_);
      cost_[k] = (unknown_[k] && !p_.unknown_is_free && c < kInscribedCost) ? kUnknownCost : c;
    }
}

}  // namespace waymark::map
