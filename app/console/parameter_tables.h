// The console's parameter tables as rows bound to a copy of its settings. The window's forms and
// a remote console's parameters are built from them, so each parameter is declared once (in
// core) and its table named once (here). A parameter's name is "<table>.<group>.<key>", with the
// tables of the bus's /parameters: pipeline, mission, localization and navigation.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "common/params.h"
#include "console/console_controller.h"

namespace waymark::console {

std::vector<ParamRow> pipelineRows(vision::QrPipelineParams& p);
/// The border, the servo and the mission.
std::vector<ParamRow> missionRows(ConsoleController::MissionTuning& t);
/// The pose from the codes and the odometry fusion (localization), then the grid, costmap,
/// planner and DWA (navigation).
std::vector<ParamRow> locNavRows(ConsoleController::LocNavTuning& t);
/// The table a row of locNavRows belongs to.
const char* locNavTable(const ParamRow& r);

/// Every parameter of the console by name, read from the controller and written back through it.
class ParameterAccess {
 public:
  explicit ParameterAccess(ConsoleController& c) : c_(c) {}
  /// The values of `names` (every parameter when empty); unknown names are left out.
  std::vector<std::pair<std::string, double>> get(const std::vector<std::string>& names) const;
  /// Sets one parameter; refused, with the reason, when the name is unknown or the value not a
  /// number inside its range and on its step. Empty when it was set.
  std::string set(const std::string& name, double value);

 private:
  ConsoleController& c_;
};

}  // namespace waymark::console
