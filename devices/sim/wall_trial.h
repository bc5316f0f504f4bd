// One trial of the wall-target experiment in the simulator: the robot starts somewhere in front
// of the target, runs the mission (marker → servo → read → grasp → act) on the forward camera's
// rendered frames, and the trial records what the paper measured — identification, data errors,
// time per image — plus the mission's outcome. The robot is driven directly (the ARCOS path is
// covered by the tests); navigation for `goto` uses the simulator's pose and laser.
#pragma once

#include <functional>
#include <string>

#include "marker/pink_border.h"
#include "servo/mission.h"
#include "sim/sim_robot.h"
#include "sim/simulation.h"
#include "sim/world.h"
#include "vision/qr_pipeline.h"

namespace waymark::sim {

struct WallTrialSpec {
  size_t target = 0;
  double distance_m = 1.0;   // code → camera, along the code's normal
  double lateral_m = 0;      // sideways offset of the start
  double heading_deg = 0;    // start heading relative to facing the code
  double exposure_ms = 1.0;  // lighting: the forward camera's exposure
  double frame_hz = 15;      // control and camera rate
  double max_time_s = 600;   // simulated time cap
  uint64_t seed = 1;
};

struct WallTrialResult {
  servo::MissionState final_state = servo::MissionState::kIdle;
  std::string reason;
  bool reached = false;     // stood aligned
  bool identified = false;  // the code's text read exactly
  bool data_error = false;  // a text was read that is not the payload
  bool grasped = false, acted = false;
  double time_to_align_s = -1;
  double sim_time_s = 0;
  int read_images = 0;                          // QR pipeline runs at READ
  double read_ms_total = 0;                     // marker + pipeline time of those images
  long raw_modules = 0, raw_module_errors = 0;  // sampled modules vs the true symbol (before RS)
  int frames = 0;
  double marker_ms_total = 0;
};

/// What a trial shows at each control step (the headless recorder's view of it): the simulator,
/// the forward frame processed this step (nullptr when the camera no longer mattered), and the
/// mission's output and state after the step.
using WallTrialObserver =
    std::function<void(Simulation& sim, const SimFrame* front, const servo::MissionOutput& out,
                       const servo::Mission& mission)>;

/// The start pose a trial spec describes (world frame).
Pose2 wallTrialStart(const World& world, const WallTrialSpec& spec);

/// The mission's parameters for a target: the servo's expected size at the grasping stand-off
/// (the object midway in the gripper's mouth) from the forward camera's calibration, and the map
/// area for goto destinations.
servo::MissionParams wallMissionParams(const World& world, size_t target,
                                       servo::ControllerKind controller);

WallTrialResult runWallTrial(const World& world, const WallTrialSpec& spec,
                             const servo::MissionParams& mp,
                             const marker::MarkerParams& marker = {},
                             const vision::QrPipelineParams& qr = {},
                             const WallTrialObserver& observe = {});

}  // namespace waymark::sim
