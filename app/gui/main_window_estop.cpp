// The stop from every state of the window: Esc, Space (outside a text field) and a press on the
// E-STOP button, whichever of the console's windows has the keys or the mouse (a dialog, a
// chooser, a menu, a floating dock, a drag on the map). On X the watcher thread (estop_keys.h)
// has usually sent the press already; this is the second path, and the only one elsewhere.
#include <QApplication>
#include <QContextMenuEvent>
#include <QKeyEvent>
#include <QMenu>
#include <QMessageBox>
#include <QMouseEvent>
#include <QTimer>
#include <QToolButton>

#include "common/stats.h"
#include "device_panels.h"
#include "gui/console_windows.h"
#include "gui/main_window.h"
#include "gui/state_banner.h"

namespace waymark::gui {

bool MainWindow::estopClick(QObject* o, QMouseEvent* m) {
  if (!estop_button_) return false;
  const bool press = m->type() != QEvent::MouseButtonRelease;
  if (o == estop_button_) {
    // The button acts on the press, not on the release a click waits for.
    if (m->button() != Qt::LeftButton) return true;
    estop_button_->setDown(press);
  } else {
    // A menu (or list) that is open takes every press, also one on the E-STOP beside it.
    if (!press || m->button() != Qt::LeftButton || o != QApplication::activePopupWidget())
      return false;
    const QPoint at = estop_button_->mapFromGlobal(m->globalPos());
    if (!estop_button_->isVisible() || !estop_button_->rect().contains(at) ||
        QApplication::topLevelAt(m->globalPos()) != this)
      return false;
  }
  if (press && m->timestamp() != last_click_stop_ms_) {
    last_click_stop_ms_ = m->timestamp();  // one press reaches both the popup and the button
    if (!estop_keys_ || !estop_keys_->sentForButton(m->timestamp())) c_.drive().estop();
    teleop_->releaseAll();
  }
  return o == estop_button_;  // a popup still closes, as a press outside it does
}

bool MainWindow::eventFilter(QObject* o, QEvent* e) {
  const QEvent::Type t = e->type();
  if (t == QEvent::MouseButtonPress || t == QEvent::MouseButtonDblClick ||
      t == QEvent::MouseButtonRelease)
    return estopClick(o, static_cast<QMouseEvent*>(e));
  if ((t != QEvent::KeyPress && t != QEvent::KeyRelease) || !o->isWidgetType())
    return QMainWindow::eventFilter(o, e);
  auto* k = static_cast<QKeyEvent*>(e);
  auto* receiver = static_cast<QWidget*>(o);
  // The first widget that receives the key decides; a stop key is taken there, so it never
  // propagates to a second one.
  const bool typing = takesText(receiver);
  const bool press = t == QEvent::KeyPress;
  if (k->key() == Qt::Key_Escape || (k->key() == Qt::Key_Space && !typing)) {
    if (press && !k->isAutoRepeat()) {
      if (!estop_keys_ || !estop_keys_->sentForKey(k->timestamp())) c_.drive().estop();
      teleop_->releaseAll();
      // Esc closes an open menu as it always did; a dialog stays, with what was typed in it.
      if (k->key() == Qt::Key_Escape)
        if (QWidget* popup = QApplication::activePopupWidget()) popup->close();
    }
    return true;
  }
  // Teleop keys drive from the main window only (in a dialog the arrows move in its lists).
  if (typing || receiver->window() != this || QApplication::activePopupWidget()) return false;
  int dir = -1;
  switch (k->key()) {
    case Qt::Key_Up:
    case Qt::Key_W:
      dir = widgets::TeleopPanel::kForward;
      break;
    case Qt::Key_Down:
    case Qt::Key_S:
      dir = widgets::TeleopPanel::kBack;
      break;
    case Qt::Key_Left:
    case Qt::Key_A:
      dir = widgets::TeleopPanel::kLeft;
      break;
    case Qt::Key_Right:
    case Qt::Key_D:
      dir = widgets::TeleopPanel::kRight;
      break;
    default:
      return false;
  }
  if (!k->isAutoRepeat()) holdTeleopKey(dir, press, k->nativeScanCode());
  return true;
}

void MainWindow::holdTeleopKey(int dir, bool press, unsigned code) {
  // X auto-repeat sends release + press pairs while a key is held; Qt marks a pair as a repeat
  // only when the press is already queued with the release, which under load it is not. A
  // release therefore counts only when no press of the same key follows within
  // kReleaseConfirmMs; and when the window was too busy to see that press in time, the X
  // server's own word that the key is still down keeps it held: one command stream.
  QTimer*& pending = release_timers_[size_t(dir)];
  if (!pending) {
    pending = new QTimer(this);
    pending->setSingleShot(true);
    connect(pending, &QTimer::timeout, this, [this, dir] {
      const size_t d = size_t(dir);
      const bool held = estopKeysDirect() && held_codes_[d] &&
                        estop_keys_->keyDown(held_codes_[d]) &&
                        steadySeconds() - last_press_s_[d] < kHeldKeyTrustS;
      if (held) return release_timers_[d]->start(kReleaseConfirmMs);
      teleop_->setDirectionHeld(static_cast<widgets::TeleopPanel::Dir>(dir), false);
    });
  }
  if (press) {
    pending->stop();
    held_codes_[size_t(dir)] = code;
    last_press_s_[size_t(dir)] = steadySeconds();
    teleop_->setDirectionHeld(static_cast<widgets::TeleopPanel::Dir>(dir), true);
  } else {
    pending->start(kReleaseConfirmMs);
  }
}

void MainWindow::changeEvent(QEvent* e) {
  // A key released while the window had no focus never arrives: stop rather than drive on.
  if (e->type() == QEvent::ActivationChange && !isActiveWindow()) teleop_->releaseAll();
  QMainWindow::changeEvent(e);
}

void MainWindow::contextMenuEvent(QContextMenuEvent* e) {
  // The tool bars' and docks' menu, without QMainWindow's nested event loop.
  popupMenu(createPopupMenu(), e->globalPos());
  e->accept();
}

bool MainWindow::refreshBanner(bool latched, bool link_lost, const console::RemoteStatus& rs) {
  using S = StateBanner::State;
  const bool replay = c_.replaying();
  banner_->set(S::kReplay,
               replay ? tr("REPLAY — a recording plays; nothing this console does reaches a robot")
                      : QString());
  banner_->set(
      S::kEstopLatched,
      latched && !replay
          ? tr("E-STOP LATCHED — the robot's motors are off and motion is refused. To drive "
               "again: Motors on (Ctrl+M, in the tool bar).")
          : QString());
  banner_->set(
      S::kLinkLost,
      link_lost && !replay
          ? tr("LINK LOST — the robot is not answering; its watchdog (or deadman) stopped it. "
               "The console tries again every second.")
          : QString());
  // A remote console that does not hold control only watches: no token, or another console drives.
  const bool view_only = c_.remote() && rs.open && rs.waymark_agent && !rs.control.empty() &&
                         rs.control != "this console";
  QString why;
  if (view_only)
    why = c_.options().agent_token.empty()
              ? tr("this console has no token (--token)")
              : tr("control: %1 (Take control to drive)").arg(QString::fromStdString(rs.control));
  banner_->set(S::kViewOnly, view_only
                                 ? tr("VIEW ONLY — %1; teleop is off, E-STOP still works").arg(why)
                                 : QString());
  if (view_only && !view_only_logged_)
    c_.log(console::LogLine::kWarning, "VIEW ONLY: " + why.toStdString() + "; teleop is off");
  view_only_logged_ = view_only;
  return view_only;
}

void MainWindow::styleEstop(bool latched) {
  // Latched: dark, with the latch written on it, so that a glance tells an armed robot from a
  // stopped one; the banner says how to re-arm.
  estop_button_->setText(latched ? tr("E-STOP LATCHED") : tr("E-STOP"));
  estop_button_->setStyleSheet(
      latched
          ? "QToolButton { background: #3a0006; color: #ffd400; font-weight: bold; font-size: 15px;"
            " padding: 6px 18px; border: 3px solid #ffd400; border-radius: 4px; }"
          : "QToolButton { background: #d0021b; color: white; font-weight: bold; font-size: 15px;"
            " padding: 6px 18px; border-radius: 4px; } QToolButton:pressed { background: #8b0010; "
            "}");
  estop_latched_shown_ = latched;
}

void MainWindow::showKeys() {
  // Not modal: the E-STOP stays live behind it.
  auto* box =
      new QMessageBox(QMessageBox::Information, tr("Keys"), keysText(), QMessageBox::Close, this);
  box->setObjectName("dialog_keys");
  box->setAttribute(Qt::WA_DeleteOnClose);
  box->setModal(false);
  box->show();
}

QString MainWindow::keysText() {
  return tr(
      "Space / Esc / the red E-STOP button (menu bar, left): E-STOP, from every window of the "
      "console "
      "(Space is typed when a text field has focus; Esc always stops, and closes an open menu). "
      "With several robots it stops every one; Stop picked (tool bar) stops only the picked "
      "robot.\n"
      "Ctrl+M (Motors on): re-arms after an E-STOP.\n"
      "Ctrl+Z: undoes the last parameter change of the tuning panel changed last.\n"
      "Arrows or W A S D: teleop while held\n"
      "Map: click to set a goal, drag to pan, wheel to zoom\n\n"
      "The banner under the menu bar:\n"
      "E-STOP LATCHED: motors off, motion refused until Motors on (Ctrl+M).\n"
      "LINK LOST: the robot is not answering; its watchdog stopped it; the console retries every "
      "second.\n"
      "VIEW ONLY: this remote console has no control (or no token); teleop is off, E-STOP still "
      "works.\n"
      "REPLAY: a recording plays; nothing reaches a robot.");
}

}  // namespace waymark::gui
