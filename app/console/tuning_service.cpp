// The tuning service (tuning_service.h): each table applied, and published by its rows.
#include "console/tuning_service.h"

#include "bus/topics.h"
#include "common/stats.h"
#include "vision/pipeline_profile.h"

namespace waymark::console {

void TuningService::setParams(const vision::QrPipelineParams& p) {
  settings_.setPipeline(p);
  bus::ParameterChange c{"pipeline", {}, {}};
  for (const auto& row : vision::pipelineParamTable()) {
    c.names.push_back(row.group + "." + row.spec.info.key);
    c.values.push_back(row.spec.get(p));
  }
  bus_.publish(bus::kParametersTopic, bus::wallNs(steadySeconds()), std::move(c),
               bus::Delivery::kReliable);
  changed();
}

LocNavTuning TuningService::locNavTuning() const {
  LocNavTuning t;
  t.pose = settings_.pose();
  t.filter = loc_.filterParams();
  t.nav = nav_.params();
  return t;
}

void TuningService::setLocNavTuning(const LocNavTuning& t) {
  settings_.setPose(t.pose);
  loc_.setFilterParams(t.filter);
  nav_.setParams(t.nav);
  const uint64_t now = bus::wallNs(steadySeconds());
  bus::ParameterChange loc{"localization", {}, {}}, nav{"navigation", {}, {}};
  loc.add(loc::poseParamGroup(), t.pose).add(loc::poseFilterParamGroup(), t.filter);
  nav.add(map::gridParamGroup(), t.nav.grid).add(map::costmapParamGroup(), t.nav.costmap);
  nav.add(plan::plannerParamGroup(), t.nav.planner).add(plan::dwaParamGroup(), t.nav.dwa);
  bus_.publish(bus::kParametersTopic, now, std::move(loc), bus::Delivery::kReliable);
  bus_.publish(bus::kParametersTopic, now, std::move(nav), bus::Delivery::kReliable);
  changed();
}

void TuningService::setMissionTuning(const MissionTuning& t) {
  mission_.setTuning(t);
  changed();
}

}  // namespace waymark::console
