// The tuning service: every setting the operator tunes in the forms (the pipeline's, the pose
// from the codes and the odometry fusion, the navigator's, the mission's), applied to the
// services that use them and put on the bus's /parameters; a robot that holds its own settings
// is told through `changed` (the remote robot port).
#pragma once

#include <cstdint>
#include <functional>

#include "bus/bus.h"
#include "console/camera_service.h"
#include "console/localization.h"
#include "console/mission_runner.h"
#include "console/navigation_service.h"

namespace waymark::console {

/// Localization and navigation's tunables: the pose from the codes (applies from the next
/// frame), the odometry fusion and the navigator's grid, costmap, planner and DWA (from the
/// next cycle; a new grid resolution starts the map again).
struct LocNavTuning {
  loc::PoseParams pose;
  loc::PoseFilterParams filter;
  plan::NavigatorParams nav;
};

class TuningService {
 public:
  using MissionTuning = MissionRunner::Tuning;
  TuningService(bus::Bus& bus, PipelineSettings& settings, Localization& loc,
                NavigationService& nav, MissionRunner& mission, std::function<void()> changed)
      : bus_(bus),
        settings_(settings),
        loc_(loc),
        nav_(nav),
        mission_(mission),
        changed_(std::move(changed)) {}
  TuningService(const TuningService&) = delete;
  TuningService& operator=(const TuningService&) = delete;

  vision::QrPipelineParams params() const { return settings_.pipeline(); }
  /// Applies from the next frame of every camera.
  void setParams(const vision::QrPipelineParams& p);
  uint64_t paramsGeneration() const { return settings_.generation(); }
  /// The parameters the last processed frame used (tests check changes reach the pipeline).
  vision::QrPipelineParams lastFrameParams() const { return settings_.lastFrameParams(); }

  LocNavTuning locNavTuning() const;
  void setLocNavTuning(const LocNavTuning& t);

  MissionTuning missionTuning() const { return mission_.tuning(); }
  void setMissionTuning(const MissionTuning& t);

 private:
  void changed() const {
    if (changed_) changed_();
  }

  bus::Bus& bus_;
  PipelineSettings& settings_;
  Localization& loc_;
  NavigationService& nav_;
  MissionRunner& mission_;
  std::function<void()> changed_;
};

}  // namespace waymark::console
