// The window on a recording (waymark --replay FILE): the Replay dock with its timeline and score,
// wired to the controller's player; the robot's panels disabled, as the controller refuses their
// commands.
#include <QDockWidget>
#include <QFileInfo>
#include <QLabel>
#include <QTimer>

#include "device_panels.h"
#include "gui/main_window.h"
#include "mission_panel.h"
#include "replay_panel.h"

namespace waymark::gui {

void MainWindow::buildReplay() {
  rec::Player* player = c_.replayPlayer();
  if (!player) return;
  setWindowTitle(tr("Waymark — replay of %1")
                     .arg(QFileInfo(QString::fromStdString(c_.options().replay_path)).fileName()));
  replay_ = new widgets::ReplayPanel;
  replay_->setRecording(QString::fromStdString(player->path()), player->state(), player->markers());
  auto* dock = addDock(tr("Replay"), "replay", replay_, Qt::BottomDockWidgetArea);
  // Beside the log, in front of the threshold's tab (the threshold is a click away, for re-tuning).
  if (auto* t = findChild<QDockWidget*>("threshold")) tabifyDockWidget(t, dock);
  // The robot's panels are disabled; they make room (the View menu shows them again).
  QTimer::singleShot(0, this, [this, dock] {
    for (const char* name : {"teleop", "grasp", "mission"})
      if (auto* d = findChild<QDockWidget*>(name)) d->hide();
    dock->raise();
  });
  connect(replay_, &widgets::ReplayPanel::playRequested, this,
          [player](bool play) { play ? player->play() : player->pause(); });
  connect(replay_, &widgets::ReplayPanel::stepRequested, this,
          [player](int d) { player->step(d); });
  connect(replay_, &widgets::ReplayPanel::speedRequested, this,
          [player](double s) { player->setSpeed(s); });
  auto ns = [player](double s) {
    return player->state().start_ns + static_cast<uint64_t>(std::max(0.0, s) * 1e9);
  };
  connect(replay_, &widgets::ReplayPanel::seekRequested, this,
          [player, ns](double s) { player->seek(ns(s)); });
  connect(replay_, &widgets::ReplayPanel::loopRequested, this,
          [player, ns](bool on, double a, double b) { player->setLoop(on, ns(a), ns(b)); });
  // Nothing on these panels reaches a robot during a replay.
  for (QWidget* w : std::initializer_list<QWidget*>{teleop_, grasp_, mission_}) {
    w->setEnabled(false);
    w->setToolTip(tr("Robot commands are disabled during a replay"));
  }
}

void MainWindow::refreshReplay() {
  if (!replay_) return;
  const console::ConsoleController::ReplaySnapshot r = c_.replay();
  replay_->setState(r.player, r.score, r.frame.then, r.frame.now);
  status_link_->setText(tr("REPLAY · robot commands disabled"));
}

}  // namespace waymark::gui
