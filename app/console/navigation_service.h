// The navigation service: the laser's occupancy grid, the costmap, Dijkstra and DWA (core's
// plan::Navigator) behind their own lock, with the goal and the robot's footprint. It decides
// motion; the console sends it through the robot link.
#pragma once

#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "bus/bus.h"
#include "map/map_scene.h"
#include "plan/navigator.h"

namespace waymark::console {

class NavigationService {
 public:
  /// The grid goes on the bus every 2 s while scans come (/map), a new plan when there is one
  /// (/plan).
  explicit NavigationService(bus::Bus& bus) : bus_(bus) {}
  /// A new navigator over `bounds` (the map grows as the laser sees more) for a robot of
  /// `robot_radius_m` (the footprint is padded).
  void configure(plan::NavigatorParams p, cv::Rect2d bounds, double robot_radius_m);
  void setGoal(cv::Point2d goal, std::optional<double> yaw_rad = std::nullopt);
  /// Stops a navigation under way; false when none was.
  bool cancel(const std::string& why);
  plan::NavState state() const;
  /// The connected robot's own radius.
  void setRobotRadius(double radius_m);
  double robotRadius() const;
  cv::Rect2d bounds() const;
  void addScan(const map::Scan& scan, const loc::Pose2D& sensor);
  /// One control cycle while a goal is active (nullopt otherwise). `send` carries the command
  /// out under the service's lock, so that a cancel cannot fall between the decision and the
  /// wire (a velocity sent after a STOP would keep the robot going).
  std::optional<plan::NavCommand> update(double now, const loc::Pose2D& pose, double v, double w,
                                         const std::function<void(const plan::NavCommand&)>& send);
  plan::NavigatorParams params() const;
  void setParams(const plan::NavigatorParams& p);
  /// The grid as the map view draws it, the plan, the goal and the state.
  void fill(map::MapScene& m) const;

 private:
  bus::Bus& bus_;
  mutable std::mutex mu_;
  std::unique_ptr<plan::Navigator> nav_;
  double last_map_s_ = -1e9;
  size_t plans_ = 0;  // the plans published
  cv::Rect2d bounds_{-5, -5, 10, 10};
  double robot_radius_m_ = 0.26;
  std::optional<cv::Point2d> goal_;
};

}  // namespace waymark::console
