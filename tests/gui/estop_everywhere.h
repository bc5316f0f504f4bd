// Drives the E-STOP from every window in the console's list (app/gui/console_windows.h) through
// the X server (XTest, as a keyboard's or mouse's press arrives): opens the entry as the operator
// would, presses Esc, Space or the E-STOP button, and waits for ESTOP on the robot's wire. The
// test (estop_everywhere_test.cpp) and the benchmark (estop_everywhere_bench.cpp) share it.
#pragma once

#include <QAbstractButton>
#include <QApplication>
#include <QDockWidget>
#include <QPointer>
#include <QToolButton>
#include <QtTest>

#include <string>

#include "arcos/messages.h"
#include "common/stats.h"
#include "console/console_controller.h"
#include "console_fixture.h"
#include "gui/console_windows.h"
#include "gui/main_window.h"

#include <X11/Xlib.h>
#include <X11/extensions/XTest.h>
#include <X11/keysym.h>
#undef KeyPress
#undef KeyRelease

namespace waymark {

/// What the X tests (estop_keys_test, estop_everywhere_test) start and stop: the console on
/// the simulator, its window shown and active with the E-STOP watcher running, the robot
/// connected, and an X connection of the test's own for XTest.
class XConsoleFixture : public ConsoleFixture {
 protected:
  Display* dpy_ = nullptr;

  void openXConsole() {
    QStandardPaths::setTestModeEnabled(true);
    if (QGuiApplication::platformName() != "xcb") QSKIP("needs an X server (run under xvfb-run)");
    dpy_ = XOpenDisplay(nullptr);
    QVERIFY(dpy_);
    openConsole(console::ConsoleOptions{});  // simulator
    if (QTest::currentTestFailed()) return;
    w_->resize(1200, 900);
    w_->activateWindow();
    QVERIFY(QTest::qWaitForWindowActive(w_.get()));
    QVERIFY(w_->estopKeysDirect());
    QVERIFY(waitConnected());
  }

  void closeXConsole() {
    stopConsole();
    if (dpy_) XCloseDisplay(dpy_);
    dpy_ = nullptr;
  }
};

enum class StopBy { kEscape, kSpace, kClick };
inline const char* stopByName(StopBy s) {
  return s == StopBy::kEscape ? "Esc" : s == StopBy::kSpace ? "Space" : "click";
}

class EstopEverywhere {
 public:
  EstopEverywhere(console::ConsoleController& c, gui::MainWindow& w, Display* dpy)
      : c_(c), w_(w), dpy_(dpy) {}

  /// Opens `e` (the drag: presses on the map and moves) and waits until it has the keys;
  /// nullptr with *why when it did not open.
  QWidget* open(const gui::ConsoleWindow& e, std::string* why) {
    using K = gui::ConsoleWindow::Kind;
    QWidget* opened = e.open(w_);
    if (!opened) return *why = "did not open", nullptr;
    if (e.kind == K::kMenu) {
      if (!QTest::qWaitFor(
              [&] { return QApplication::activePopupWidget() == opened && opened->isVisible(); },
              3000))
        return *why = "the menu did not pop up", nullptr;
    } else if (e.kind == K::kDrag) {
      w_.activateWindow();
      if (!QTest::qWaitForWindowActive(&w_)) return *why = "the window is not active", nullptr;
      const QPoint at = opened->mapToGlobal(opened->rect().center());
      XTestFakeMotionEvent(dpy_, -1, at.x(), at.y(), CurrentTime);
      XTestFakeButtonEvent(dpy_, 1, True, CurrentTime);
      for (int i = 1; i <= 4; ++i)
        XTestFakeMotionEvent(dpy_, -1, at.x() + 10 * i, at.y() + 5 * i, CurrentTime);
      XFlush(dpy_);
      dragging_ = true;
      if (!QTest::qWaitFor(
              [&] { return QWidget::mouseGrabber() != nullptr || QApplication::mouseButtons(); },
              3000))
        return *why = "the drag did not start", nullptr;
    } else {
      if (!QTest::qWaitForWindowExposed(opened)) return *why = "not shown", nullptr;
      opened->raise();
      opened->activateWindow();
      if (!QTest::qWaitForWindowActive(opened)) return *why = "did not become active", nullptr;
    }
    return opened;
  }

  /// Closes what open() opened (a context menu deletes itself when it closes: `opened` may be
  /// gone).
  void close(const gui::ConsoleWindow& e, QPointer<QWidget> opened) {
    if (dragging_) {
      XTestFakeButtonEvent(dpy_, 1, False, CurrentTime);
      XFlush(dpy_);
      dragging_ = false;
    }
    if (!opened) return;
    if (e.kind == gui::ConsoleWindow::Kind::kDock)
      static_cast<QDockWidget*>(opened.data())->setFloating(false);
    else if (e.kind != gui::ConsoleWindow::Kind::kDrag)
      opened->close();
    QTest::qWait(50);
  }

  /// Motors on, and waits until the latch is off (a latch repeats ESTOP on the wire).
  bool rearm() {
    c_.drive().enableMotors(true);
    return QTest::qWaitFor([&] { return !c_.robot().estop_latched; }, 3000);
  }

  /// One press; the time from the press to ESTOP on the wire, ms (< 0: none within 2 s).
  double press(StopBy by) {
    if (by == StopBy::kSpace) leaveTextField();
    if (by == StopBy::kClick) {
      auto* b = w_.findChild<QToolButton*>("estop");
      const QPoint at = b->mapToGlobal(b->rect().center());
      XTestFakeMotionEvent(dpy_, -1, at.x(), at.y(), CurrentTime);
      XFlush(dpy_);
      QTest::qWait(60);  // the pointer is there before the press, as a hand's is
    }
    const double t0 = steadySeconds();
    if (by == StopBy::kClick) {
      XTestFakeButtonEvent(dpy_, 1, True, CurrentTime);
      XTestFakeButtonEvent(dpy_, 1, False, 30);
    } else {
      const unsigned code = XKeysymToKeycode(dpy_, by == StopBy::kEscape ? XK_Escape : XK_space);
      XTestFakeKeyEvent(dpy_, code, True, CurrentTime);
      XTestFakeKeyEvent(dpy_, code, False, 30);
    }
    XFlush(dpy_);
    double wire = -1;
    (void)QTest::qWaitFor(
        [&] {  // a press that sends nothing shows as wire < 0
          for (const auto& s : c_.drive().sentCommandsSince(t0))
            if (s.cmd == dev::arcos::kEStop) return wire = s.t, true;
          return false;
        },
        2000);
    return wire < 0 ? -1 : (wire - t0) * 1000;
  }

 private:
  /// Space is typed in a text field, by design: for the Space press the focus moves to a button
  /// of the same window (a file chooser opens with its name field focused).
  void leaveTextField() {
    QWidget* f = QApplication::focusWidget();
    if (!f || !gui::takesText(f)) return;
    for (auto* b : f->window()->findChildren<QAbstractButton*>())
      if (b->isVisible() && b->isEnabled() && b->focusPolicy() & Qt::TabFocus) {
        b->setFocus(Qt::TabFocusReason);
        (void)QTest::qWaitFor([&] { return b->hasFocus(); },
                              1000);  // best effort: the press checks the result
        return;
      }
  }

  console::ConsoleController& c_;
  gui::MainWindow& w_;
  Display* dpy_;
  bool dragging_ = false;
};

}  // namespace waymark
