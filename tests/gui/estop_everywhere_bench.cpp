// Benchmark (not a test): the E-STOP from each window of the console's list
// (app/gui/console_windows.h) to ESTOP on the simulated robot's wire.
//   tests/gui/run_under_xvfb.sh build/tests/gui/bench_estop_everywhere [PRESSES]
// For each entry and each way to stop (Esc, Space, a click on the E-STOP), PRESSES times (20 by
// default): re-arm, open the entry, press through the X server (XTest), and time from just
// before the press to the ESTOP packet's send stamp. Prints median / p99 / max per row and over
// all, next to the reference p99 <= 20 ms.
#include <QApplication>
#include <QtTest>

#include <cstdio>

#include "estop_everywhere.h"

using namespace waymark;

int main(int argc, char** argv) {
  QApplication app(argc, argv);
  QStandardPaths::setTestModeEnabled(true);
  const int presses = argc > 1 ? std::atoi(argv[1]) : 20;
  if (presses < 1) {
    std::fprintf(stderr, "usage: bench_estop_everywhere [PRESSES >= 1]  (under xvfb-run)\n");
    return 2;
  }
  Display* dpy = QGuiApplication::platformName() == "xcb" ? XOpenDisplay(nullptr) : nullptr;
  int ev, err, major, minor;
  if (!dpy || !XTestQueryExtension(dpy, &ev, &err, &major, &minor)) {
    std::fprintf(stderr,
                 "bench_estop_everywhere: needs an X server with XTest (run under xvfb-run)\n");
    return 77;
  }
  console::ConsoleController c(console::ConsoleOptions{});  // the simulator
  if (!c.start()) return 1;
  gui::MainWindow w(c);
  w.resize(1200, 900);
  w.show();
  w.activateWindow();
  if (!QTest::qWaitForWindowActive(&w) ||
      !QTest::qWaitFor([&] { return c.robot().link == dev::arcos::LinkState::kConnected; }, 8000)) {
    std::fprintf(stderr, "bench_estop_everywhere: the console did not connect to the simulator\n");
    return 1;
  }
  EstopEverywhere drive(c, w, dpy);
  std::vector<double> all;
  int missed = 0;
  std::printf("%-34s %-6s %5s %9s %9s %9s\n", "window", "by", "n", "median_ms", "p99_ms", "max_ms");
  for (const auto& e : gui::consoleWindows()) {
    for (StopBy by : {StopBy::kEscape, StopBy::kSpace, StopBy::kClick}) {
      if (by == StopBy::kClick && e.kind == gui::ConsoleWindow::Kind::kDrag) continue;
      std::vector<double> ms;
      std::string why;
      for (int i = 0; i < presses; ++i) {
        if (!drive.rearm()) break;
        QPointer<QWidget> opened = drive.open(e, &why);
        if (!opened) break;
        const double t = drive.press(by);
        drive.close(e, opened);
        if (t < 0)
          ++missed;
        else
          ms.push_back(t);
      }
      if (ms.empty()) {
        std::printf("%-34s %-6s  (%s)\n", e.name, stopByName(by),
                    why.empty() ? "no ESTOP" : why.c_str());
        continue;
      }
      all.insert(all.end(), ms.begin(), ms.end());
      std::printf("%-34s %-6s %5zu %9.2f %9.2f %9.2f\n", e.name, stopByName(by), ms.size(),
                  median(ms), percentile(ms, 99), *std::max_element(ms.begin(), ms.end()));
      std::fflush(stdout);
    }
  }
  if (!all.empty())
    std::printf(
        "all: %zu presses, %d without ESTOP within 2 s; median %.2f ms, p99 %.2f ms, max %.2f ms "
        "(reference: p99 <= 20 ms)\n",
        all.size(), missed, median(all), percentile(all, 99),
        *std::max_element(all.begin(), all.end()));
  w.close();
  c.shutdown();
  XCloseDisplay(dpy);
  return missed ? 1 : 0;
}
