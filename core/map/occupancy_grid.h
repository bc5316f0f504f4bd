// Occupancy grid with log-odds updates from laser scans (ray traversal, hit and miss
// probabilities, max-range readings clear without marking), growing as scans reach past its
// edge; saved and loaded as a ROS map_server pair (YAML + PGM).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "common/params.h"
#include "common/status.h"
#include "loc/pose_from_codes.h"

namespace waymark::map {

struct GridParams {
  double resolution_m = 0.05;         // cell side
  double p_hit = 0.7;                 // occupancy probability of a cell a beam ends in
  double p_miss = 0.4;                // … of a cell a beam passes through
  double p_min = 0.12, p_max = 0.97;  // clamps (keeps the map able to change its mind)
  double max_range_m = 5.6;  // readings at or beyond this (or 0) clear up to it, mark nothing
  double occupied_thresh = 0.65, free_thresh = 0.25;  // for classification and map files
};

const ParamGroup<GridParams>& gridParamGroup();

/// A laser scan in the sensor frame (angles counter-clockwise, 0 straight ahead).
struct Scan {
  double angle_min = 0, angle_increment = 0;
  std::vector<float> ranges_m;  // NaN or 0 = no return
};

/// Grid cells from a to b inclusive, 8-connected (Bresenham), in order.
std::vector<cv::Point> lineCells(cv::Point a, cv::Point b);

enum class CellState : uint8_t { kUnknown, kFree, kOccupied };

class OccupancyGrid {
 public:
  explicit OccupancyGrid(GridParams p = {}, cv::Point2d origin = {0, 0}, int width = 1,
                         int height = 1);

  /// Integrates a scan taken by a sensor at `sensor` (world frame pose of the sensor).
  void integrate(const Scan& scan, const loc::Pose2D& sensor);
  /// Cells crossed by the segment from a to b (world, m), in order, Bresenham on the grid.
  std::vector<cv::Point> traverse(cv::Point2d a, cv::Point2d b) const;

  double probability(int cx, int cy) const;  // 0.5 outside or unknown
  CellState state(int cx, int cy) const;
  bool inside(int cx, int cy) const { return cx >= 0 && cy >= 0 && cx < width_ && cy < height_; }
  cv::Point cellOf(cv::Point2d world) const;
  cv::Point2d centreOf(cv::Point cell) const;

  int width() const { return width_; }
  int height() const { return height_; }
  double resolution() const { return p_.resolution_m; }
  cv::Point2d origin() const { return origin_; }  // world position of cell (0,0)'s lower corner
  const GridParams& params() const { return p_; }
  /// New probabilities, clamps and thresholds for the scans from now on (not the resolution: a
  /// grid of another resolution is another grid).
  void setParams(GridParams p) {
    p.resolution_m = p_.resolution_m;
    p_ = p;
  }
  const std::vector<float>& logOdds() const { return lo_; }
  /// Sets a cell's probability directly (maps loaded from files, tests).
  void setProbability(int cx, int cy, double p);

  /// ROS map_server: PGM (row 0 = top = highest y) + YAML (image, resolution, origin, negate,
  /// occupied_thresh, free_thresh). `path` is the YAML path; the PGM goes beside it.
  Status save(const std::string& yaml_path) const;
  static Status load(const std::string& yaml_path, OccupancyGrid& out);

 private:
  void ensure(cv::Point2d world);
  double toLogOdds(double p) const;

  GridParams p_;
  cv::Point2d origin_;
  int width_, height_;
  std::vector<float> lo_;  // log-odds, 0 = unknown
  std::vector<uint8_t> seen_;
};

}  // namespace waymark::map
