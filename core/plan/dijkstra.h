// Global planner: Dijkstra on the costmap (8-connected, from the goal to the start, as navfn),
// the potential field kept for display, the path by steepest descent on the potential, then
// smoothed by line-of-sight shortcuts through cells below the inscribed cost.
#pragma once

#include <vector>

#include "common/params.h"
#include "common/status.h"
#include "map/costmap.h"

namespace waymark::plan {

struct PlannerParams {
  double neutral_cost = 50;   // cost of a step through free space (navfn's COST_NEUTRAL)
  double cost_factor = 0.8;   // weight of the cell's inflated cost on top
  bool allow_unknown = true;  // plan through unknown cells (costed as free)
  bool smooth = true;         // shortcut the staircase path where the line of sight is clear
};

const ParamGroup<PlannerParams>& plannerParamGroup();

struct PlanResult {
  Status status;
  std::vector<cv::Point2d> path;  // world frame, start → goal
  std::vector<float> potential;   // per cell, +inf where unreached (row-major, costmap layout)
  double length_m = 0;
  int expanded = 0;
  double plan_ms = 0;
};

PlanResult planDijkstra(const map::Costmap& cm, cv::Point2d start, cv::Point2d goal,
                        const PlannerParams& p);

/// True when the straight segment a→b stays in cells below the inscribed cost.
bool lineOfSight(const map::Costmap& cm, cv::Point2d a, cv::Point2d b);

}  // namespace waymark::plan
