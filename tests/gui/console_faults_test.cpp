// The console end to end on the built-in simulator, offscreen, when its devices fail: a robot
// picked up and put down elsewhere, a laser pulled or in trouble, a robot controller that
// restarts, and cameras that deliver late, out of order, frozen or not at all. The operator is
// told, the robot stops where it must, and the pose is not corrupted.
#include <QLabel>
#include <QPlainTextEdit>
#include <QtTest>

#include "console_fixture.h"
#include "device_panels.h"

using namespace waymark;
using dev::arcos::LinkState;

class ConsoleFaultsTest : public QObject, ConsoleFixture {
  Q_OBJECT

 private slots:
  void initTestCase() { QStandardPaths::setTestModeEnabled(true); }
  void init() { startConsole(); }
  void cleanup() { stopConsole(); }

  void aKidnappedRobotIsRelocalizedAndTheMapDoesNotSmear() {
    // The default room's walls are at x = -0.3 and 6.3, y = -0.3 and 4.5 (0.05 m cells).
    auto outside = [&] {
      const auto m = c_->map();
      int n = 0;
      for (int y = 0; y < m.grid.rows; ++y)
        for (int x = 0; x < m.grid.cols; ++x) {
          if (m.grid.at<uint8_t>(y, x) < 200 || m.grid.at<uint8_t>(y, x) == 255) continue;
          const double wx = m.grid_origin.x + (x + 0.5) * m.resolution_m,
                       wy = m.grid_origin.y + (y + 0.5) * m.resolution_m;
          n += wx < -0.6 || wx > 6.6 || wy < -0.6 || wy > 4.8;
        }
      return n;
    };
    auto error = [&] { return poseError(); };
    QVERIFY(QTest::qWaitFor([&] { return error() < 0.05; }, 5000));
    const int before = outside();
    // Picked up and put down 1.6 m away, turned by 40°; the console is not told.
    const auto t = *c_->sim().simTruePose();
    c_->sim().simKidnap({t.x + 1.4, t.y + 0.8, t.yaw + 0.7});
    QVERIFY2(
        QTest::qWaitFor([&] { return c_->relocalizations() == 1 && error() < 0.05; }, 6000),
        qPrintable(
            QString("error %1 m, relocalizations %2").arg(error()).arg(c_->relocalizations())));
    QTest::qWait(1500);  // scans go on being integrated at the right pose
    QCOMPARE(outside(), before);
    // The operator is told, in the log panel.
    auto logged = [&] {
      for (auto* e : w_->findChildren<QPlainTextEdit*>())
        if (e->toPlainText().contains("relocalized")) return true;
      return false;
    };
    QVERIFY(QTest::qWaitFor(logged, 2000));
  }

  void aPulledLaserStopsNavigationAndIsReconnectedWhenPluggedBack() {
    QVERIFY(QTest::qWaitFor([&] { return c_->laser().connected && c_->laser().scans > 5; }, 4000));
    QVERIFY(QTest::qWaitFor([&] { return c_->map().pose_valid; }, 4000));
    c_->drive().setGoal({4.5, 3.5});
    QVERIFY(QTest::qWaitFor([&] { return c_->robot().state.v_mps > 0.05; }, 5000));  // driving
    c_->sim().setLaserCableCut(true);
    QVERIFY(QTest::qWaitFor([&] { return !c_->laser().connected; }, 5000));
    QVERIFY(QString::fromStdString(c_->laser().error).contains("no scan"));
    // Navigation stopped: the map would go stale under the robot.
    QVERIFY(QTest::qWaitFor([&] { return std::abs(c_->robot().state.v_mps) < 0.01; }, 3000));
    const double x = c_->sim().simTruePose()->x, y = c_->sim().simTruePose()->y;
    QTest::qWait(1000);
    QVERIFY(std::hypot(c_->sim().simTruePose()->x - x, c_->sim().simTruePose()->y - y) < 0.02);
    c_->sim().setLaserCableCut(false);
    QVERIFY(QTest::qWaitFor([&] { return c_->laser().connected; }, 8000));
    const uint64_t scans = c_->laser().scans;
    QVERIFY(QTest::qWaitFor([&] { return c_->laser().scans > scans + 10; }, 4000));
    QVERIFY(c_->laser().error.empty());
  }

  void aLaserReportingTroubleStopsNavigationAndScansAgainOnceWell() {
    QVERIFY(QTest::qWaitFor([&] { return c_->laser().connected && c_->laser().scans > 5; }, 4000));
    QVERIFY(QTest::qWaitFor([&] { return c_->map().pose_valid; }, 4000));
    c_->drive().setGoal({4.5, 3.5});
    QVERIFY(QTest::qWaitFor([&] { return c_->robot().state.v_mps > 0.05; }, 5000));
    c_->sim().setSimLaserError("50");
    QVERIFY(QTest::qWaitFor([&] { return !c_->laser().connected; }, 3000));
    QVERIFY2(QString::fromStdString(c_->laser().error).contains("status 50 (hardware trouble)"),
             c_->laser().error.c_str());
    QVERIFY(QTest::qWaitFor([&] { return std::abs(c_->robot().state.v_mps) < 0.01; }, 3000));
    QCOMPARE(int(c_->map().nav_state), int(plan::NavState::kStopped));
    // It stays down while in trouble (the reconnects are refused with the same status)...
    QTest::qWait(1500);
    QVERIFY(!c_->laser().connected);
    // ...and scans again once well.
    c_->sim().setSimLaserError("");
    QVERIFY(QTest::qWaitFor([&] { return c_->laser().connected; }, 5000));
    const uint64_t scans = c_->laser().scans;
    QVERIFY(QTest::qWaitFor([&] { return c_->laser().scans > scans + 10; }, 4000));
  }

  void aRebootedRobotIsConnectedAgainAndThePoseDoesNotJumpWithItsOdometry() {
    double worst = 0;
    auto error = [&] { return poseError(&worst); };
    QVERIFY(QTest::qWaitFor([&] { return error() < 0.05; }, 5000));
    // Away from where the odometry started, so that its restart at the origin is a jump.
    QVERIFY(c_->drive().holdMotion(0.3, 0.0));
    QTest::qWait(2000);
    c_->drive().releaseMotion();
    QTest::qWait(800);
    QVERIFY(QTest::qWaitFor([&] { return error() < 0.05; }, 3000));
    worst = 0;
    const int resets = c_->odometryResets();
    c_->sim().simRebootRobot(1.0);
    QVERIFY(QTest::qWaitFor(
        [&] {
          error();
          return c_->robot().link == LinkState::kLost;
        },
        4000));
    QVERIFY2(QTest::qWaitFor(
                 [&] {
                   error();
                   return c_->robot().link == LinkState::kConnected;
                 },
                 15000),
             "the console did not connect again to the restarted robot");
    QVERIFY(QTest::qWaitFor(
        [&] {
          error();
          return c_->odometryResets() > resets;
        },
        3000));
    QTest::qWait(1000);
    error();
    QVERIFY2(
        worst < 0.1,
        qPrintable(QString("the pose moved %1 m from the truth through the reboot").arg(worst)));
    // The robot drives again once connected.
    QVERIFY(c_->drive().holdMotion(0.2, 0.0));
    QVERIFY(QTest::qWaitFor([&] { return c_->robot().state.v_mps > 0.05; }, 3000));
    c_->drive().releaseMotion();
  }

  void lateAndOutOfOrderFramesAreShownAndTheirPosesAppliedAtTheirCaptureTime() {
    double worst = 0;
    auto error = [&] { return poseError(&worst); };
    QVERIFY(QTest::qWaitFor([&] { return error() < 0.05; }, 5000));
    // Late: every ceiling frame arrives 300 ms after it was taken, while the robot drives at
    // 0.4 m/s (stamped on arrival, each would put the robot 12 cm behind where it is).
    c_->sim().setSimCameraFault(console::CameraRole::kCeiling, 3);
    // The console calls the frames LATE (its own bound, kLateMs): the fault is in effect.
    QVERIFY(QTest::qWaitFor(
        [&] {
          const auto cs = c_->cameras().cameraStatus().at(0);
          return cs.late_ms > cs.kLateMs;
        },
        15000));
    worst = 0;
    QVERIFY(c_->drive().holdMotion(0.4, 0.0));
    for (int i = 0; i < 25; ++i) {
      QTest::qWait(100);
      error();
    }
    c_->drive().releaseMotion();
    const double late_ms = c_->cameras().cameraStatus().at(0).late_ms;
    // The frames cannot come sooner than the 300 ms they are held back; how much later a busy
    // machine delivers them is no fault of the console's.
    QVERIFY2(late_ms > 280, qPrintable(QString("late %1 ms").arg(late_ms)));
    qInfo("late frames: worst %.1f cm", worst * 100);
    QVERIFY2(worst < 0.06,
             qPrintable(QString("pose %1 m from the truth with late frames").arg(worst)));
    QVERIFY(QTest::qWaitFor(
        [&] {
          for (auto* l : w_->connectionPanel()->findChildren<QLabel*>())
            if (l->text().contains("LATE: frames arrive")) return true;
          return false;
        },
        2000));
    // Out of order: each pair of frames swapped. The older one is shown, not used.
    const auto swapped_before = c_->cameras().cameraStatus().at(0).out_of_order;
    c_->sim().setSimCameraFault(console::CameraRole::kCeiling, 4);
    // The new fault is in effect when the console has seen a frame out of order (an event, not a
    // lateness that a busy machine's delivery could keep up).
    QVERIFY(QTest::qWaitFor(
        [&] { return c_->cameras().cameraStatus().at(0).out_of_order > swapped_before; }, 15000));
    worst = 0;
    QVERIFY(c_->drive().holdMotion(-0.4, 0.0));
    for (int i = 0; i < 25; ++i) {
      QTest::qWait(100);
      error();
    }
    c_->drive().releaseMotion();
    QVERIFY(c_->cameras().cameraStatus().at(0).out_of_order > 10);
    qInfo("out of order: worst %.1f cm", worst * 100);
    QVERIFY2(worst < 0.06,
             qPrintable(QString("pose %1 m from the truth with frames out of order").arg(worst)));
    c_->sim().setSimCameraFault(console::CameraRole::kCeiling, 0);
    const uint64_t swapped = c_->cameras().cameraStatus().at(0).out_of_order;
    QTest::qWait(1000);
    QVERIFY(c_->cameras().cameraStatus().at(0).out_of_order <= swapped + 1);
  }

  void aFrozenCameraIsDetectedAndItsStalePoseIsNotTrusted() {
    auto error = [&] { return poseError(); };
    QVERIFY(QTest::qWaitFor([&] { return error() < 0.05; }, 5000));
    c_->sim().setSimCameraFault(console::CameraRole::kCeiling, 1);
    QVERIFY(QTest::qWaitFor([&] { return c_->cameras().cameraStatus().at(0).frozen; }, 2000));
    // Driving on: the frozen frame shows where the robot was. Odometry carries the pose; the
    // stale codes neither pull it back nor relocalize it there.
    QVERIFY(c_->drive().holdMotion(0.3, 0.0));
    QTest::qWait(2500);
    c_->drive().releaseMotion();
    QVERIFY2(error() < 0.1, qPrintable(QString("pose error %1 m while frozen").arg(error())));
    QCOMPARE(c_->relocalizations(), 0);
    c_->sim().setSimCameraFault(console::CameraRole::kCeiling, 0);
    QVERIFY(QTest::qWaitFor([&] { return !c_->cameras().cameraStatus().at(0).frozen; }, 2000));
    // Disconnected, then back: reported, and frames again.
    c_->sim().setSimCameraFault(console::CameraRole::kCeiling, 2);
    QVERIFY(QTest::qWaitFor([&] { return !c_->cameras().camera().error.empty(); }, 2000));
    c_->sim().setSimCameraFault(console::CameraRole::kCeiling, 0);
    QVERIFY(QTest::qWaitFor([&] { return c_->cameras().camera().error.empty() && error() < 0.05; },
                            4000));
  }
};

QTEST_MAIN(ConsoleFaultsTest)
#include "console_faults_test.moc"
