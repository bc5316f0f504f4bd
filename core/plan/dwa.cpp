#include "plan/dwa.h"

#include <chrono>
#include <cmath>
#include <limits>

namespace waymark::plan {

const ParamGroup<DwaParams>& dwaParamGroup() {
  using P = DwaParams;
  static const ParamGroup<P> g{
      "dwa",
      "Local planner (DWA)",
      {paramField(&P::max_vel_mps,
                  {"max_vel_mps", "Max speed", "m/s", 0.05, 3, 0.05, "Typical 0.6."}),
       paramField(&P::min_vel_mps, {"min_vel_mps", "Min speed", "m/s", -1, 1, 0.05,
                                    "Negative allows reversing. Typical 0."}),
       paramField(&P::max_rot_radps,
                  {"max_rot_radps", "Max turn rate", "rad/s", 0.1, 6, 0.05, "Typical 1.5."}),
       paramField(&P::acc_vel_mps2,
                  {"acc_vel_mps2", "Acceleration", "m/s2", 0.05, 10, 0.05, "Typical 1."}),
       paramField(&P::acc_rot_radps2,
                  {"acc_rot_radps2", "Turn acceleration", "rad/s2", 0.1, 20, 0.1, "Typical 3."}),
       paramField(&P::controller_dt_s,
                  {"controller_dt_s", "Cycle", "s", 0.02, 0.5, 0.01, "10-20 Hz: 0.1-0.05."}),
       paramField(&P::sim_time_s,
                  {"sim_time_s", "Horizon", "s", 0.3, 5, 0.1, "Roll-out length. Typical 1.5."}),
       paramField(&P::sim_dt_s,
                  {"sim_dt_s", "Roll-out step", "s", 0.02, 0.5, 0.01, "Typical 0.1."}),
       paramField(&P::vel_samples, {"vel_samples", "Speed samples", "", 1, 40, 1, "Typical 7."}),
       paramField(&P::rot_samples, {"rot_samples", "Turn samples", "", 1, 80, 1, "Typical 21."}),
       paramField(&P::path_weight, {"path_weight", "Path weight", "", 0, 200, 0.5,
                                    "Per cell from the global path. ROS 32."}),
       paramField(&P::goal_weight, {"goal_weight", "Goal weight", "", 0, 200, 0.5,
                                    "Per cell from the local goal. ROS 24."}),
       paramField(&P::obstacle_weight, {"obstacle_weight", "Obstacle weight", "", 0, 10, 0.005,
                                        "Per unit of inflated cost. ROS 0.01."}),
       paramField(&P::oscillation_weight,
                  {"oscillation_weight", "Oscillation weight", "", 0, 100, 0.5,
                   "Cost of reversing the turn direction. Typical 5."}),
       paramField(&P::lookahead_m, {"lookahead_m", "Lookahead", "m", 0.2, 5, 0.1,
                                    "Local goal distance along the path."}),
       paramField(&P::xy_goal_tolerance_m,
                  {"xy_goal_tolerance_m", "Goal tolerance", "m", 0.02, 1, 0.01, "Typical 0.15."}),
       paramField(&P::yaw_goal_tolerance_rad, {"yaw_goal_tolerance_rad", "Heading tolerance", "rad",
                                               0.02, 3.2, 0.01, "Typical 0.25."})}};
  return g;
}

namespace {

double pointToPath(const cv::Point2d& q, const std::vector<cv::Point2d>& path) {
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i + 1 < path.size(); ++i) {
    const cv::Point2d ab = path[i + 1] - path[i];
    const double l2 = ab.dot(ab);
    const double t = l2 > 0 ? std::clamp((q - path[i]).dot(ab) / l2, 0.0, 1.0) : 0.0;
    best = std::min(best, cv::norm(q - (path[i] + ab * t)));
  }
  if (path.size() == 1) best = cv::norm(q - path[0]);
  return best;
}

// The point `ahead` metres along the path past the point closest to q.
cv::Point2d localGoal(const cv::Point2d& q, const std::vector<cv::Point2d>& path, double ahead) {
  size_t seg = 0;
  double best = std::numeric_limits<double>::infinity(), best_t = 0;
  for (size_t i = 0; i + 1 < path.size(); ++i) {
    const cv::Point2d ab = path[i + 1] - path[i];
    const double l2 = ab.dot(ab);
    const double t = l2 > 0 ? std::clamp((q - path[i]).dot(ab) / l2, 0.0, 1.0) : 0.0;
    const double d = cv::norm(q - (path[i] + ab * t));
    if (d < best) {
      best = d;
      seg = i;
      best_t = t;
    }
  }
  cv::Point2d p = path[seg] + (path[seg + 1] - path[seg]) * best_t;
  double left = ahead;
  for (size_t i = seg; i + 1 < path.size(); ++i) {
    const cv::Point2d next = path[i + 1];
    const double d = cv::norm(next - p);
    if (d >= left) return p + (next - p) * (left / d);
    left -= d;
    p = next;
  }
  return path.back();
}

// Rejects trajectories that enter the inscribed zone — unless the robot already stands in it;
// then it may move on while it keeps its bare radius plus a cell from every lethal cell (getting
// at most a cell closer than it is), and below that only without getting any closer.
class ObstacleScorer : public TrajectoryScorer {
 public:
  ObstacleScorer(const map::Costmap& cm, double here_m) : cm_(cm), here_m_(here_m) {}
  double score(const Trajectory& t) const override {
    double worst = 0;
    const double inscribed = cm_.params().footprint_radius_m;
    for (const auto& q : t.poses) {
      const uint8_t c = cm_.costAt({q.x, q.y});
      if (c == map::kUnknownCost) continue;
      if (c == map::kLethalCost) return -1;
      if (c >= map::kInscribedCost) {
        const double d = cm_.distanceAt({q.x, q.y});
        const double bare =
            cm_.params().robot_radius_m > 0 ? cm_.params().robot_radius_m : inscribed;
        // Closer than the bare radius plus a cell: never closer than now; otherwise at most a
        // cell closer than now.
        if (here_m_ > inscribed || (d < bare + cm_.resolution() && d < here_m_ - 1e-6) ||
            d < here_m_ - cm_.resolution())
          return -1;
      }
      worst = std::max<double>(worst, c);
    }
    return worst;
  }

 private:
  const map::Costmap& cm_;
  double here_m_;
};

// Distances are scored in costmap cells, as base_local_planner does, so the ROS weights
// (path 32, goal 24, obstacle 0.01) keep their meaning.
class PathDistanceScorer : public TrajectoryScorer {
 public:
  PathDistanceScorer(const std::vector<cv::Point2d>& path, double res) : path_(path), res_(res) {}
  double score(const Trajectory& t) const override {
    const auto& e = t.poses.back();
    return pointToPath({e.x, e.y}, path_) / res_;
  }

 private:
  const std::vector<cv::Point2d>& path_;
  double res_;
};

class GoalDistanceScorer : public TrajectoryScorer {
 public:
  GoalDistanceScorer(cv::Point2d goal, double res) : goal_(goal), res_(res) {}
  double score(const Trajectory& t) const override {
    const auto& e = t.poses.back();
    return cv::norm(cv::Point2d(e.x, e.y) - goal_) / res_;
  }

 private:
  cv::Point2d goal_;
  double res_;
};

class OscillationScorer : public TrajectoryScorer {
 public:
  explicit OscillationScorer(double last_w) : last_w_(last_w) {}
  double score(const Trajectory& t) const override {
    return (last_w_ * t.w < 0 && std::abs(t.w) > 0.1) ? 1.0 : 0.0;
  }

 private:
  double last_w_;
};

}  // namespace

Trajectory rollout(const loc::Pose2D& start, double v, double w, const DwaParams& p) {
  Trajectory t;
  t.v = v;
  t.w = w;
  loc::Pose2D q = start;
  const int n = std::max(1, static_cast<int>(std::lround(p.sim_time_s / p.sim_dt_s)));
  for (int i = 0; i < n; ++i) {
    q.x += v * p.sim_dt_s * std::cos(q.yaw + w * p.sim_dt_s / 2);
    q.y += v * p.sim_dt_s * std::sin(q.yaw + w * p.sim_dt_s / 2);
    q.yaw += w * p.sim_dt_s;
    t.poses.push_back(q);
  }
  return t;
}

double DwaPlanner::searchWindow(const map::Costmap& cm, const DwaInput& in, DwaOutput& out) const {
  // The dynamic window: what the accelerations allow within one control period.
  const cv::Point2d me(in.pose.x, in.pose.y);
  const double v_lo = std::max(p_.min_vel_mps, in.v - p_.acc_vel_mps2 * p_.controller_dt_s);
  const double v_hi = std::min(p_.max_vel_mps, in.v + p_.acc_vel_mps2 * p_.controller_dt_s);
  const double w_lo = std::max(-p_.max_rot_radps, in.w - p_.acc_rot_radps2 * p_.controller_dt_s);
  const double w_hi = std::min(p_.max_rot_radps, in.w + p_.acc_rot_radps2 * p_.controller_dt_s);
  ObstacleScorer obstacle(cm, cm.distanceAt(me));
  PathDistanceScorer path(in.path, cm.resolution());
  GoalDistanceScorer goal(localGoal(me, in.path, p_.lookahead_m), cm.resolution());
  OscillationScorer osc(last_w_);
  obstacle.weight = p_.obstacle_weight;
  path.weight = p_.path_weight;
  goal.weight = p_.goal_weight;
  osc.weight = p_.oscillation_weight;
  const TrajectoryScorer* scorers[] = {&obstacle, &path, &goal, &osc};
  double best = std::numeric_limits<double>::infinity();
  const int nv = std::max(1, p_.vel_samples), nw = std::max(1, p_.rot_samples);
  for (int i = 0; i < nv; ++i)
    for (int j = 0; j < nw; ++j) {
      const double v = nv == 1 ? v_hi : v_lo + (v_hi - v_lo) * i / (nv - 1);
      const double w = nw == 1 ? 0 : w_lo + (w_hi - w_lo) * j / (nw - 1);
      Trajectory t = rollout(in.pose, v, w, p_);
      for (const TrajectoryScorer* s : scorers) {
        const double c = s->score(t);
        if (c < 0) {
          t.valid = false;
          break;
        }
        t.cost += s->weight * c;
      }
      if (t.valid && t.cost < best) {
        best = t.cost;
        out.best = t;
      }
      out.samples.push_back(std::move(t));
    }
  return best;
}

DwaOutput DwaPlanner::step(const map::Costmap& cm, const DwaInput& in) {
  const auto t0 = std::chrono::steady_clock::now();
  DwaOutput out;
  auto done = [&]() {
    out.cycle_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    last_w_ = out.w;
    return out;
  };
  const cv::Point2d me(in.pose.x, in.pose.y);
  if (cv::norm(me - in.goal) <= p_.xy_goal_tolerance_m) {
    const double err = std::remainder(in.goal_yaw - in.pose.yaw, 2 * M_PI);
    if (!in.has_goal_yaw || std::abs(err) <= p_.yaw_goal_tolerance_rad) {
      out.goal_reached = true;
      return done();
    }
    out.w = std::clamp(2.0 * err, -p_.max_rot_radps, p_.max_rot_radps);
    return done();
  }
  if (in.path.empty()) {
    out.stuck = true;
    return done();
  }
  const double best = searchWindow(cm, in, out);
  // Turning on the spot for long (a local minimum: every forward sample is worse or unsafe)
  // counts as stuck too, and goes to recovery.
  spin_ticks_ = std::isfinite(best) && std::abs(out.best.v) < 0.01 ? spin_ticks_ + 1 : 0;
  const bool spinning = spin_ticks_ > static_cast<int>(4.0 / p_.controller_dt_s);
  if (std::isfinite(best) && !spinning &&
      (std::abs(out.best.v) > 1e-3 || std::abs(out.best.w) > 1e-3)) {
    out.v = out.best.v;
    out.w = out.best.w;
    recovery_ticks_ = 0;
    hopeless_ticks_ = 0;
    return done();
  }
  if (spinning && recovery_ticks_ < 30) recovery_ticks_ = 30;  // skip straight to backing up
  // Recovery: rotate in place towards the local goal (a round robot sweeps no new floor when it
  // turns on the spot); after a while without progress, back up if that is clear.
  out.recovering = true;
  ++recovery_ticks_;
  const cv::Point2d lg = localGoal(me, in.path, p_.lookahead_m);
  const double err = std::remainder(std::atan2(lg.y - me.y, lg.x - me.x) - in.pose.yaw, 2 * M_PI);
  const double w = std::copysign(std::min(p_.max_rot_radps, std::max(0.4, std::abs(err))), err);
  if (recovery_ticks_ < 30) {
    out.w = w;
    return done();
  }
  // Backing up: the laser does not see behind the robot, so only into cells known to be free.
  const ObstacleScorer obstacle(cm, cm.distanceAt(me));
  bool known_free = obstacle.score(rollout(in.pose, -0.1, 0, p_)) >= 0;
  for (const auto& q : rollout(in.pose, -0.1, 0, p_).poses)
    known_free = known_free && cm.costAt({q.x, q.y}) != map::kUnknownCost;
  if (known_free) {
    out.v = -0.1;
    if (recovery_ticks_ > 45) {
      recovery_ticks_ = 0;
      spin_ticks_ = 0;
    }
    return done();
  }
  // Cannot back up either: keep turning (a round robot can always turn on the spot) and let the
  // map and the global plan change; give up only after a long time without a way out.
  spin_ticks_ = 0;
  recovery_ticks_ = 0;
  if (++hopeless_ticks_ > static_cast<int>(30.0 / p_.controller_dt_s)) {
    out.stuck = true;
    return done();
  }
  out.w = w;
  return done();
}

}  // namespace waymark::plan
