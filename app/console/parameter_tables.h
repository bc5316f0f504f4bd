// The console's parameter tables beyond the pipeline's (vision/pipeline_profile.h): the mission's,
// localization's and navigation's, each a ParamTable over the settings struct the console applies
// whole. Their rows (ParamTable::bind) reach the window's forms, the profiles and the agent's
// parameters alike. A parameter's name outside its table is "<table>.<group>.<key>".
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "common/params.h"
#include "console/mission_runner.h"
#include "console/tuning_service.h"

namespace waymark::console {

/// "mission": the border, the servo and the mission.
const ParamTable<MissionRunner::Tuning>& missionTable();
/// "localization": the pose from the codes and the odometry fusion.
const ParamTable<LocNavTuning>& localizationTable();
/// "navigation": the grid, costmap, planner and DWA.
const ParamTable<LocNavTuning>& navigationTable();
/// Localization's rows, then navigation's, bound to `t` (the window's one form for both).
std::vector<ParamRow> locNavRows(LocNavTuning& t);

/// Every parameter of the console by name, read from the tuning service and written back through
/// it.
class ParameterAccess {
 public:
  explicit ParameterAccess(TuningService& t) : t_(t) {}
  /// The values of `names` (every parameter when empty); unknown names are left out.
  std::vector<std::pair<std::string, double>> get(const std::vector<std::string>& names) const;
  /// Sets one parameter; refused, with the reason, when the name is unknown or the value not a
  /// number inside its range and on its step. Empty when it was set.
  std::string set(const std::string& name, double value);

 private:
  TuningService& t_;
};

}  // namespace waymark::console
