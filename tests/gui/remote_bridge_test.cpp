// The console attached to a robot that is not Waymark's: a ROS 2 robot as foxglove_bridge shows it,
// played by the Foxglove protocol's reference server (tests/interop/bridge/ros_robot.mjs, node)
// under a ROS robot's topic names, set with --agent-topics. The console, offscreen with its
// window, runs the QR pipeline and the ceiling localization on the streamed frames, builds the
// map from the streamed scans, and drives the robot with geometry_msgs/msg/Twist on /cmd_vel
// (re-sent while held, a zero Twist on release and on E-STOP), which the reference server
// decodes with ROS 2's own definition.
#include <QProcess>
#include <QtTest>

#include "common/stats.h"
#include "console_fixture.h"

using namespace waymark;

class RemoteBridgeTest : public QObject, public ConsoleFixture {
  Q_OBJECT
  QTemporaryDir dir_;
  QProcess robot_;
  QStringList lines_;  // what the robot printed

  void readRobot() {
    while (robot_.canReadLine()) lines_ << QString::fromUtf8(robot_.readLine()).trimmed();
  }
  /// The Twists the robot received since line `from`: (v, w).
  std::vector<std::pair<double, double>> twists(int from) {
    readRobot();
    std::vector<std::pair<double, double>> out;
    for (int i = from; i < lines_.size(); ++i) {
      const QStringList f = lines_[i].split(' ');
      if (f.size() == 3 && f[0] == "cmd_vel") out.emplace_back(f[1].toDouble(), f[2].toDouble());
    }
    return out;
  }

 private slots:
  void initTestCase() {
    QStandardPaths::setTestModeEnabled(true);
    const QString npm = qEnvironmentVariable("WAYMARK_NPM"),
                  cli = qEnvironmentVariable("WAYMARK_CLI"),
                  script = qEnvironmentVariable("WAYMARK_ROS_ROBOT");
    QVERIFY2(QFile::exists(npm + "/node_modules/@foxglove/ws-protocol"),
             "the Foxglove protocol's reference server is not installed in the build's npm/: run "
             "scripts/waymark-dev test");
    // The robot's streams: a short recording of the simulator.
    const QString rec = dir_.filePath("robot.mcap");
    QProcess record;
    // Raw frames: the ROS robot serves sensor_msgs/msg/Image, as a camera driver does.
    record.start(
        cli, {"record", "--duration", "12", "--fps", "10", "--record-images", "raw", "--out", rec});
    QVERIFY(record.waitForFinished(60000));
    QVERIFY2(record.exitCode() == 0, record.readAllStandardError().constData());
    QFile::remove(npm + "/ros_robot.mjs");
    QVERIFY(QFile::copy(script, npm + "/ros_robot.mjs"));  // beside its packages
    robot_.setProcessChannelMode(QProcess::ForwardedErrorChannel);
    robot_.start("node", {npm + "/ros_robot.mjs", rec});
    QVERIFY2(robot_.waitForStarted(5000), "node did not start");
    QString url;
    QVERIFY2(QTest::qWaitFor(
                 [&] {
                   readRobot();
                   for (const QString& l : lines_)
                     if (l.startsWith("listening ")) url = l.mid(10);
                   return !url.isEmpty();
                 },
                 30000),
             "the reference server did not say where it listens");
    console::ConsoleOptions o;
    o.agent_url = url.toStdString();
    o.agent_topics =
        "ceiling=/camera/image_raw,odom=/wheel/odom,scan=/base_scan,truth=/ground_truth";
    o.teleop_period_ms = 100;
    openConsole(o);
  }

  void cleanupTestCase() {
    stopConsole();
    robot_.kill();
    robot_.waitForFinished(3000);
  }

  void theStreamedFramesAreDecodedAndLocalizedHere() {
    QVERIFY2(QTest::qWaitFor([&] { return c_->robot().link == dev::arcos::LinkState::kConnected; },
                             10000),
             "the console did not attach to the reference server");
    const console::RemoteStatus rs = c_->drive().remoteStatus();
    QCOMPARE(QString::fromStdString(rs.server), QString("ros2-robot"));
    QVERIFY(!rs.waymark_agent);
    QVERIFY(rs.control.empty());  // the robot does not say who drives
    QVERIFY2(QTest::qWaitFor(
                 [&] {
                   const auto cam = c_->cameras().camera();
                   return cam.trace && !cam.trace->decoded.empty() && c_->map().pose_valid &&
                          c_->sim().simTruePose();
                 },
                 20000),
             "no code decoded from the streamed frames, or no pose");
    // The pose from the codes against the robot's ground truth, over a second of frames.
    double worst = 0;
    for (int i = 0; i < 10; ++i) {
      QTest::qWait(100);
      const auto m = c_->map();
      const auto t = c_->sim().simTruePose();
      QVERIFY(m.pose_valid && t);
      worst = std::max(worst, std::hypot(m.pose.x - t->x, m.pose.y - t->y));
    }
    qInfo("streamed frames localized here: worst error %.2f cm over 1 s", worst * 100);
    QVERIFY2(worst < 0.10, "the pose is over 10 cm from the truth");
    QVERIFY2(QTest::qWaitFor(
                 [&] {
                   const auto m = c_->map();
                   return !m.grid.empty() && cv::countNonZero((m.grid > 200) & (m.grid < 255)) > 50;
                 },
                 10000),
             "the map has no walls from the streamed scans");
  }

  void teleopSendsTwistsWhileHeldAndAZeroOnRelease() {
    readRobot();
    const int from = lines_.size();
    QVERIFY(c_->drive().holdMotion(0.25, 0.1));
    QTest::qWait(1000);
    c_->drive().releaseMotion();
    QVERIFY(QTest::qWaitFor(
        [&] {
          const auto t = twists(from);
          return !t.empty() && t.back().first == 0 && t.back().second == 0;
        },
        2000));
    const auto t = twists(from);
    int held = 0;
    for (const auto& [v, w] : t) held += std::abs(v - 0.25) < 1e-6 && std::abs(w - 0.1) < 1e-6;
    qInfo("%d Twists of (0.25, 0.1) in 1 s of teleop, then (0, 0)", held);
    QVERIFY2(held >= 8 && held <= 13, "the Twist was not re-sent every 100 ms while held");
  }

  void anEstopSendsAZeroTwist() {
    QVERIFY(c_->drive().holdMotion(0.25, 0));
    QTest::qWait(300);
    readRobot();
    const int from = lines_.size();
    c_->drive().estop();
    QVERIFY(QTest::qWaitFor(
        [&] {
          const auto t = twists(from);
          return !t.empty() && t.back().first == 0;
        },
        2000));
    QTest::qWait(300);
    // A hold's last Twist may have crossed the E-STOP; after the first zero, nothing moves.
    const auto t = twists(from);
    const auto zero = std::find_if(t.begin(), t.end(),
                                   [](const auto& e) { return e.first == 0 && e.second == 0; });
    QVERIFY(zero != t.end());
    for (auto it = zero; it != t.end(); ++it) QCOMPARE(it->first, 0.0);
    QVERIFY(lines_.contains("message /estop"));
    QVERIFY(!c_->drive().holdMotion(0.25, 0));  // latched
  }
};

QTEST_MAIN(RemoteBridgeTest)
#include "remote_bridge_test.moc"
