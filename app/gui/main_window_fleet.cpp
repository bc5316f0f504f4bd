// The window's fleet panel (waymark --fleet mqtt://…): the VDA 5050 vehicles on the broker, and
// the minimal master control's commands to them (console/fleet_link.h).
#include <QDockWidget>
#include <cmath>
#include <cstdio>

#include "common/stats.h"
#include "fleet_panel.h"
#include "gui/main_window.h"

namespace waymark::gui {

void MainWindow::buildVdaFleet(QDockWidget* beside) {
  vda_fleet_ = new widgets::FleetPanel;
  QDockWidget* dock = addDock(tr("Fleet"), "fleet", vda_fleet_, Qt::LeftDockWidgetArea);
  tabifyDockWidget(beside, dock);
  console::FleetLink* fleet = c_.fleet();
  connect(vda_fleet_, &widgets::FleetPanel::actionRequested, this,
          [fleet](const QString& key, const QString& type) {
            fleet->instant(key.toStdString(), type.toStdString());
          });
  connect(vda_fleet_, &widgets::FleetPanel::pauseAllRequested, this,
          [fleet] { fleet->pauseAll(); });
  connect(vda_fleet_, &widgets::FleetPanel::sendOrderRequested, this,
          [this, fleet](const QString& key) {
            if (fleet->sendOrder(key.toStdString(), vda_draft_)) {
              vda_draft_.clear();
              vda_fleet_->setDraft(vda_draft_);
            }
          });
  connect(vda_fleet_, &widgets::FleetPanel::clearDraftRequested, this, [this] {
    vda_draft_.clear();
    vda_fleet_->setDraft(vda_draft_);
  });
}

void MainWindow::addFleetNode(double x, double y) {
  // Clear of obstacles by the robot's radius and a margin; nothing more than 1 m away.
  const double clearance = c_.drive().robotModel().radius_mm / 1000 + 0.05;
  const std::optional<cv::Point2d> at = map::nearestFree(c_.map(), {x, y}, clearance, 1.0);
  char buf[160];
  if (!at) {
    std::snprintf(buf, sizeof buf,
                  "fleet: no node at (%.2f, %.2f): no free space within 1 m (the laser's map)", x,
                  y);
    c_.log(console::LogLine::kWarning, buf);
    return;
  }
  if (std::hypot(at->x - x, at->y - y) > 0.01) {
    std::snprintf(buf, sizeof buf, "fleet: node moved from (%.2f, %.2f) to free space (%.2f, %.2f)",
                  x, y, at->x, at->y);
    c_.log(console::LogLine::kInfo, buf);
  }
  vda_draft_.push_back({at->x, at->y});
  vda_fleet_->setDraft(vda_draft_);
}

void MainWindow::refreshVdaFleet() {
  // Five times a second: the table is rebuilt each time.
  if (!vda_fleet_ || (vda_refreshed_ms_ >= 0 && clock_.elapsed() - vda_refreshed_ms_ < 200)) return;
  vda_refreshed_ms_ = clock_.elapsed();
  const console::FleetLink& f = *c_.fleet();
  vda_fleet_->setVehicles(f.vehicles(), steadySeconds(), f.connected(),
                          QString::fromStdString(f.url()));
}

}  // namespace waymark::gui
