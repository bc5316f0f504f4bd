#include "console/navigation_service.h"

#include <cmath>

#include "bus/topics.h"
#include "common/stats.h"
#include "sim/sim_nav.h"

namespace waymark::console {

void NavigationService::configure(plan::NavigatorParams p, cv::Rect2d bounds,
                                  double robot_radius_m) {
  std::lock_guard<std::mutex> lk(mu_);
  bounds_ = bounds;
  robot_radius_m_ = robot_radius_m;
  p.costmap.footprint_radius_m = robot_radius_m + sim::kFootprintPadding;
  p.costmap.robot_radius_m = robot_radius_m;
  nav_ = std::make_unique<plan::Navigator>(p, bounds);
  plans_ = 0;
}

void NavigationService::setGoal(cv::Point2d goal, std::optional<double> yaw) {
  std::lock_guard<std::mutex> lk(mu_);
  if (!nav_) return;
  nav_->setGoal(goal, yaw);
  goal_ = goal;
}

bool NavigationService::cancel(const std::string& why) {
  std::lock_guard<std::mutex> lk(mu_);
  if (!nav_ || nav_->state() != plan::NavState::kActive) return false;
  nav_->cancel(why);
  return true;
}

plan::NavState NavigationService::state() const {
  std::lock_guard<std::mutex> lk(mu_);
  return nav_ ? nav_->state() : plan::NavState::kIdle;
}

void NavigationService::setRobotRadius(double r) {
  std::lock_guard<std::mutex> lk(mu_);
  robot_radius_m_ = r;
  if (nav_) nav_->setFootprint(r + sim::kFootprintPadding, r);
}

double NavigationService::robotRadius() const {
  std::lock_guard<std::mutex> lk(mu_);
  return robot_radius_m_;
}

cv::Rect2d NavigationService::bounds() const {
  std::lock_guard<std::mutex> lk(mu_);
  return bounds_;
}

void NavigationService::addScan(const map::Scan& scan, const loc::Pose2D& sensor) {
  std::optional<bus::MapUpdate> update;
  {
    std::lock_guard<std::mutex> lk(mu_);
    if (!nav_) return;
    nav_->addScan(scan, sensor);
    const double now = steadySeconds();
    if (now - last_map_s_ >= 2.0 && bus_.wanted(bus::kMapTopic)) {
      last_map_s_ = now;
      update = bus::MapUpdate{nav_->grid()};
    }
  }
  if (update) bus_.publish(bus::kMapTopic, bus::wallNs(steadySeconds()), std::move(*update));
}

std::optional<plan::NavCommand> NavigationService::update(
    double now, const loc::Pose2D& pose, double v, double w,
    const std::function<void(const plan::NavCommand&)>& send) {
  std::lock_guard<std::mutex> lk(mu_);
  if (!nav_ || nav_->state() != plan::NavState::kActive) return std::nullopt;
  const plan::NavCommand cmd = nav_->update(now, pose, v, w);
  send(cmd);
  if (nav_->planTimesMs().size() != plans_) {
    plans_ = nav_->planTimesMs().size();
    bus_.publish(bus::kPlanTopic, bus::wallNs(now), bus::PlanUpdate{nav_->lastPlan().path});
  }
  return cmd;
}

plan::NavigatorParams NavigationService::params() const {
  std::lock_guard<std::mutex> lk(mu_);
  return nav_ ? nav_->params() : plan::NavigatorParams{};
}

void NavigationService::setParams(const plan::NavigatorParams& p) {
  std::lock_guard<std::mutex> lk(mu_);
  if (nav_) nav_->setParams(p);
}

void NavigationService::fill(map::MapScene& m) const {
  std::lock_guard<std::mutex> lk(mu_);
  m.bounds = bounds_;
  m.robot_radius_m = robot_radius_m_;
  if (!nav_) return;
  const map::OccupancyGrid& g = nav_->grid();
  m.grid_origin = g.origin();
  m.resolution_m = g.resolution();
  m.grid.create(g.height(), g.width(), CV_8U);
  for (int y = 0; y < g.height(); ++y) {
    uint8_t* row = m.grid.ptr<uint8_t>(y);
    for (int x = 0; x < g.width(); ++x) {
      row[x] = g.state(x, y) == map::CellState::kUnknown
                   ? 255
                   : static_cast<uint8_t>(std::lround(g.probability(x, y) * 254));
    }
  }
  if (nav_->state() == plan::NavState::kActive) {
    m.path = nav_->lastPlan().path;
    m.goal = goal_;
  }
  m.nav_state = nav_->state();
}

}  // namespace waymark::console
