// The window's parameter forms beyond the pipeline's Tuning panel: the wall mission's tables
// (border segmentation, servo, timeouts), and localization and navigation's (pose from the codes,
// odometry fusion, grid, costmap, planner, DWA). Each row comes from its table (ParamGroup), so
// every parameter is declared once; an edit goes to the controller whole.
#include <QDockWidget>

#include "gui/main_window.h"
#include "loc/pose_filter.h"
#include "map/costmap.h"
#include "marker/pink_border.h"
#include "param_form.h"
#include "plan/dijkstra.h"
#include "plan/dwa.h"
#include "servo/mission.h"

namespace waymark::gui {

std::vector<QDockWidget*> MainWindow::buildTuningForms() {
  mission_tuning_ = c_.missionTuning();
  std::vector<widgets::ParamRow> mrows = widgets::rowsFor(marker::markerParamGroup(), mission_tuning_.marker);
  for (auto& r : widgets::rowsFor(servo::servoParamGroup(), mission_tuning_.mission.servo)) mrows.push_back(r);
  for (auto& r : widgets::rowsFor(servo::missionParamGroup(), mission_tuning_.mission)) mrows.push_back(r);
  auto* mission_form = new widgets::ParamForm(std::move(mrows));
  mission_form->setObjectName("missionTuningForm");
  connect(mission_form, &widgets::ParamForm::edited, this, [this](const QString& key, double v) {
    c_.setMissionTuning(mission_tuning_);
    c_.log(console::LogLine::kInfo, "mission tuning: " + key.toStdString() + " = " + std::to_string(v));
  });

  locnav_tuning_ = c_.locNavTuning();
  auto& t = locnav_tuning_;
  std::vector<widgets::ParamRow> lrows = widgets::rowsFor(loc::poseParamGroup(), t.pose);
  auto append = [&lrows](std::vector<widgets::ParamRow> rows) {
    for (auto& r : rows) lrows.push_back(std::move(r));
  };
  append(widgets::rowsFor(loc::poseFilterParamGroup(), t.filter));
  append(widgets::rowsFor(map::gridParamGroup(), t.nav.grid));
  append(widgets::rowsFor(map::costmapParamGroup(), t.nav.costmap));
  append(widgets::rowsFor(plan::plannerParamGroup(), t.nav.planner));
  append(widgets::rowsFor(plan::dwaParamGroup(), t.nav.dwa));
  auto* locnav_form = new widgets::ParamForm(std::move(lrows));
  locnav_form->setObjectName("locNavTuningForm");
  connect(locnav_form, &widgets::ParamForm::edited, this, [this](const QString& key, double v) {
    c_.setLocNavTuning(locnav_tuning_);
    c_.log(console::LogLine::kInfo, "localization/navigation tuning: " + key.toStdString() + " = " + std::to_string(v));
  });
  // The forms scroll themselves.
  return {addDock(tr("Mission tuning"), "mission_tuning", mission_form, Qt::LeftDockWidgetArea, DockContent::kView),
          addDock(tr("Localization tuning"), "locnav_tuning", locnav_form, Qt::LeftDockWidgetArea, DockContent::kView)};
}

}  // namespace waymark::gui
