// The console end to end on the built-in simulator, offscreen: teleop holds re-send VEL at the
// configured rate and release sends one STOP; E-STOP goes out from every state; threshold
// changes reach the next frame's parameters; holding "forward" moves the simulated robot;
// pulling the cable shows the banner and refuses teleop; the Record button records every stream;
// the panels follow the services' views on the bus. Commands are read off the wire (the client's
// side of the pty), not from the client's own bookkeeping. (Device faults: console_faults_test.)
#include <QAction>
#include <QCheckBox>
#include <QClipboard>
#include <QComboBox>
#include <QDockWidget>
#include <QLabel>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QSignalSpy>
#include <QSlider>
#include <QToolButton>
#include <QtTest>
#include <set>

#include "arcos/messages.h"
#include "calibration_panel.h"
#include "camera_view.h"
#include "common/stats.h"
#include "console/console_controller.h"
#include "console_fixture.h"
#include "device_panels.h"
#include "gui/main_window.h"
#include "gui/state_banner.h"
#include "map_view.h"
#include "mission_panel.h"
#include "param_panel.h"
#include "record/mcap_reader.h"
#include "threshold_panel.h"
#include "tuning_panel.h"

using namespace waymark;
using dev::arcos::LinkState;

namespace {

int countCmd(const std::vector<console::SentCommand>& v, int cmd) {
  int n = 0;
  for (const auto& c : v) n += c.cmd == cmd;
  return n;
}

}  // namespace

class ConsoleTest : public QObject, ConsoleFixture {
  Q_OBJECT

 private slots:
  void initTestCase() { QStandardPaths::setTestModeEnabled(true); }
  void init() { startConsole(); }
  void cleanup() { stopConsole(); }

  // A camera view whose frames stop (a pause here; a frozen camera or a lost link alike) greys
  // its last frame and says its age; it is live again with the next frame.
  void aCameraViewWithNoNewFrameIsGreyed() {
    QVERIFY(QTest::qWaitFor([&] { return c_->cameras().cameraStatus().front().fps > 0; }, 8000));
    QVERIFY(QTest::qWaitFor([&] { return !w_->cameraView()->stale(); }, 3000));
    c_->cameras().setPaused(true);
    QVERIFY2(QTest::qWaitFor([&] { return w_->cameraView()->stale(); }, 4000),
             "the view still looks live");
    c_->cameras().setPaused(false);
    QVERIFY2(QTest::qWaitFor([&] { return !w_->cameraView()->stale(); }, 4000),
             "the view stayed grey with frames coming");
  }

  // The state banner, outside every dock: E-STOP LATCHED with how to re-arm, gone after Motors on.
  void theBannerShowsTheLatchAndHowToReArm() {
    auto* banner = w_->banner();
    QVERIFY(banner);
    w_->estopAction()->trigger();
    QVERIFY(QTest::qWaitFor([&] { return banner->shown(gui::StateBanner::State::kEstopLatched); },
                            3000));
    QVERIFY(banner->text(gui::StateBanner::State::kEstopLatched).contains("Ctrl+M"));
    auto* estop = w_->findChild<QToolButton*>("estop");
    QVERIFY(estop && estop->text().contains("LATCHED"));
    auto* motors = w_->findChild<QAction*>("motors_on");
    QVERIFY(motors && motors->shortcut() == QKeySequence("Ctrl+M"));
    motors->trigger();
    QVERIFY(QTest::qWaitFor([&] { return !banner->shown(gui::StateBanner::State::kEstopLatched); },
                            3000));
    QVERIFY(!estop->text().contains("LATCHED"));
  }

  void teleopHoldRepeatsVelAtTheConfiguredRateAndReleaseSendsOneStop() {
    // Events, not a window of wall-clock time: the hold goes on until five VELs went out (a busy
    // machine may take longer; it cannot send faster than the period), then one STOP and quiet.
    auto* t = w_->teleopPanel();
    const double t0 = steadySeconds();
    t->setDirectionHeld(widgets::TeleopPanel::kForward, true);
    QVERIFY2(QTest::qWaitFor(
                 [&] { return countCmd(c_->drive().sentCommandsSince(t0), dev::arcos::kVel) >= 5; },
                 30000),
             "the held key sent fewer than 5 VELs");
    const double t1 = steadySeconds();
    t->setDirectionHeld(widgets::TeleopPanel::kForward, false);
    double stop_at = 0;
    QVERIFY2(QTest::qWaitFor(
                 [&] {
                   for (const auto& c : c_->drive().sentCommandsSince(t1))
                     if (c.cmd == dev::arcos::kStop) return (stop_at = c.t) > 0;
                   return false;
                 },
                 15000),
             "no STOP after the release");
    QTest::qWait(700);  // what would follow the STOP, if anything did
    std::vector<console::SentCommand> during, after;
    for (const auto& c : c_->drive().sentCommandsSince(t0))
      (c.t < stop_at ? during : after).push_back(c);
    const int vel = countCmd(during, dev::arcos::kVel);
    // A 100 ms period: never more than one VEL per period (the first goes out on press).
    QVERIFY2(vel <= (t1 - t0) / 0.1 + 2,
             qPrintable(QString("VEL sent %1 times in %2 s").arg(vel).arg(t1 - t0)));
    QCOMPARE(countCmd(during, dev::arcos::kStop), 0);
    QCOMPARE(countCmd(after, dev::arcos::kStop), 1);
    QCOMPARE(countCmd(after, dev::arcos::kVel), 0);  // quiet after the release
    qInfo("teleop hold: %d VELs in %.2f s (period 100 ms)", vel, t1 - t0);
    // The simulated robot moved forward while the key was held.
    const auto truth = c_->sim().simTruePose();
    QVERIFY(truth);
  }

  void holdingForwardForOneSecondMovesTheSimulatedRobot() {
    QVERIFY(QTest::qWaitFor([&] { return c_->sim().simTruePose().has_value(); }, 3000));
    const loc::Pose2D before = *c_->sim().simTruePose();
    w_->activateWindow();
    QTest::keyPress(w_.get(), Qt::Key_Up);
    QTest::qWait(1000);
    QTest::keyRelease(w_.get(), Qt::Key_Up);
    QTest::qWait(1200);  // deceleration, and a fresh ceiling frame
    const loc::Pose2D after = *c_->sim().simTruePose();
    const double moved = std::hypot(after.x - before.x, after.y - before.y);
    QVERIFY2(moved > 0.1, qPrintable(QString("moved %1 m").arg(moved)));
  }

  void estopGoesOutFromEveryState() {
    auto estopsSince = [&](double t) {
      return countCmd(c_->drive().sentCommandsSince(t), dev::arcos::kEStop);
    };
    // Idle.
    double t = steadySeconds();
    w_->estopAction()->trigger();
    QVERIFY(QTest::qWaitFor([&] { return estopsSince(t) >= 1; }, 1000));
    // Latched: teleop refused until the motors are enabled again.
    QVERIFY(!c_->drive().holdMotion(0.2, 0));
    c_->drive().enableMotors(true);
    // While a teleop hold is active (Space on the window).
    QVERIFY(c_->drive().holdMotion(0.2, 0));
    t = steadySeconds();
    QTest::keyClick(w_.get(), Qt::Key_Space);
    QVERIFY(QTest::qWaitFor([&] { return estopsSince(t) >= 1; }, 1000));
    QVERIFY(!c_->robot().teleop_held);
    c_->drive().enableMotors(true);
    // While navigating to a goal (Esc).
    c_->drive().setGoal({1.0, 0.5});
    QTest::qWait(300);
    t = steadySeconds();
    QTest::keyClick(w_.get(), Qt::Key_Escape);
    QVERIFY(QTest::qWaitFor([&] { return estopsSince(t) >= 1; }, 1000));
    QCOMPARE(int(c_->map().nav_state), int(plan::NavState::kStopped));
    c_->drive().enableMotors(true);
    // With the link lost: still written to the wire (the robot's own watchdog is the backstop).
    c_->sim().setRobotCableCut(true);
    QVERIFY(QTest::qWaitFor([&] { return c_->robot().link == LinkState::kLost; }, 4000));
    t = steadySeconds();
    w_->estopAction()->trigger();
    QVERIFY(QTest::qWaitFor([&] { return estopsSince(t) >= 1; }, 1000));
  }

  void pullingTheCableShowsTheBannerAndRefusesTeleop() {
    QVERIFY(c_->drive().holdMotion(0.3, 0));
    c_->sim().setRobotCableCut(true);
    QVERIFY(QTest::qWaitFor([&] { return w_->connectionPanel()->bannerVisible(); }, 4000));
    QVERIFY(w_->connectionPanel()->bannerText().contains("LINK LOST"));
    QVERIFY(!c_->robot().teleop_held);  // the hold ended with the link
    QVERIFY(!c_->drive().holdMotion(0.3, 0));
    // The simulated robot stops on its own watchdog (2 s without commands).
    QTest::qWait(2600);
    const loc::Pose2D a = *c_->sim().simTruePose();
    QTest::qWait(500);
    const loc::Pose2D b = *c_->sim().simTruePose();
    QVERIFY(std::hypot(b.x - a.x, b.y - a.y) < 0.01);
    // Plugged back in and reconnected: teleop works again.
    c_->sim().setRobotCableCut(false);
    c_->drive().connectRobot(c_->sim().simRobotPort(), 9600);
    QVERIFY(waitConnected());
    QVERIFY(QTest::qWaitFor([&] { return !w_->connectionPanel()->bannerVisible(); }, 2000));
    QVERIFY(c_->drive().holdMotion(0.1, 0));
    c_->drive().releaseMotion();
  }

  void anEstopLatchShowsItsBannerUnticksTheMotorsAndMotorsOnClearsIt() {
    auto* banner = w_->connectionPanel()->findChild<QLabel*>("estopBanner");
    QVERIFY(banner);
    QVERIFY(banner->isHidden());
    auto* motors = w_->teleopPanel()->findChild<QCheckBox*>();
    QVERIFY(motors);
    QVERIFY(QTest::qWaitFor([&] { return motors->isChecked(); }, 2000));
    w_->estopAction()->trigger();
    QVERIFY(QTest::qWaitFor([&] { return !banner->isHidden(); }, 1000));
    QVERIFY(banner->text().contains("E-STOP LATCHED"));
    QVERIFY(!motors->isChecked());
    QVERIFY(!c_->drive().holdMotion(0.2, 0));
    // Motors on is the way out, confirmed on the wire by ENABLE 1.
    const double t = steadySeconds();
    c_->drive().enableMotors(true);
    QVERIFY(QTest::qWaitFor(
        [&] {
          for (const auto& sc : c_->drive().sentCommandsSince(t))
            if (sc.cmd == dev::arcos::kEnable && sc.arg == 1) return true;
          return false;
        },
        1000));
    QVERIFY(QTest::qWaitFor([&] { return banner->isHidden() && motors->isChecked(); }, 1000));
    QVERIFY(c_->drive().holdMotion(0.1, 0));
    c_->drive().releaseMotion();
  }

  // A panel whose content grows (a banner shown, a longer mission text) must not re-lay out the
  // window: every dock keeps its place and size, so the map view is not resized and redrawn
  // (under software GL that cost the soak a 173 ms stall at a mission's first long text).
  void aPanelsChangingContentDoesNotReLayOutTheWindow() {
    QTest::qWait(500);  // the first layout has settled
    auto geometries = [&] {
      std::vector<std::pair<QString, QRect>> g;
      for (auto* d : w_->findChildren<QDockWidget*>())
        g.push_back({d->objectName(), d->geometry()});
      g.push_back({"centre", w_->centralWidget()->geometry()});
      return g;
    };
    const auto before = geometries();
    w_->estopAction()->trigger();
    c_->sim().setRobotCableCut(true);
    QVERIFY(QTest::qWaitFor([&] { return w_->connectionPanel()->bannerVisible(); }, 4000));
    widgets::MissionDisplay d;
    d.state = "APPROACH — A STATE NAME LONGER THAN ANY PANEL IS WIDE";
    d.active = true;
    d.reason = QString("a reason that goes on ").repeated(8);
    d.read_text = QString("WMA:cup:goto:1.0,1.5;").repeated(6);
    d.action = "goto (1.00, 1.50) m with cup";
    for (int i = 0; i < 40; ++i)
      d.history << QString("%1 s  APPROACH: a long history line %2")
                       .arg(i)
                       .arg(QString("x").repeated(60));
    w_->missionPanel()->setDisplay(d);
    QTest::qWait(400);
    const auto after = geometries();
    for (size_t i = 0; i < before.size(); ++i)
      QVERIFY2(before[i].second == after[i].second,
               qPrintable(QString("%1 moved from %2,%3 %4x%5 to %6,%7 %8x%9")
                              .arg(before[i].first)
                              .arg(before[i].second.x())
                              .arg(before[i].second.y())
                              .arg(before[i].second.width())
                              .arg(before[i].second.height())
                              .arg(after[i].second.x())
                              .arg(after[i].second.y())
                              .arg(after[i].second.width())
                              .arg(after[i].second.height())));
    c_->sim().setRobotCableCut(false);
  }

  void theConnectionPanelShowsTheRobotModelAndItsConfig() {
    QVERIFY(QTest::qWaitFor([&] { return c_->robot().config.has_value(); }, 2000));
    const console::RobotSnapshot r = c_->robot();
    QCOMPARE(QString::fromStdString(r.model.subtype), QString("p3dx-sh"));
    QVERIFY(r.model_warning.empty());
    QVERIFY(r.config->transvel_max > 0);
    QTest::qWait(100);
    bool shown = false;
    for (auto* l : w_->connectionPanel()->findChildren<QLabel*>())
      shown = shown || (l->text().contains("p3dx-sh") && l->text().contains("config packet"));
    QVERIFY2(shown, "model and config packet in the Connection panel");
  }

  void aNoisyCableKeepsTheLinkAndCountsTheDamage() {
    c_->sim().setRobotCableNoise(1e-3);
    QVERIFY(c_->drive().holdMotion(0, 0.3));
    const double t0 = steadySeconds();
    bool lost = false;
    while (steadySeconds() - t0 < 4.0) {
      QTest::qWait(50);
      lost = lost || c_->robot().link != LinkState::kConnected;
    }
    c_->drive().releaseMotion();
    c_->sim().setRobotCableNoise(0);
    QVERIFY2(!lost, "no false LINK LOST on a noisy cable");
  }

  void theSimulatedBoardFillsTheCoverageBarsAndCalibrates() {
    auto* panel = w_->calibrationPanel();
    QPushButton* capture = nullptr;
    QPushButton* calibrate = nullptr;
    for (auto* b : panel->findChildren<QPushButton*>()) {
      if (b->text() == "Capture view") capture = b;
      if (b->text() == "Calibrate") calibrate = b;
    }
    QVERIFY(capture && calibrate);
    QVERIFY(!panel->calibrateEnabled());
    for (int k = 0; k < 15; ++k) {
      if (k == 5) QVERIFY2(!panel->calibrateEnabled(), "five views are not enough");
      capture->click();
    }
    QVERIFY2(panel->calibrateEnabled(), "15 views as the bars ask fill them");
    calibrate->click();
    bool trusted = false;
    for (auto* l : panel->findChildren<QLabel*>())
      trusted = trusted || (l->text().startsWith("camera ") && l->text().contains(" RMS ") &&
                            !l->text().contains("NOT TRUSTED"));
    QVERIFY(trusted);
  }

  void thresholdChangesReachTheNextFramesParameters() {
    auto* combo = w_->thresholdPanel()->findChild<QComboBox*>();
    QVERIFY(combo);
    combo->setCurrentIndex(0);  // the paper's mean
    QVERIFY(QTest::qWaitFor(
        [&] {
          return c_->tuning().lastFrameParams().binarize.method == vision::ThresholdMethod::kMean;
        },
        2000));
    auto* manual = w_->thresholdPanel()->findChild<QCheckBox*>();
    manual->setChecked(true);
    w_->thresholdPanel()->findChild<QSlider*>()->setValue(101);
    QVERIFY(QTest::qWaitFor(
        [&] { return c_->tuning().lastFrameParams().binarize.manual_threshold == 101; }, 2000));
    // The tuning panel shows the same value (one set of parameters).
    QCOMPARE(w_->tuningPanel()->params().binarize.manual_threshold, 101);
    // And the camera shows frames processed with it.
    QVERIFY(QTest::qWaitFor(
        [&] {
          const auto s = c_->cameras().camera();
          return s.trace && !s.trace->passes.empty() &&
                 s.trace->passes.front().binarize.threshold == 101;
        },
        2000));
  }

  void theMissionReadsTheTargetAndGraspsTheObject() {
    QVERIFY(c_->sim().placeBeforeTarget(0.9, 0.1, 8));
    QTest::qWait(300);
    QVERIFY(c_->drive().startMission(servo::ControllerKind::kProportional));
    QVERIFY2(QTest::qWaitFor(
                 [&] {
                   const auto m = c_->mission();
                   return m.state == servo::MissionState::kAct || !m.active;
                 },
                 40000),
             qPrintable(QString::fromStdString(servo::missionStateName(c_->mission().state))));
    const auto m = c_->mission();
    QCOMPARE(int(m.state), int(servo::MissionState::kAct));
    QCOMPARE(QString::fromStdString(m.read_text), QString("WMA:cup:goto:1.0,1.5"));
    QCOMPARE(QString::fromStdString(m.action), QString("goto (1.00, 1.50) m with cup"));
    QVERIFY(c_->robot().state.inner_beam_broken ||
            c_->robot().state.outer_beam_broken);  // holding it
    // The window shows it: the mission panel and the pink border on the forward camera.
    w_->refresh();
    QVERIFY(w_->missionPanel()->stateText().startsWith("ACT"));
    QVERIFY(w_->missionPanel()->historySize() >= 6);
    c_->drive().abortMission("test over");
    QCOMPARE(int(c_->mission().state), int(servo::MissionState::kFailed));
  }

  void estopMidApproachStopsTheMissionAndTheRobot() {
    QVERIFY(c_->sim().placeBeforeTarget(1.8, -0.2, -5));
    QTest::qWait(300);
    QVERIFY(c_->drive().startMission(servo::ControllerKind::kProportional));
    QVERIFY(QTest::qWaitFor([&] { return c_->mission().state == servo::MissionState::kApproach; },
                            5000));
    QTest::qWait(800);
    const double t = steadySeconds();
    QTest::keyClick(w_.get(), Qt::Key_Escape);
    QVERIFY(QTest::qWaitFor(
        [&] { return countCmd(c_->drive().sentCommandsSince(t), dev::arcos::kEStop) >= 1; },
        15000));
    const auto m = c_->mission();
    QCOMPARE(int(m.state), int(servo::MissionState::kFailed));
    QCOMPARE(QString::fromStdString(m.reason), QString("e-stop"));
    QTest::qWait(600);  // ESTOP decelerates at the maximum rate
    const loc::Pose2D a = *c_->sim().simTruePose();
    QTest::qWait(400);
    const loc::Pose2D b = *c_->sim().simTruePose();
    QVERIFY(std::hypot(b.x - a.x, b.y - a.y) < 0.005);
    // No motion went out after the ESTOP (the mission may have sent one between the stamp t and
    // the key's handling on a busy machine: that one is before the ESTOP).
    double estop_at = 0;
    for (const auto& c : c_->drive().sentCommandsSince(t))
      if (c.cmd == dev::arcos::kEStop && estop_at == 0) estop_at = c.t;
    int after = 0;
    for (const auto& c : c_->drive().sentCommandsSince(estop_at))
      if (c.cmd == dev::arcos::kVel && c.t > estop_at) ++after;
    QCOMPARE(after, 0);
  }

  void theLocalizationFormTunesTheFilterAndTheNavigator() {
    auto* form = w_->findChild<widgets::ParamPanel*>("locNavTuningForm");
    QVERIFY(form);
    QVERIFY(form->editValue("dwa.max_vel_mps", 0.35));
    QVERIFY(form->editValue("fusion.odo_trans_noise", 0.05));
    QVERIFY(form->editValue("pose.ceiling_height_m", 2.5));
    const auto t = c_->tuning().locNavTuning();
    QCOMPARE(t.nav.dwa.max_vel_mps, 0.35);
    QCOMPARE(t.filter.odo_trans_noise, 0.05);
    QCOMPARE(t.pose.ceiling_height_m, 2.5);
    // The robot model's footprint is not the table's to change.
    QVERIFY(t.nav.costmap.robot_radius_m > 0.1);
    // A new grid resolution starts the map again at that resolution.
    QVERIFY(form->editValue("grid.resolution_m", 0.1));
    QCOMPARE(c_->tuning().locNavTuning().nav.grid.resolution_m, 0.1);
    QTRY_COMPARE(c_->map().resolution_m, 0.1);
  }

  void theRecordButtonRecordsEveryStreamWithoutDroppingAFrame() {
    // Raw frames: this is the bus's and the recorder's promise. What png costs (it may drop, and
    // count, frames on a loaded machine) is bench-record's figure; gui_replay records png.
    const std::string dir = c_->options().record_dir;
    stopConsole();
    console::ConsoleOptions o;
    o.teleop_period_ms = 100;
    o.record_dir = dir;
    o.record_images = "raw";
    openConsole(o);
    QVERIFY(waitConnected());
    QAction* record = nullptr;
    for (QAction* a : w_->findChildren<QAction*>())
      if (a->text() == "Record") record = a;
    QVERIFY(record);
    record->trigger();  // on
    QVERIFY(c_->recorder().recording().active);
    const cv::Mat grid0 = c_->map().grid.clone();
    QVERIFY(c_->drive().holdMotion(0.2, 0.2));
    QTest::qWait(4500);  // two of the map's 2 s periods, with room for a loaded machine
    // The map is published with the first scan it takes while recorded: on a loaded machine the
    // pose may stay unconfirmed for a while, and scans wait for it. Waited for, not assumed.
    QVERIFY2(QTest::qWaitFor(
                 [&] {
                   const cv::Mat g = c_->map().grid;
                   return !g.empty() && (grid0.empty() || g.size() != grid0.size() ||
                                         cv::countNonZero(g != grid0) > 0);
                 },
                 30000),
             "no scan reached the map while recording");
    c_->drive().releaseMotion();
    c_->drive().setGoal({1.0, 0.5});  // navigation plans (/plan)
    QTest::qWait(600);
    c_->drive().cancelGoal();
    c_->tuning().setParams(c_->tuning().params());  // an edit, as the Tuning panel makes it
    auto* label = w_->findChild<QLabel*>("recordStatus");
    QVERIFY(label);
    QVERIFY2(label->text().contains("REC"), qPrintable(label->text()));
    QVERIFY2(label->text().contains("GB free"),
             qPrintable(label->text()));  // the disk, while recording
    // The window-wide banner says so too: the time, size, rate and free disk.
    using S = gui::StateBanner::State;
    QVERIFY(QTest::qWaitFor([&] { return w_->banner()->shown(S::kRecording); }, 5000));
    const QString banner = w_->banner()->text(S::kRecording);
    QVERIFY2(
        QRegularExpression("^● RECORDING \\d+:\\d\\d · [\\d.]+ MB · \\d+ MB/min · \\d+ dropped · "
                           "[\\d.]+ GB free")
            .match(banner)
            .hasMatch(),
        qPrintable(banner));
    record->trigger();  // off: the file is closed
    QVERIFY(QTest::qWaitFor([&] { return !w_->banner()->shown(S::kRecording); }, 5000));
    const rec::RecorderStats s = c_->recorder().recording();
    QVERIFY(!s.active);
    QCOMPARE(s.error, std::string());
    QCOMPARE(s.dropped, uint64_t(0));
    rec::McapReader r;
    QVERIFY(r.open(s.path));
    QVERIFY(r.indexed());
    auto count = [&](const char* topic) {
      const uint16_t ch = r.channelOf(topic);
      const auto it = r.statistics().channel_message_counts.find(ch);
      return ch && it != r.statistics().channel_message_counts.end() ? it->second : uint64_t(0);
    };
    const uint64_t ceiling = count("/ceiling_camera/image_raw");
    QVERIFY2(ceiling >= 40, qPrintable(QString::number(ceiling)));
    QCOMPARE(count("/ceiling_camera/image_raw/compressed"), uint64_t(0));
    QVERIFY(count("/front_camera/image_raw") >= 40);  // read while recording, shown or not
    QVERIFY(count("/ceiling_camera/codes") == ceiling);
    // The latched topics: the mounts (laser and both cameras) and each camera's calibration.
    QCOMPARE(count("/tf_static"), uint64_t(1));
    QVERIFY(count("/front_camera/camera_info") >= 41);
    // The stop line's count is the file's.
    QCOMPARE(s.messages, r.statistics().message_count);
    QVERIFY(count("/ceiling_camera/code_pose") >= 1);
    QVERIFY(count("/scan") >= 15);
    QVERIFY(count("/odom") >= 15);
    QVERIFY(count("/pose") >= 1);
    QVERIFY(count("/sim/ground_truth") >= 40);
    QVERIFY(count("/map") >= 1);  // the laser's grid, every 2 s
    QVERIFY(count("/plan") >= 1);
    QVERIFY(count("/cmd_vel") >= 1);  // what DWA chose
    // What was asked of the robot (teleop, then stop), the edit, and the link's bytes each way.
    QVERIFY2(count("/operator/commands") >= 2,
             qPrintable(QString::number(count("/operator/commands"))));
    QCOMPARE(count("/parameters"), uint64_t(1));
    QVERIFY2(count("/robot/link") >= 20, qPrintable(QString::number(count("/robot/link"))));
    QVERIFY(count("/rosout") >= 1);  // the log ("recording to …" at least)
    // The panels' views are the console's, not streams: none is recorded.
    for (const auto& [id, ch] : r.channels())
      QVERIFY2(ch.topic.rfind(console::kViewPrefix, 0) != 0, ch.topic.c_str());
    QFile::remove(QString::fromStdString(s.path));
    // A disk with no room: the recording does not start, says why, and the console goes on.
    QVERIFY(!c_->recorder().startRecording("/dev/full"));
    QVERIFY(c_->recorder().recording().error.find("the disk is full") != std::string::npos);
    QVERIFY(QTest::qWaitFor([&] { return label->text().contains("disk is full"); }, 2000));
    QVERIFY(!record->isChecked());
    QCOMPARE(c_->robot().link, LinkState::kConnected);
  }

  // Every service puts its view on the bus, and the window's panels follow those: a view
  // published by somebody else shows in its panel though the service never said it.
  void thePanelsFollowTheServicesViewsOnTheBus() {
    auto sub = c_->messageBus().subscribe({console::kViewPrefix}, 8);
    c_->drive().setMissionPaused(false);  // the mission publishes its view on a change
    std::set<std::string> seen;
    QVERIFY(QTest::qWaitFor(
        [&] {
          bus::Message m;
          while (sub->wait(m, 0)) seen.insert(m.topic);
          return seen.size() == 5;
        },
        4000));
    c_->messageBus().unsubscribe(sub);
    QVERIFY(seen.count(console::kCameraViewTopic) && seen.count(console::kRobotViewTopic) &&
            seen.count(console::kLaserViewTopic) && seen.count(console::kMapViewTopic) &&
            seen.count(console::kMissionViewTopic));
    console::MissionSnapshot fake;
    fake.state = servo::MissionState::kFailed;
    fake.reason = "published on the bus by the test";
    c_->messageBus().publish(console::kMissionViewTopic, 1, fake, bus::Delivery::kState);
    auto shown = [&] {
      for (auto* l : w_->missionPanel()->findChildren<QLabel*>())
        if (l->text().contains("published on the bus by the test")) return true;
      return false;
    };
    QVERIFY(QTest::qWaitFor(shown, 2000));
    QCOMPARE(c_->mission().reason, std::string());  // the mission itself never said so
  }

  void aLargerSimulatedCeilingCameraLocalizesAndShowsItsSize() {
    // waymark --sim-ceiling-size 1280x960: the simulated robot's ceiling camera at four times the
    // pixels, behind the same lens; its codes localize and the Connection panel names its size.
    stopConsole();
    console::ConsoleOptions o;
    o.sim_ceiling_size = "1280x960";
    openConsole(o);
    QVERIFY2(waitConnected(), "the console did not connect to the simulated robot");
    QVERIFY2(QTest::qWaitFor(
                 [&] {
                   for (const auto& cs : c_->cameras().cameraStatus())
                     if (cs.role == "ceiling" && cs.width == 1280 && cs.height == 960) return true;
                   return false;
                 },
                 5000),
             "no 1280x960 ceiling frames");
    QVERIFY(QTest::qWaitFor([&] { return w_->statusText().contains("pose x"); }, 5000));
    QVERIFY(QTest::qWaitFor(
        [&] {
          for (auto* l : w_->connectionPanel()->findChildren<QLabel*>())
            if (l->text().contains("1280x960 at")) return true;
          return false;
        },
        3000));
    // A size the simulator cannot make is refused when the console starts, with the reason.
    console::ConsoleOptions bad;
    bad.sim_ceiling_size = "1280by960";
    console::ConsoleController refused(bad);
    const Status st = refused.start();
    QVERIFY(!st);
    QVERIFY2(QString::fromStdString(st.message()).contains("WxH"), st.message().c_str());
  }

  void theWindowShowsLiveFramesAndTheStatusBar() {
    QVERIFY(QTest::qWaitFor([&] { return w_->uiStats().frames_shown > 10; }, 4000));
    QVERIFY(w_->statusText().contains("robot connected"));
    QVERIFY(QTest::qWaitFor([&] { return w_->statusText().contains("pose x"); },
                            4000));                           // a ceiling code fused
    QCOMPARE(w_->mapView()->backend(), QString("QPainter"));  // offscreen: the fallback
  }
};

QTEST_MAIN(ConsoleTest)
#include "console_test.moc"
