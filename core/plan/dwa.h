// Local planner: the Dynamic Window Approach. Velocity pairs are sampled in the window the
// acceleration limits allow within one control period, each rolled out over the horizon, and
// scored by small scorer pieces — distance to the global path, progress to a local goal on it,
// obstacle cost, oscillation — each with its weight; trajectories through lethal or inscribed
// cells are never chosen. With none left: recovery (rotate in place, then back up).
#pragma once

#include <memory>
#include <vector>

#include "common/params.h"
#include "loc/pose_from_codes.h"
#include "map/costmap.h"

namespace waymark::plan {

struct DwaParams {
  double max_vel_mps = 0.6, min_vel_mps = 0.0;
  double max_rot_radps = 1.5;
  double acc_vel_mps2 = 1.0, acc_rot_radps2 = 3.0;
  double controller_dt_s = 0.1;  // one cycle (10 Hz)
  double sim_time_s = 1.5, sim_dt_s = 0.1;
  int vel_samples = 7, rot_samples = 21;
  /// Scorer weights; path and goal distances count in costmap cells (base_local_planner's
  /// path_distance_bias 32, goal_distance_bias 24, occdist_scale 0.01).
  double path_weight = 32, goal_weight = 24, obstacle_weight = 0.01, oscillation_weight = 5;
  double lookahead_m = 1.0;  // local goal: this far along the path
  double xy_goal_tolerance_m = 0.15, yaw_goal_tolerance_rad = 0.25;
};

const ParamGroup<DwaParams>& dwaParamGroup();

struct Trajectory {
  double v = 0, w = 0;
  std::vector<loc::Pose2D> poses;
  double cost = 0;
  bool valid = true;
};

struct DwaInput {
  loc::Pose2D pose;
  double v = 0, w = 0;            // current velocities
  std::vector<cv::Point2d> path;  // global path, start → goal
  cv::Point2d goal;
  bool has_goal_yaw = false;
  double goal_yaw = 0;
};

struct DwaOutput {
  double v = 0, w = 0;
  bool goal_reached = false;
  bool recovering = false;  // no valid sample: rotating in place or backing up
  bool stuck = false;       // not even recovery is possible
  Trajectory best;
  std::vector<Trajectory> samples;  // every rolled-out sample (valid and rejected)
  double cycle_ms = 0;
};

/// One scoring piece of the DWA cost: returns a cost ≥ 0, or < 0 to reject the trajectory.
class TrajectoryScorer {
 public:
  virtual ~TrajectoryScorer() = default;
  virtual double score(const Trajectory& t) const = 0;
  double weight = 1;
};

class DwaPlanner {
 public:
  explicit DwaPlanner(DwaParams p = {}) : p_(p) {}
  DwaOutput step(const map::Costmap& cm, const DwaInput& in);
  const DwaParams& params() const { return p_; }
  void setParams(const DwaParams& p) { p_ = p; }

 private:
  /// The dynamic window's samples, each rolled out and scored, into out.samples; the best valid
  /// one into out.best, and its cost (infinite when none is valid).
  double searchWindow(const map::Costmap& cm, const DwaInput& in, DwaOutput& out) const;
  DwaParams p_;
  double last_w_ = 0;
  int recovery_ticks_ = 0;
  int spin_ticks_ = 0;      // consecutive cycles turning on the spot
  int hopeless_ticks_ = 0;  // cycles in recovery with no way to back up
};

/// Rolls out constant (v, w) from `start` over the horizon.
Trajectory rollout(const loc::Pose2D& start, double v, double w, const DwaParams& p);

}  // namespace waymark::plan
