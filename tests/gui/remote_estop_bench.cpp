// Benchmark: the E-STOP from a remote console's key press to ESTOP on the robot's wire.
//   xvfb-run -a build/tests/gui/bench_remote_estop build/app/waymark-agent [PRESSES]
// A waymark-agent runs the simulator on loopback; the console (its window shown and active) is
// attached to it as a remote. Each press is Escape through the X server (XTest, as a keyboard's
// press arrives), stamped just before it is made; its end is the agent's link tap stamping the
// ESTOP packet on its way to the robot, seen by a watcher attached to the agent directly. Both
// stamps are this machine's wall clock. After each press the motors are enabled again (the
// agent's /motors/enable) before the next.
#include <QApplication>
#include <QtTest>

#include <algorithm>
#include <cstdio>

#include "common/stats.h"
#include "console/console_controller.h"
#include "gui/main_window.h"
#include "remote_fixture.h"

#include <X11/Xlib.h>
#include <X11/extensions/XTest.h>
#include <X11/keysym.h>

using namespace waymark;

int main(int argc, char** argv) {
  QApplication app(argc, argv);
  QStandardPaths::setTestModeEnabled(true);
  if (argc < 2) {
    std::fprintf(stderr, "usage: bench_remote_estop WAYMARK_AGENT [PRESSES]  (under xvfb-run)\n");
    return 2;
  }
  const int presses = argc > 2 ? std::max(1, std::atoi(argv[2])) : 200;
  Display* dpy = QGuiApplication::platformName() == "xcb" ? XOpenDisplay(nullptr) : nullptr;
  int ev, err, major, minor;
  if (!dpy || !XTestQueryExtension(dpy, &ev, &err, &major, &minor)) {
    std::fprintf(stderr, "bench_remote_estop: needs an X server with XTest (run under xvfb-run)\n");
    return 77;
  }
  AgentProcess agent;
  if (const QString why = agent.start(argv[1], "bench"); !why.isEmpty()) {
    std::fprintf(stderr, "bench_remote_estop: %s\n", qPrintable(why));
    return 1;
  }
  Watcher watcher;
  watcher.start(agent.url());
  console::ConsoleOptions o;
  o.agent_url = agent.url().toStdString();
  o.agent_token = "bench";
  console::ConsoleController c(o);
  if (!c.start()) return 1;
  gui::MainWindow w(c);
  w.show();
  w.activateWindow();
  if (!QTest::qWaitForWindowActive(&w) ||
      !QTest::qWaitFor([&] { return c.robot().link == dev::arcos::LinkState::kConnected; },
                       10000) ||
      !QTest::qWaitFor([&] { return watcher.odometry() > 0; }, 10000)) {
    std::fprintf(stderr, "bench_remote_estop: the console or the watcher did not attach\n");
    return 1;
  }
  QTest::qWait(1000);
  const unsigned code = XKeysymToKeycode(dpy, XK_Escape);
  std::vector<double> ms;
  int missed = 0, again = 0;  // presses not seen on the wire; a latch set again after Motors on
  for (int k = 0; k < presses; ++k) {
    const uint64_t t0 = bus::wallNs(steadySeconds());
    XTestFakeKeyEvent(dpy, code, True, CurrentTime);
    XTestFakeKeyEvent(dpy, code, False, 60);
    XFlush(dpy);
    if (QTest::qWaitFor([&] { return !watcher.sentAfter(Watcher::kEStop, t0).empty(); }, 2000))
      ms.push_back((watcher.sentAfter(Watcher::kEStop, t0).front() - t0) * 1e-6);
    else
      ++missed;
    // Motors on again; then quiet (no ESTOP on the wire for 300 ms) before the next press, so
    // that a second E-STOP of the same press (the window's own key path) is not taken for the
    // next press's.
    bool enabled = false;
    for (int attempt = 0; attempt < 3 && !enabled; ++attempt) {
      c.drive().enableMotors(true);
      enabled = QTest::qWaitFor([&] { return !c.robot().estop_latched; }, 2000);
      if (!enabled) ++again;
    }
    if (!enabled) {
      std::fprintf(
          stderr,
          "bench_remote_estop: the agent did not enable the motors again (press %d); the log:\n",
          k);
      for (const auto& l : c.takeLog()) std::fprintf(stderr, "  %s\n", l.text.c_str());
      return 1;
    }
    uint64_t quiet_from = bus::wallNs(steadySeconds());
    for (double start = steadySeconds(); steadySeconds() - start < 0.3;) {
      QTest::qWait(50);
      if (!watcher.sentAfter(Watcher::kEStop, quiet_from).empty()) {
        quiet_from = bus::wallNs(steadySeconds());
        start = steadySeconds();
        ++again;
      }
    }
  }
  std::sort(ms.begin(), ms.end());
  const double p99 = percentile(ms, 99);
  std::printf(
      "E-STOP, remote console's key press (Escape through the X server) -> ESTOP on the robot's "
      "wire, "
      "console -> agent over loopback, %zu presses (%d not seen, %d latched again after Motors "
      "on): median %.2f ms, "
      "p99 %.2f ms, max %.2f ms (target p99 <= 50 ms); %s\n",
      ms.size(), missed, again, median(ms), p99, ms.empty() ? 0.0 : ms.back(),
      w.estopKeysDirect() ? "keys read by the E-STOP thread" : "keys read by the window");
  c.shutdown();
  agent.stop();
  XCloseDisplay(dpy);
  return missed == 0 && p99 <= 50 ? 0 : 1;
}
