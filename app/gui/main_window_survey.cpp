// The window's Survey panel: the console's Survey mode (console/survey_service.h) started and
// stopped, its codes and what they still want shown, its map saved or used.
#include <QDockWidget>
#include <cstdio>

#include "gui/main_window.h"
#include "survey_panel.h"

namespace waymark::gui {

void MainWindow::buildSurvey(QDockWidget* beside) {
  survey_ = new widgets::SurveyPanel;
  QDockWidget* dock = addDock(tr("Survey"), "survey", survey_, Qt::LeftDockWidgetArea);
  tabifyDockWidget(beside, dock);
  console::SurveyService& s = c_.survey();
  connect(survey_, &widgets::SurveyPanel::startRequested, this, [this, &s] {
    s.start();
    c_.log(console::LogLine::kInfo,
           "survey: started; drive under every code, past each from more than one side");
  });
  connect(survey_, &widgets::SurveyPanel::stopRequested, this, [this, &s] {
    s.stop();
    c_.log(console::LogLine::kInfo, "survey: stopped (Save writes the map, Use localizes on it)");
  });
  connect(survey_, &widgets::SurveyPanel::saveRequested, this, [this, &s](const QString& path) {
    if (const Status st = s.save(path.toStdString()); !st)
      c_.log(console::LogLine::kError, "survey: " + st.text());
  });
  connect(survey_, &widgets::SurveyPanel::useRequested, this, [this, &s] {
    if (const Status st = s.use(); !st) c_.log(console::LogLine::kError, "survey: " + st.text());
  });
}

void MainWindow::refreshSurvey() {
  // Twice a second: the table is rebuilt each time.
  if (!survey_ || (survey_refreshed_ms_ >= 0 && clock_.elapsed() - survey_refreshed_ms_ < 500))
    return;
  survey_refreshed_ms_ = clock_.elapsed();
  const bool available = !c_.remote();
  const console::SurveyService::View v = c_.survey().view();
  QString status;
  if (!available) {
    status =
        tr("A survey takes this console's own ceiling frames: run it where the camera is "
           "(the simulator, the robot's own console, or a replay).");
  } else if (!v.active && !v.result) {
    status = tr("Drive under the codes with the survey on.");
  } else {
    char buf[320];
    const survey::SurveyResult* r = v.result ? &*v.result : nullptr;
    std::snprintf(buf, sizeof buf, "%s: %d frames with codes over %.0f s; ",
                  v.active ? "surveying" : "stopped", v.frames, v.span_s);
    status = buf;
    if (r && r->status) {
      std::snprintf(buf, sizeof buf,
                    "%zu codes, odometry scale %+.2f %%, turn %+.2f %%; frame: %s; solved %.0f s "
                    "ago",
                    r->codes.size(), 100 * r->odo_scale, 100 * r->odo_yaw_scale, v.anchor.c_str(),
                    v.solved_ago_s);
      status += buf;
    } else if (r) {
      status += QString::fromStdString(r->status.message());
    } else {
      status += tr("no solve yet");
    }
    if (v.frames_without_odometry)
      status += tr("; %1 frames without odometry left out").arg(v.frames_without_odometry);
  }
  survey_->setState(available, v.active, status,
                    v.result && v.result->status ? &*v.result : nullptr);
}

}  // namespace waymark::gui
