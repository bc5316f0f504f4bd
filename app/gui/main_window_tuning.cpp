// The window's parameter forms beyond the pipeline's Tuning panel: the wall mission's tables
// (border segmentation, servo, timeouts), and localization and navigation's (pose from the codes,
// odometry fusion, grid, costmap, planner, DWA). Each row comes from its table (ParamGroup), so
// every parameter is declared once (console/parameter_tables.h); an edit goes to the controller
// whole.
#include <QDockWidget>

#include "console/parameter_tables.h"
#include "gui/main_window.h"
#include "param_form.h"

namespace waymark::gui {

std::vector<QDockWidget*> MainWindow::buildTuningForms() {
  mission_tuning_ = c_.tuning().missionTuning();
  auto* mission_form = new widgets::ParamForm(console::missionRows(mission_tuning_));
  mission_form->setObjectName("missionTuningForm");
  connect(mission_form, &widgets::ParamForm::edited, this, [this](const QString& key, double v) {
    c_.tuning().setMissionTuning(mission_tuning_);
    c_.log(console::LogLine::kInfo,
           "mission tuning: " + key.toStdString() + " = " + std::to_string(v));
  });

  locnav_tuning_ = c_.tuning().locNavTuning();
  auto* locnav_form = new widgets::ParamForm(console::locNavRows(locnav_tuning_));
  locnav_form->setObjectName("locNavTuningForm");
  connect(locnav_form, &widgets::ParamForm::edited, this, [this](const QString& key, double v) {
    c_.tuning().setLocNavTuning(locnav_tuning_);
    c_.log(console::LogLine::kInfo,
           "localization/navigation tuning: " + key.toStdString() + " = " + std::to_string(v));
  });
  // The forms scroll themselves.
  return {addDock(tr("Mission tuning"), "mission_tuning", mission_form, Qt::LeftDockWidgetArea,
                  DockContent::kView),
          addDock(tr("Localization tuning"), "locnav_tuning", locnav_form, Qt::LeftDockWidgetArea,
                  DockContent::kView)};
}

}  // namespace waymark::gui
