// Go-to-goal: the occupancy grid from laser scans at the robot's pose, the costmap, Dijkstra
// (re-planned on a period and whenever the path runs into a lethal cell) and DWA, as one object
// a mission loop feeds with poses and scans and asks for velocity commands. No devices here: the
// caller sends the commands (VEL/RVEL through the robot client, or a simulated robot).
#pragma once

#include <optional>

#include "map/costmap.h"
#include "map/occupancy_grid.h"
#include "plan/dijkstra.h"
#include "plan/dwa.h"

namespace waymark::plan {

struct NavigatorParams {
  map::GridParams grid;
  map::CostmapParams costmap;
  PlannerParams planner;
  DwaParams dwa;
  double replan_period_s = 1.0;
};

enum class NavState { kIdle, kActive, kReached, kFailed, kStopped };
const char* navStateName(NavState s);

struct NavCommand {
  double v = 0, w = 0;
  NavState state = NavState::kIdle;
  std::string reason;  // why it failed or stopped
};

class Navigator {
 public:
  explicit Navigator(NavigatorParams p = {}, cv::Rect2d area = {-1, -1, 2, 2});

  void setGoal(cv::Point2d goal, std::optional<double> yaw = std::nullopt);
  void cancel(const std::string& why);  // e-stop, link loss, operator: stops and stays stopped
  /// The robot's footprint for the costmap (the robot model's radius, padded, and bare), m.
  /// Applies from the next control cycle.
  void setFootprint(double footprint_radius_m, double robot_radius_m);
  const NavigatorParams& params() const { return p_; }
  /// New tunables: the costmap, planner and DWA from the next control cycle (a plan under way is
  /// made again). A new grid resolution starts the map again (the laser fills it in seconds);
  /// the grid's other rows apply to the scans from now on.
  void setParams(const NavigatorParams& p);
  /// A laser scan taken with the sensor at `sensor` (world frame).
  void addScan(const map::Scan& scan, const loc::Pose2D& sensor);
  /// One control cycle at time t with the robot's pose and velocities.
  NavCommand update(double t, const loc::Pose2D& pose, double v, double w);

  const map::OccupancyGrid& grid() const { return grid_; }
  const map::Costmap& costmap() const { return costmap_; }
  const PlanResult& lastPlan() const { return plan_; }
  const DwaOutput& lastDwa() const { return dwa_out_; }
  NavState state() const { return state_; }
  std::vector<double> planTimesMs() const { return plan_ms_; }
  std::vector<double> dwaTimesMs() const { return dwa_ms_; }

 private:
  bool pathBlocked() const;

  NavigatorParams p_;
  map::OccupancyGrid grid_;
  map::Costmap costmap_;
  DwaPlanner dwa_;
  PlanResult plan_;
  DwaOutput dwa_out_;
  NavState state_ = NavState::kIdle;
  cv::Point2d goal_;
  std::optional<double> goal_yaw_;
  double last_plan_t_ = -1e9;
  bool costmap_dirty_ = true;
  std::string reason_;
  std::vector<double> plan_ms_, dwa_ms_;
};

}  // namespace waymark::plan
