#include "console/parameter_tables.h"

#include <cmath>
#include <cstdio>
#include <functional>

#include "loc/pose_filter.h"
#include "map/costmap.h"
#include "map/occupancy_grid.h"
#include "plan/dijkstra.h"
#include "plan/dwa.h"
#include "vision/pipeline_profile.h"

namespace waymark::console {

namespace {

void append(std::vector<ParamRow>& to, std::vector<ParamRow> rows) {
  for (auto& r : rows) to.push_back(std::move(r));
}

/// Every row of every table, bound to the copies in `s`, with its full name.
struct Bound {
  vision::QrPipelineParams pipeline;
  ConsoleController::MissionTuning mission;
  ConsoleController::LocNavTuning locnav;
  struct Named {
    std::string name, table;
    ParamRow row;
  };
  std::vector<Named> rows;

  explicit Bound(const ConsoleController& c)
      : pipeline(c.tuning().params()),
        mission(c.tuning().missionTuning()),
        locnav(c.tuning().locNavTuning()) {
    auto add = [this](const std::string& table, std::vector<ParamRow> rs) {
      for (auto& r : rs)
        rows.push_back({table + "." + r.group + "." + r.info.key, table, std::move(r)});
    };
    add("pipeline", pipelineRows(pipeline));
    add("mission", missionRows(mission));
    for (auto& r : locNavRows(locnav)) {
      const std::string table = locNavTable(r);
      add(table, {std::move(r)});
    }
  }
};

}  // namespace

std::vector<ParamRow> pipelineRows(vision::QrPipelineParams& p) {
  std::vector<ParamRow> rows;
  for (const auto& r : vision::pipelineParamTable())
    rows.push_back({r.group, r.group_title, r.spec.info, [&p, get = r.spec.get] { return get(p); },
                    [&p, set = r.spec.set](double v) { set(p, v); }});
  return rows;
}

std::vector<ParamRow> missionRows(ConsoleController::MissionTuning& t) {
  std::vector<ParamRow> rows = rowsFor(marker::markerParamGroup(), t.marker);
  append(rows, rowsFor(servo::servoParamGroup(), t.mission.servo));
  append(rows, rowsFor(servo::missionParamGroup(), t.mission));
  return rows;
}

std::vector<ParamRow> locNavRows(ConsoleController::LocNavTuning& t) {
  std::vector<ParamRow> rows = rowsFor(loc::poseParamGroup(), t.pose);
  append(rows, rowsFor(loc::poseFilterParamGroup(), t.filter));
  append(rows, rowsFor(map::gridParamGroup(), t.nav.grid));
  append(rows, rowsFor(map::costmapParamGroup(), t.nav.costmap));
  append(rows, rowsFor(plan::plannerParamGroup(), t.nav.planner));
  append(rows, rowsFor(plan::dwaParamGroup(), t.nav.dwa));
  return rows;
}

const char* locNavTable(const ParamRow& r) {
  return r.group == loc::poseParamGroup().key || r.group == loc::poseFilterParamGroup().key
             ? "localization"
             : "navigation";
}

std::vector<std::pair<std::string, double>> ParameterAccess::get(
    const std::vector<std::string>& names) const {
  const Bound b(c_);
  std::vector<std::pair<std::string, double>> out;
  for (const auto& n : b.rows) {
    bool wanted = names.empty();
    for (const auto& w : names) wanted = wanted || w == n.name;
    if (wanted) out.push_back({n.name, n.row.get()});
  }
  return out;
}

std::string ParameterAccess::set(const std::string& name, double v) {
  Bound b(c_);
  for (auto& n : b.rows) {
    if (n.name != name) continue;
    const ParamInfo& i = n.row.info;
    char why[200];
    if (!std::isfinite(v) || v < i.min || v > i.max || clampToSpec(i, v) != v) {
      std::snprintf(why, sizeof why, "%s: %g refused: it takes %g to %g%s", name.c_str(), v, i.min,
                    i.max, i.step >= 1 ? " in whole steps" : "");
      return why;
    }
    n.row.set(v);
    if (n.table == "pipeline")
      c_.tuning().setParams(b.pipeline);
    else if (n.table == "mission")
      c_.tuning().setMissionTuning(b.mission);
    else
      c_.tuning().setLocNavTuning(b.locnav);
    return {};
  }
  return name + ": no such parameter";
}

}  // namespace waymark::console
