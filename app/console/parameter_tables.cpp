#include "console/parameter_tables.h"

#include <cmath>
#include <cstdio>

#include "vision/pipeline_profile.h"

namespace waymark::console {

namespace {

void append(std::vector<ParamRow>& to, std::vector<ParamRow> rows) {
  for (auto& r : rows) to.push_back(std::move(r));
}

/// Every row of every table, bound to copies of the service's settings.
struct Bound {
  vision::QrPipelineParams pipeline;
  MissionRunner::Tuning mission;
  LocNavTuning locnav;
  std::vector<ParamRow> rows;

  explicit Bound(const TuningService& t)
      : pipeline(t.params()), mission(t.missionTuning()), locnav(t.locNavTuning()) {
    append(rows, vision::pipelineParamTable().bind(pipeline));
    append(rows, missionTable().bind(mission));
    append(rows, locNavRows(locnav));
  }
  static std::string name(const ParamRow& r) { return r.table + "." + r.key(); }
};

}  // namespace

const ParamTable<MissionRunner::Tuning>& missionTable() {
  static const ParamTable<MissionRunner::Tuning> table = [] {
    ParamTable<MissionRunner::Tuning> t("mission");
    t.add(
        marker::markerParamGroup(), [](auto& m) -> auto& { return m.marker; });
    t.add(
        servo::servoParamGroup(), [](auto& m) -> auto& { return m.mission.servo; });
    t.add(
        servo::missionParamGroup(), [](auto& m) -> auto& { return m.mission; });
    return t;
  }();
  return table;
}

const ParamTable<LocNavTuning>& localizationTable() {
  static const ParamTable<LocNavTuning> table = [] {
    ParamTable<LocNavTuning> t("localization");
    t.add(
        loc::poseParamGroup(), [](auto& l) -> auto& { return l.pose; });
    t.add(
        loc::poseFilterParamGroup(), [](auto& l) -> auto& { return l.filter; });
    return t;
  }();
  return table;
}

const ParamTable<LocNavTuning>& navigationTable() {
  static const ParamTable<LocNavTuning> table = [] {
    ParamTable<LocNavTuning> t("navigation");
    t.add(
        map::gridParamGroup(), [](auto& l) -> auto& { return l.nav.grid; });
    t.add(
        map::costmapParamGroup(), [](auto& l) -> auto& { return l.nav.costmap; });
    t.add(
        plan::plannerParamGroup(), [](auto& l) -> auto& { return l.nav.planner; });
    t.add(
        plan::dwaParamGroup(), [](auto& l) -> auto& { return l.nav.dwa; });
    return t;
  }();
  return table;
}

std::vector<ParamRow> locNavRows(LocNavTuning& t) {
  std::vector<ParamRow> rows = localizationTable().bind(t);
  append(rows, navigationTable().bind(t));
  return rows;
}

std::vector<std::pair<std::string, double>> ParameterAccess::get(
    const std::vector<std::string>& names) const {
  const Bound b(t_);
  std::vector<std::pair<std::string, double>> out;
  for (const ParamRow& r : b.rows) {
    const std::string name = Bound::name(r);
    bool wanted = names.empty();
    for (const auto& w : names) wanted = wanted || w == name;
    if (wanted) out.push_back({name, r.get()});
  }
  return out;
}

std::string ParameterAccess::set(const std::string& name, double v) {
  Bound b(t_);
  for (const ParamRow& r : b.rows) {
    if (Bound::name(r) != name) continue;
    const ParamInfo& i = r.info;
    if (!std::isfinite(v) || v < i.min || v > i.max || clampToSpec(i, v) != v) {
      char why[200];
      std::snprintf(why, sizeof why, "%s: %g refused: it takes %g to %g%s", name.c_str(), v, i.min,
                    i.max, i.step >= 1 ? " in whole steps" : "");
      return why;
    }
    r.set(v);
    if (r.table == vision::pipelineParamTable().name())
      t_.setParams(b.pipeline);
    else if (r.table == missionTable().name())
      t_.setMissionTuning(b.mission);
    else
      t_.setLocNavTuning(b.locnav);
    return {};
  }
  return name + ": no such parameter";
}

}  // namespace waymark::console
