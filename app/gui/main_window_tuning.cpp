// The window's parameter panels beyond the pipeline's Tuning panel: the wall mission's table
// (border segmentation, servo, timeouts), and localization's and navigation's (pose from the
// codes, odometry fusion, grid, costmap, planner, DWA). Each is a ParamPanel over its tables'
// rows (console/parameter_tables.h), with its profile and defaults; a change goes to the tuning
// service whole.
#include <QAction>
#include <QDockWidget>

#include "console/parameter_tables.h"
#include "gui/main_window.h"
#include "param_panel.h"
#include "tuning_panel.h"

namespace waymark::gui {

namespace {

/// The preset that puts a table back as the console started (the world's and the robot's
/// settings, the tables' defaults for the rest): struct defaults alone would drop the world's.
widgets::ParamPanel::Preset startUp(const QString& whose, std::function<void()> set) {
  return {QObject::tr("Start-up values"),
          QObject::tr("Put %1 settings back as the console started with them").arg(whose),
          QObject::tr("start-up values"), std::move(set)};
}

}  // namespace

std::vector<QDockWidget*> MainWindow::buildTuningForms() {
  using widgets::ParamPanel;
  mission_tuning_ = c_.tuning().missionTuning();
  auto* mission_form =
      new ParamPanel(console::missionTable().bind(mission_tuning_),
                     {"mission_tuning", "mission_profile", "mission.profile.yaml"},
                     {startUp(tr("the mission's"),
                              [this, at_start = mission_tuning_] { mission_tuning_ = at_start; })});
  mission_form->setObjectName("missionTuningForm");
  connect(mission_form, &ParamPanel::edited, this, [this](const QString& what) {
    c_.tuning().setMissionTuning(mission_tuning_);
    c_.log(console::LogLine::kInfo, "mission tuning: " + what.toStdString());
  });

  locnav_tuning_ = c_.tuning().locNavTuning();
  auto* locnav_form =
      new ParamPanel(console::locNavRows(locnav_tuning_),
                     {"locnav_tuning", "locnav_profile", "localization.profile.yaml"},
                     {startUp(tr("localization's and navigation's"),
                              [this, at_start = locnav_tuning_] { locnav_tuning_ = at_start; })});
  locnav_form->setObjectName("locNavTuningForm");
  connect(locnav_form, &ParamPanel::edited, this, [this](const QString& what) {
    c_.tuning().setLocNavTuning(locnav_tuning_);
    c_.log(console::LogLine::kInfo, "localization/navigation tuning: " + what.toStdString());
  });
  // Ctrl+Z (outside a text field, which undoes its own typing): the last change of the panel
  // changed last, each panel with its own stack.
  for (ParamPanel* p : {tuning_->panel(), mission_form, locnav_form})
    connect(p, &ParamPanel::edited, this, [this, p] { last_edited_ = p; });
  auto* undo = new QAction(tr("Undo the last parameter change"), this);
  undo->setObjectName("undo_parameter_change");
  undo->setShortcut(QKeySequence::Undo);
  connect(undo, &QAction::triggered, this, [this] {
    if (!last_edited_ || !last_edited_->undo())
      c_.log(console::LogLine::kInfo, "undo: no parameter change to undo");
  });
  addAction(undo);
  // The forms scroll themselves.
  return {addDock(tr("Mission tuning"), "mission_tuning", mission_form, Qt::LeftDockWidgetArea,
                  DockContent::kView),
          addDock(tr("Localization tuning"), "locnav_tuning", locnav_form, Qt::LeftDockWidgetArea,
                  DockContent::kView)};
}

}  // namespace waymark::gui
