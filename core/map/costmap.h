// Costmap in the style of ROS costmap_2d: a static layer from a map, an obstacle layer from live
// scans (marking hits, clearing along beams), and inflation around every lethal cell with the
// costmap_2d formula: 254 lethal, 253 within the inscribed (footprint) radius, then
// 252·exp(−cost_scaling·(d − inscribed)) out to the inflation radius; 255 unknown.
#pragma once

#include <cstdint>
#include <vector>

#include "common/params.h"
#include "map/occupancy_grid.h"

namespace waymark::map {

constexpr uint8_t kFreeCost = 0, kInscribedCost = 253, kLethalCost = 254, kUnknownCost = 255;

struct CostmapParams {
  double inflation_radius_m = 0.55;  // ROS default
  double cost_scaling = 10.0;        // ROS default
  double footprint_radius_m = 0.26;  // inscribed radius of the robot (P3-DX ≈ 0.26 m), padded
  /// The bare robot radius: a robot already inside the padded zone may still move as long as it
  /// keeps this plus one cell from every lethal cell. 0 = the footprint radius.
  double robot_radius_m = 0;
  double obstacle_range_m = 4.0;  // scans mark obstacles up to here
  double raytrace_range_m = 5.0;  // and clear up to here
  bool unknown_is_free = true;    // the planner may cross unknown space (optimistic)
};

const ParamGroup<CostmapParams>& costmapParamGroup();

/// Inflated cost of a cell at distance d (m) from the nearest lethal cell.
uint8_t inflatedCost(double d, const CostmapParams& p);

class Costmap {
 public:
  Costmap() = default;
  /// Sizes the costmap like `grid` and takes its occupied cells as the static layer.
  void setStatic(const OccupancyGrid& grid, const CostmapParams& p);
  /// Obstacle layer: marks the cells scan beams end in, clears the cells they cross.
  void updateObstacles(const Scan& scan, const loc::Pose2D& sensor);
  /// Recomputes the inflated costs from both layers.
  void inflate();

  uint8_t cost(int cx, int cy) const {
    return cx < 0 || cy < 0 || cx >= w_ || cy >= h_ ? kLethalCost
                                                    : cost_[static_cast<size_t>(cy) * w_ + cx];
  }
  uint8_t costAt(cv::Point2d world) const;
  /// Distance from the cell to the nearest lethal cell, m (after inflate()); 0 outside.
  double distanceAt(cv::Point2d world) const;
  cv::Point cellOf(cv::Point2d w) const;
  cv::Point2d centreOf(cv::Point c) const;
  int width() const { return w_; }
  int height() const { return h_; }
  double resolution() const { return res_; }
  cv::Point2d origin() const { return origin_; }
  const CostmapParams& params() const { return p_; }
  const std::vector<uint8_t>& costs() const { return cost_; }

 private:
  CostmapParams p_;
  int w_ = 0, h_ = 0;
  double res_ = 0.05;
  cv::Point2d origin_;
  std::vector<uint8_t> static_, marks_, unknown_, cost_;
  std::vector<float> dist_;
};

}  // namespace waymark::map
