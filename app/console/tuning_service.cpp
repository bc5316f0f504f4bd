// The tuning service (tuning_service.h): each table applied, and published by its rows.
#include "console/tuning_service.h"

#include "bus/topics.h"
#include "common/stats.h"
#include "console/parameter_tables.h"
#include "vision/pipeline_profile.h"

namespace waymark::console {

void TuningService::setParams(const vision::QrPipelineParams& p) {
  settings_.setPipeline(p);
  bus_.publish(bus::kParametersTopic, bus::wallNs(steadySeconds()),
               bus::ParameterChange::of(vision::pipelineParamTable(), p), bus::Delivery::kReliable);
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
  for (const auto* table : {&localizationTable(), &navigationTable()})
    bus_.publish(bus::kParametersTopic, now, bus::ParameterChange::of(*table, t),
                 bus::Delivery::kReliable);
  changed();
}

void TuningService::setMissionTuning(const MissionTuning& t) {
  mission_.setTuning(t);
  changed();
}

}  // namespace waymark::console
