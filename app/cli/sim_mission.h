// A navigation run in the simulator (laser map, Dijkstra, DWA), shared by navigate, map, bench-nav
// and record: the robot drives to a goal and on through further goals.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "cli/cli_common.h"
#include "loc/landmark.h"
#include "plan/navigator.h"
#include "sim/simulation.h"

namespace waymark::cli {

struct MissionResult {
  bool reached = false;
  std::string outcome;
  double time_s = 0, travelled_m = 0, min_clearance_m = 1e9;
  int collisions = 0;
  std::vector<double> plan_ms, dwa_ms;
  double map_agreement = 0;
  long observed_cells = 0;
};

struct MissionOptions {
  double timeout_s = 120;
  bool drop_box = false;  // a box appears on the path after the first plan
  uint64_t seed = 1;
  std::vector<cv::Point2d> then;  // further goals visited after the first (map building)
  std::string save_map;           // map_server YAML path written at the end
  /// Called every 10 ms step before the simulation advances, with the laser scan the navigator
  /// took this step (every 100 ms) or nullptr; returning false ends the run ("stopped").
  std::function<bool(double t, sim::Simulation&, const plan::Navigator&, const map::Scan*)> on_step;
};

MissionResult runMission(sim::World world, cv::Point2d start, double start_yaw, cv::Point2d goal,
                         std::optional<double> goal_yaw, const MissionOptions& o);

/// A lawnmower over the world's bounds, its lanes `step` apart (the first 0.8 m in from the
/// bounds), goals kept clear of walls and obstacles.
std::vector<cv::Point2d> lawnmowerRoute(const sim::World& world, double step = 1.2);

/// --world FILE: loads it over `world` (unchanged when FILE is empty); a bad file sets a.error.
void loadWorldOption(Args& a, const std::string& path, sim::World& world);

/// The ceiling camera's pipeline settings of --paper / --profile P (defaults otherwise; full
/// frames, vision::forPose) and their name for recordings; false (and the reason printed) for a
/// bad profile.
bool pipelineSettings(bool paper, const std::string& profile, vision::QrPipelineParams& params,
                      std::string& name);

/// The world's ceiling codes as a landmark map (ids, positions, yaw, size).
loc::LandmarkMap landmarkMapOf(const sim::World& world);

}  // namespace waymark::cli
