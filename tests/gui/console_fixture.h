// The console with its window, offscreen (on the built-in simulator, connected to the simulated
// robot over its pty, or with the options a test gives): what the console's GUI tests start and
// stop.
#pragma once

#include <QCoreApplication>
#include <QDir>
#include <QtTest>

#include <cmath>
#include <memory>

#include "console/console_controller.h"
#include "device_panels.h"
#include "gui/main_window.h"

namespace waymark {

class ConsoleFixture {
 protected:
  std::unique_ptr<console::ConsoleController> c_;
  std::unique_ptr<gui::MainWindow> w_;

  /// The fused pose's distance from the simulator's truth (1e9 before there is a pose); the
  /// worst so far into *worst.
  double poseError(double* worst = nullptr) const {
    const auto m = c_->map();
    const auto t = c_->sim().simTruePose();
    const double e = m.pose_valid && t ? std::hypot(m.pose.x - t->x, m.pose.y - t->y) : 1e9;
    if (worst && e < 1e8) *worst = std::max(*worst, e);
    return e;
  }

  /// The robot connected, and the window has seen it (its refresh enabled the teleop keys): a
  /// key pressed before that refresh drives nothing, as it should, which on a busy machine is
  /// long enough after the link itself came up for a test's first key to be lost.
  bool waitConnected(int ms = 8000) {
    return QTest::qWaitFor(
        [&] {
          return c_->robot().link == dev::arcos::LinkState::kConnected &&
                 (!w_ || w_->teleopPanel()->drivable());
        },
        ms);
  }

  /// The console with these options, started, its window shown.
  void openConsole(const console::ConsoleOptions& o) {
    c_ = std::make_unique<console::ConsoleController>(o);
    QVERIFY(c_->start());
    w_ = std::make_unique<gui::MainWindow>(*c_);
    w_->show();
    QVERIFY(QTest::qWaitForWindowExposed(w_.get()));
  }

  /// From a test's init(): the console on the simulator, its window shown, the robot connected.
  void startConsole() {
    console::ConsoleOptions o;  // simulator
    o.teleop_period_ms = 100;
    o.record_dir =
        (QDir::tempPath() + QString("/waymark-gui-rec-%1").arg(QCoreApplication::applicationPid()))
            .toStdString();
    openConsole(o);
    if (QTest::currentTestFailed()) return;
    QVERIFY2(waitConnected(), "the console did not connect to the simulated robot over its pty");
  }

  void stopConsole() {
    w_.reset();
    if (c_) c_->shutdown();
    c_.reset();
  }
};

}  // namespace waymark
