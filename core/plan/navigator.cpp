#include "plan/navigator.h"

#include <cmath>

namespace waymark::plan {

const char* navStateName(NavState s) {
  switch (s) {
    case NavState::kIdle:
      return "idle";
    case NavState::kActive:
      return "active";
    case NavState::kReached:
      return "reached";
    case NavState::kFailed:
      return "failed";
    case NavState::kStopped:
      return "stopped";
  }
  return "?";
}

Navigator::Navigator(NavigatorParams p, cv::Rect2d area)
    : p_(p),
      grid_(p.grid, {area.x, area.y}, static_cast<int>(std::ceil(area.width / p.grid.resolution_m)),
            static_cast<int>(std::ceil(area.height / p.grid.resolution_m))),
      dwa_(p.dwa) {
  costmap_.setStatic(grid_, p_.costmap);
  costmap_.inflate();
}

void Navigator::setGoal(cv::Point2d goal, std::optional<double> yaw) {
  goal_ = goal;
  goal_yaw_ = yaw;
  state_ = NavState::kActive;
  last_plan_t_ = -1e9;
  reason_.clear();
}

void Navigator::cancel(const std::string& why) {
  if (state_ == NavState::kActive) state_ = NavState::kStopped;
  reason_ = why;
}

void Navigator::setFootprint(double footprint_radius_m, double robot_radius_m) {
  p_.costmap.footprint_radius_m = footprint_radius_m;
  p_.costmap.robot_radius_m = robot_radius_m;
  costmap_.setStatic(grid_, p_.costmap);
  costmap_dirty_ = true;
}

void Navigator::setParams(const NavigatorParams& p) {
  const bool regrid = p.grid.resolution_m != p_.grid.resolution_m;
  // The footprint is the robot model's (setFootprint), not a tunable of the table.
  const double footprint = p_.costmap.footprint_radius_m, radius = p_.costmap.robot_radius_m;
  p_ = p;
  p_.costmap.footprint_radius_m = footprint;
  p_.costmap.robot_radius_m = radius;
  if (regrid) {
    const cv::Point2d o = grid_.origin();
    const double w = grid_.width() * grid_.resolution(), h = grid_.height() * grid_.resolution();
    grid_ = map::OccupancyGrid(p_.grid, o, static_cast<int>(std::ceil(w / p_.grid.resolution_m)),
                               static_cast<int>(std::ceil(h / p_.grid.resolution_m)));
  } else {
    grid_.setParams(p_.grid);
  }
  dwa_.setParams(p_.dwa);
  costmap_.setStatic(grid_, p_.costmap);
  costmap_dirty_ = true;
  last_plan_t_ = -1e9;
}

void Navigator::addScan(const map::Scan& scan, const loc::Pose2D& sensor) {
  grid_.integrate(scan, sensor);
  costmap_.setStatic(grid_, p_.costmap);  // resizes with the grid; keeps the marks otherwise
  costmap_.updateObstacles(scan, sensor);
  costmap_dirty_ = true;
}

bool Navigator::pathBlocked() const {
  for (size_t i = 0; i + 1 < plan_.path.size(); ++i)
    if (!lineOfSight(costmap_, plan_.path[i], plan_.path[i + 1])) return true;
  return false;
}

NavCommand Navigator::update(double t, const loc::Pose2D& pose, double v, double w) {
  NavCommand cmd;
  cmd.state = state_;
  cmd.reason = reason_;
  if (state_ != NavState::kActive) return cmd;
  if (costmap_dirty_) {
    costmap_.inflate();
    costmap_dirty_ = false;
  }
  if (t - last_plan_t_ >= p_.replan_period_s || plan_.path.empty() || pathBlocked()) {
    plan_ = planDijkstra(costmap_, {pose.x, pose.y}, goal_, p_.planner);
    plan_ms_.push_back(plan_.plan_ms);
    last_plan_t_ = t;
    if (!plan_.status) {
      state_ = NavState::kFailed;
      reason_ = plan_.status.message();
      cmd.state = state_;
      cmd.reason = reason_;
      return cmd;
    }
  }
  DwaInput in;
  in.pose = pose;
  in.v = v;
  in.w = w;
  in.path = plan_.path;
  in.goal = goal_;
  in.has_goal_yaw = goal_yaw_.has_value();
  in.goal_yaw = goal_yaw_.value_or(0);
  dwa_out_ = dwa_.step(costmap_, in);
  dwa_ms_.push_back(dwa_out_.cycle_ms);
  if (dwa_out_.goal_reached) {
    state_ = NavState::kReached;
  } else if (dwa_out_.stuck) {
    state_ = NavState::kFailed;
    reason_ = "stuck: no safe motion";
  }
  cmd.v = dwa_out_.v;
  cmd.w = dwa_out_.w;
  cmd.state = state_;
  cmd.reason = reason_;
  if (state_ != NavState::kActive) cmd.v = cmd.w = 0;
  return cmd;
}

}  // namespace waymark::plan
