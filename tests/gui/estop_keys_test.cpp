// The E-STOP keys under a real X server (xvfb-run): a key pressed through the X server (XTest,
// as a keyboard's press arrives) sends ESTOP on the wire while the window's thread is busy for
// 400 ms, so the press does not wait behind drawing. Space typed into a text field and keys
// pressed while another program's window is active stop nothing; the window's own key path then
// sends no second E-STOP for a press the watcher has sent. A teleop key held with X auto-repeat on
// is one command stream until it is let go. A click on the E-STOP button goes out the same way, and
// a click elsewhere stops nothing.
#include <QLineEdit>
#include <QToolButton>
#include <QtTest>

#include <atomic>
#include <functional>
#include <thread>

#include "arcos/messages.h"
#include "camera_view.h"
#include "common/stats.h"
#include "console/console_controller.h"
#include "estop_everywhere.h"
#include "gui/main_window.h"

#include <X11/Xlib.h>
#include <X11/extensions/XTest.h>
#include <X11/keysym.h>
#undef KeyPress
#undef KeyRelease

using namespace waymark;

namespace {

std::vector<double> estopTimes(const console::ConsoleController& c, double since) {
  std::vector<double> t;
  for (const auto& s : c.drive().sentCommandsSince(since))
    if (s.cmd == dev::arcos::kEStop) t.push_back(s.t);
  return t;
}

// A key press and release through the X server, from this process's own connection.
void pressKey(Display* dpy, KeySym sym) {
  const unsigned code = XKeysymToKeycode(dpy, sym);
  XTestFakeKeyEvent(dpy, code, True, CurrentTime);
  XTestFakeKeyEvent(dpy, code, False, 30);
  XFlush(dpy);
}

}  // namespace

class EstopKeysTest : public QObject, public XConsoleFixture {
  Q_OBJECT

  /// `press` from another thread 100 ms into a 400 ms stall of the window's thread (a slow
  /// render, say): the ESTOP must reach the wire while the window is still stalled, not wait for
  /// it. The order of events is what is checked; the milliseconds are printed
  /// (bench_estop_everywhere measures them). On a loaded machine the press itself can come after
  /// the stall is over, and such a trial proves nothing: it is made again, up to five times.
  /// Returns when the press was made (steady s).
  double pressDuringAStall(const char* what, std::function<void()> press) {
    for (int trial = 1;; ++trial) {
      const double t0 = steadySeconds();
      std::atomic<double> pressed{0}, stall_end{0};
      QTimer::singleShot(0, [&] {
        std::this_thread::sleep_for(std::chrono::milliseconds(400));
        stall_end = steadySeconds();
      });
      std::thread hand([&] {
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
        pressed = steadySeconds();
        press();
      });
      QTest::qWait(5);  // the busy job runs in here
      const bool sent = QTest::qWaitFor([&] { return !estopTimes(*c_, t0).empty(); }, 15000);
      hand.join();
      if (!QTest::qWaitFor([&] { return stall_end > 0; }, 15000)) {
        QTest::qFail("the window's stall never ended", __FILE__, __LINE__);
        return pressed;
      }
      if (!sent) {
        QTest::qFail("no ESTOP on the wire", __FILE__, __LINE__);
        return pressed;
      }
      const double wire = estopTimes(*c_, t0).front();
      qInfo(
          "%s 100 ms into a 400 ms stall of the window (trial %d): pressed %.0f ms before the "
          "stall ended, ESTOP on "
          "the wire %.2f ms after the press",
          what, trial, (stall_end - pressed) * 1000, (wire - pressed) * 1000);
      if (pressed < stall_end - 0.02 || trial == 5) {
        if (!(wire < stall_end))
          QTest::qFail("the ESTOP waited for the window's thread", __FILE__, __LINE__);
        return pressed;
      }
      // The press came as the stall ended: re-armed, and again.
      c_->drive().enableMotors(true);
      if (!QTest::qWaitFor([&] { return !c_->robot().estop_latched; }, 15000)) {
        QTest::qFail("the motors were not re-armed", __FILE__, __LINE__);
        return pressed;
      }
      QTest::qWait(600);  // the window has handled what the late press did to it
    }
  }

 private slots:
  void initTestCase() { openXConsole(); }
  void cleanupTestCase() { closeXConsole(); }

  void escapeGoesOutWhileTheWindowIsBusy() {
    QTest::qWait(200);
    pressDuringAStall("Escape", [&] { pressKey(dpy_, XK_Escape); });
    c_->drive().enableMotors(true);
  }

  void theButtonGoesOutWhileTheWindowIsBusy() {
    auto* button = w_->findChild<QToolButton*>("estop");
    QVERIFY(button);
    const QPoint at = button->mapToGlobal(button->rect().center());
    XTestFakeMotionEvent(dpy_, -1, at.x(), at.y(), CurrentTime);
    XFlush(dpy_);
    QTest::qWait(
        300);  // the pointer is there, and the window has told the watcher where the button is
    const double t0 = steadySeconds();
    const double pressed = pressDuringAStall("E-STOP button clicked", [&] {
      XTestFakeButtonEvent(dpy_, 1, True, CurrentTime);
      XTestFakeButtonEvent(dpy_, 1, False, 30);
      XFlush(dpy_);
    });
    if (QTest::currentTestFailed()) return;
    // The click reaches the window's button too, once the stall is over (300 ms after the
    // press): it sends no second ESTOP. (The latch's watchdog feed repeats ESTOP every 500 ms.)
    QTest::qWait(400);
    for (double t : estopTimes(*c_, t0))
      QVERIFY2(
          t - pressed < 0.05 || t - pressed > 0.45,
          qPrintable(QString("a second ESTOP %1 ms after the press").arg((t - pressed) * 1000)));
    c_->drive().enableMotors(true);
    // A click elsewhere in the window stops nothing.
    const QPoint off = w_->mapToGlobal(w_->rect().center());
    XTestFakeMotionEvent(dpy_, -1, off.x(), off.y(), CurrentTime);
    const double t1 = steadySeconds();
    XTestFakeButtonEvent(dpy_, 1, True, CurrentTime);
    XTestFakeButtonEvent(dpy_, 1, False, 30);
    XFlush(dpy_);
    QTest::qWait(400);
    QVERIFY(estopTimes(*c_, t1).empty());
  }

  void keysInAnotherApplicationStopNothing() {
    // Another X client's window has the focus (this connection's, as another program's would):
    // neither Escape nor Space stops the robot from there.
    const Window other =
        XCreateSimpleWindow(dpy_, DefaultRootWindow(dpy_), 0, 0, 300, 200, 0, 0, 0);
    XMapRaised(dpy_, other);
    XSync(dpy_, False);
    QTest::qWait(100);  // mapped before it can take the focus
    XSetInputFocus(dpy_, other, RevertToParent, CurrentTime);
    XSync(dpy_, False);
    QVERIFY(QTest::qWaitFor(
        [] { return QGuiApplication::applicationState() != Qt::ApplicationActive; }, 3000));
    const double t0 = steadySeconds();
    pressKey(dpy_, XK_space);
    pressKey(dpy_, XK_Escape);
    QTest::qWait(400);
    XDestroyWindow(dpy_, other);
    XSync(dpy_, False);
    QVERIFY(estopTimes(*c_, t0).empty());
  }

  void spaceInATextFieldTypes() {
    // A text field in a window of the console's own (a dialog's, say): Space types there.
    QLineEdit field;
    field.show();
    field.activateWindow();
    QVERIFY(QTest::qWaitForWindowActive(&field));
    QTRY_VERIFY(field.hasFocus());
    double t0 = steadySeconds();
    pressKey(dpy_, XK_space);
    QTest::qWait(400);
    QVERIFY(estopTimes(*c_, t0).empty());
    QVERIFY(field.text().contains(' '));
    field.hide();
    // Back in the console, a text field of its own with the focus: Space types, Escape stops.
    auto* port = w_->findChild<QLineEdit*>();
    QVERIFY(port);
    w_->activateWindow();
    QVERIFY(QTest::qWaitForWindowActive(w_.get()));
    port->setFocus();
    QTRY_VERIFY(port->hasFocus());
    t0 = steadySeconds();
    pressKey(dpy_, XK_space);
    QTest::qWait(400);
    QVERIFY(estopTimes(*c_, t0).empty());
    pressKey(dpy_, XK_Escape);
    QVERIFY(QTest::qWaitFor([&] { return !estopTimes(*c_, t0).empty(); }, 1000));
    c_->drive().enableMotors(true);
  }

  void aHeldTeleopKeyIsOneCommandStream() {
    // Each teleop key held 3 s through the X server with auto-repeat on (X then sends release +
    // press pairs): no STOP and no zero velocity until the key is let go, then the STOP.
    w_->activateWindow();
    QVERIFY(QTest::qWaitForWindowActive(w_.get()));
    w_->cameraView()->setFocus();
    QTRY_VERIFY(w_->cameraView()->hasFocus());
    XAutoRepeatOn(dpy_);
    XKeyboardState ks;
    XGetKeyboardControl(dpy_, &ks);
    QVERIFY2(ks.global_auto_repeat == AutoRepeatModeOn, "the X server's auto-repeat is off");
    using dev::arcos::kStop;
    for (KeySym key : {XK_Up, XK_Down, XK_Left, XK_Right, XK_w, XK_s, XK_a, XK_d}) {
      c_->drive().enableMotors(true);
      QVERIFY(QTest::qWaitFor(
          [&] { return !c_->robot().estop_latched && c_->robot().state.motors_enabled; }, 3000));
      const unsigned code = XKeysymToKeycode(dpy_, key);
      const double t0 = steadySeconds();
      XTestFakeKeyEvent(dpy_, code, True, CurrentTime);
      XFlush(dpy_);
      QTest::qWait(3000);  // the hold
      const double released = steadySeconds();
      XTestFakeKeyEvent(dpy_, code, False, CurrentTime);
      XFlush(dpy_);
      int motion = 0;
      for (const auto& sc : c_->drive().sentCommandsSince(t0)) {
        if (sc.t >= released) break;
        QVERIFY2(sc.cmd != kStop, qPrintable(QString("a STOP %1 s into the hold of %2")
                                                 .arg(sc.t - t0)
                                                 .arg(XKeysymToString(key))));
        const bool vel = sc.cmd == dev::arcos::kVel || sc.cmd == dev::arcos::kRVel;
        if (vel && sc.arg != 0) ++motion;
        // A forward/back key moves, a turn key turns: its own command is never zero.
        const bool turn = key == XK_Left || key == XK_Right || key == XK_a || key == XK_d;
        if (sc.cmd == (turn ? dev::arcos::kRVel : dev::arcos::kVel))
          QVERIFY2(sc.arg != 0, qPrintable(QString("a zero command %1 s into the hold of %2")
                                               .arg(sc.t - t0)
                                               .arg(XKeysymToString(key))));
      }
      QVERIFY2(motion >= 10, qPrintable(QString("%1 motion commands in a 3 s hold of %2")
                                            .arg(motion)
                                            .arg(XKeysymToString(key))));
      QVERIFY2(QTest::qWaitFor(
                   [&] {
                     for (const auto& sc : c_->drive().sentCommandsSince(released))
                       if (sc.cmd == kStop) return true;
                     return false;
                   },
                   15000),
               "no STOP after the release");
      QTest::qWait(200);  // the STOP's echo settles before the next key
    }
  }
};

QTEST_MAIN(EstopKeysTest)
#include "estop_keys_test.moc"
