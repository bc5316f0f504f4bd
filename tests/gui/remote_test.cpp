// The console as a remote (waymark --agent URL), offscreen, against waymark-agent on the
// simulator, through a relay whose cable the test pulls: the panels fill from the agent's
// streams (the ceiling camera's frames decoded here, the pose, the map from the scans), teleop
// drives the robot and stops it, the E-STOP button reaches the robot's wire and latches, the
// gripper's command reaches it, the
// tuning forms' changes reach the agent, the mission started here runs on the agent and the
// Mission panel follows its events; then the cable is pulled while a direction is held,
// and the agent's deadman has sent STOP to the robot by the time the LINK LOST banner shows;
// last, the link comes back by itself after the cable is plugged in, after the connection is
// dropped and after the agent stalls (SIGSTOP, SIGCONT).
#include <csignal>

#include <QLabel>
#include <QToolButton>
#include <QtTest>

#include "common/stats.h"
#include "console/view_topics.h"
#include "console_fixture.h"
#include "remote_fixture.h"

using namespace waymark;

class RemoteTest : public QObject, public ConsoleFixture {
  Q_OBJECT
  AgentProcess agent_;
  std::unique_ptr<TcpRelay> relay_;
  Watcher watcher_;
  std::shared_ptr<bus::Subscription> commands_;  // the console's /operator/commands

  bool logSays(const std::string& text, int ms) {
    return QTest::qWaitFor(
        [&] {
          for (const auto& l : c_->takeLog())
            if (l.text.find(text) != std::string::npos) return true;
          return false;
        },
        ms);
  }

  bool linkOpen() const { return c_->robot().link == dev::arcos::LinkState::kConnected; }

  // Waits until the link is open again and frames flow on it; prints how long that took.
  bool attachedAgain(const char* after) {
    const double t0 = steadySeconds();
    uint64_t frames = 0;
    const bool open = QTest::qWaitFor(
        [&] { return linkOpen() && (frames = c_->drive().remoteStatus().frames) > 0; }, 20000);
    if (!open) return false;
    const bool flowing = QTest::qWaitFor(
        [&] { return c_->drive().remoteStatus().frames > frames + 5 && banner() == nullptr; },
        20000);
    if (flowing) qInfo("%s: attached again %.0f ms later", after, (steadySeconds() - t0) * 1000);
    return flowing;
  }

  QLabel* banner() const {
    for (QLabel* l : w_->findChildren<QLabel*>())
      if (l->isVisible() && l->text().startsWith("LINK LOST")) return l;
    return nullptr;
  }

 private slots:
  void initTestCase() {
    QStandardPaths::setTestModeEnabled(true);
    const QString binary = qEnvironmentVariable("WAYMARK_AGENT");
    QVERIFY2(!binary.isEmpty(), "WAYMARK_AGENT names the agent's binary");
    const QString why = agent_.start(binary, "test-token");
    QVERIFY2(why.isEmpty(), qPrintable(why));
    relay_ = std::make_unique<TcpRelay>(agent_.port());
    QVERIFY(watcher_.start(agent_.url()));
    console::ConsoleOptions o;
    o.agent_url = QString("ws://127.0.0.1:%1").arg(relay_->port()).toStdString();
    o.agent_token = "test-token";
    o.teleop_period_ms = 100;
    openConsole(o);
    commands_ = c_->messageBus().subscribe({bus::kCommands.name}, 1000);
  }

  void cleanupTestCase() {
    stopConsole();
    agent_.stop();
  }

  // A step that failed shows both sides' logs since the step before: on a loaded machine that is
  // how one tells a slow agent from a dropped link.
  void cleanup() { printLogsIfFailed({&agent_}, c_->takeLog()); }

  void thePanelsFillFromTheAgent() {
    QVERIFY2(QTest::qWaitFor([&] { return c_->robot().link == dev::arcos::LinkState::kConnected; },
                             30000),
             "the console did not attach to the agent");
    const console::RemoteStatus rs = c_->drive().remoteStatus();
    QCOMPARE(QString::fromStdString(rs.server), QString("waymark-agent"));
    // The ceiling camera's streamed frames, decoded here; the pose from their codes.
    QVERIFY2(QTest::qWaitFor(
                 [&] {
                   const auto cam = c_->cameras().camera();
                   return cam.trace && !cam.trace->decoded.empty() && c_->map().pose_valid;
                 },
                 45000),
             "no code decoded from the streamed frames, or no pose");
    // The odometry, and the map from the streamed scans.
    QVERIFY(QTest::qWaitFor([&] { return c_->robot().state.sip_count > 10; }, 15000));
    QVERIFY2(QTest::qWaitFor(
                 [&] {
                   const auto m = c_->map();
                   return !m.grid.empty() && cv::countNonZero((m.grid > 200) & (m.grid < 255)) > 50;
                 },
                 30000),
             "the map has no walls from the streamed scans");
    // Who drives, and the round trip.
    QVERIFY(QTest::qWaitFor(
        [&] {
          return c_->drive().remoteStatus().control == "nobody" &&
                 c_->drive().remoteStatus().rtt_ms >= 0;
        },
        15000));
    qInfo("attached: %s, RTT %.2f ms", c_->drive().remoteStatus().server.c_str(),
          c_->drive().remoteStatus().rtt_ms);
  }

  void teleopDrivesTheRobotAndStopsIt() {
    QVERIFY(c_->drive().holdMotion(0.3, 0));
    QVERIFY2(QTest::qWaitFor([&] { return watcher_.speed() > 0.15; }, 9000),
             "the robot did not move");
    QVERIFY(QTest::qWaitFor([&] { return c_->robot().state.v_mps > 0.15; },
                            6000));  // the console sees it too
    QCOMPARE(QString::fromStdString(c_->drive().remoteStatus().control), QString("this console"));
    c_->drive().releaseMotion();
    QVERIFY2(QTest::qWaitFor([&] { return std::abs(watcher_.speed()) < 0.02; }, 6000),
             "the robot did not stop");
  }

  void theEstopButtonReachesTheWireAndLatches() {
    auto* button = w_->findChild<QToolButton*>("estop");
    QVERIFY(button);
    const uint64_t t0 = bus::wallNs(steadySeconds());
    QTest::mouseClick(button, Qt::LeftButton);
    QVERIFY2(
        QTest::qWaitFor([&] { return !watcher_.sentAfter(Watcher::kEStop, t0).empty(); }, 6000),
        "no ESTOP on the robot's wire");
    qInfo("E-STOP button → ESTOP on the agent's wire: %.2f ms",
          (watcher_.sentAfter(Watcher::kEStop, t0).front() - t0) * 1e-6);
    QVERIFY(c_->robot().estop_latched);
    QVERIFY(!c_->drive().holdMotion(0.3, 0));  // refused while latched
    c_->drive().enableMotors(true);
    QVERIFY2(logSays("/motors/enable: motors enabled", 3000),
             "the agent did not re-enable the motors");
    QVERIFY(!c_->robot().estop_latched);
  }

  void theGripperGoesToTheRobot() {
    const uint64_t t0 = bus::wallNs(steadySeconds());
    c_->drive().gripper(dev::arcos::kGripOpen);
    QVERIFY2(
        QTest::qWaitFor([&] { return !watcher_.sentAfter(Watcher::kGripper, t0).empty(); }, 6000),
        "no GRIPPER on the robot's wire");
  }

  void theOperatorsCommandsGoOnTheBusAsALocalRobotPutsThem() {
    // What the tests above asked of the remote robot, in order, as a recording of this console
    // (or an agent's client) sees them: the same kinds a local robot puts on /operator/commands.
    std::vector<std::string> kinds;
    bus::Message m;
    while (commands_->wait(m, 0))
      if (const auto* c = m.as<bus::OperatorCommand>()) {
        const std::string k = bus::commandKindName(c->kind);
        if (kinds.empty() || kinds.back() != k) kinds.push_back(k);
      }
    QCOMPARE(QString::fromStdString([&] {
               std::string s;
               for (const auto& k : kinds) s += k + " ";
               return s;
             }()),
             QString("teleop stop estop motors_on gripper "));
  }

  void aTuningChangeReachesTheAgent() {
    auto p = c_->tuning().params();
    p.binarize.block_px += 2;
    c_->tuning().setParams(p);
    QVERIFY2(logSays("set pipeline.binarize.block_px", 3000),
             "the agent did not take the parameter");
  }

  void theMissionRunsOnTheAgentAndItsPanelFollows() {
    c_->takeLog();
    QVERIFY(c_->drive().startMission(servo::ControllerKind::kProportional));
    // Generous: the agent is a process of its own, and a loaded 2-core machine delays it. The
    // first event may already be the mission's end (it can fail on its own before this console
    // hears of it): any event shows that the panel follows.
    std::vector<std::string> said;
    const bool heard = QTest::qWaitFor(
        [&] {
          for (const auto& l : c_->takeLog()) said.push_back(l.text);
          return !c_->mission().history.empty();
        },
        30000);
    if (!heard)
      for (const auto& s : said) qWarning("console log: %s", s.c_str());
    QVERIFY2(heard, "no event of the agent's mission");
    qInfo("the agent's mission: %s — %s", servo::missionStateName(c_->mission().state),
          c_->mission().reason.c_str());
    if (c_->missionActive()) c_->drive().abortMission();
    QVERIFY2(QTest::qWaitFor([&] { return !c_->missionActive(); }, 15000),
             "the agent's mission did not end");
    QCOMPARE(c_->mission().state, servo::MissionState::kFailed);
    QVERIFY(QTest::qWaitFor([&] { return std::abs(watcher_.speed()) < 0.02; }, 9000));
  }

  void pullingTheCableShowsLinkLostWithTheRobotStopped() {
    QVERIFY(c_->drive().holdMotion(0.3, 0));
    QVERIFY(QTest::qWaitFor([&] { return watcher_.speed() > 0.15; }, 18000));
    const double pulled = steadySeconds();
    const uint64_t pulled_ns = bus::wallNs(pulled);
    relay_->pull();
    QVERIFY2(QTest::qWaitFor([&] { return banner() != nullptr; }, 12000), "no LINK LOST banner");
    const double banner_at = steadySeconds();
    // The order of events, by the wire's own time stamps: the deadman's STOP went out before the
    // banner showed. (The watcher may hear of it later on a busy machine: it is waited for.)
    std::vector<uint64_t> stops;
    QVERIFY2(QTest::qWaitFor(
                 [&] { return !(stops = watcher_.sentAfter(Watcher::kStop, pulled_ns)).empty(); },
                 15000),
             "the agent's deadman sent no STOP after the cable was pulled");
    const double stop_ms = (stops.front() - pulled_ns) * 1e-6;
    qInfo(
        "cable pulled: STOP on the robot's wire after %.0f ms (the agent's deadman), the banner "
        "after %.0f ms",
        stop_ms, (banner_at - pulled) * 1000);
    QVERIFY2(stops.front() <= bus::wallNs(banner_at),
             "the robot had no STOP on its wire when the banner showed");
    QVERIFY2(QTest::qWaitFor([&] { return std::abs(watcher_.speed()) < 0.02; }, 9000),
             "the robot did not come to rest");
    QCOMPARE(c_->robot().link, dev::arcos::LinkState::kLost);
    QVERIFY(!c_->drive().holdMotion(0.3, 0));  // refused: no link
  }

  // The link comes back by itself once the agent answers again: after the cable is plugged back
  // in, after the network dropped the connection, and after the agent stalled. Each waits for the
  // events (the link lost, then open with frames flowing); how long it took is printed.
  void theLinkComesBackWhenTheCableIsPluggedIn() {
    relay_->plug();
    QVERIFY2(attachedAgain("cable plugged in"), "not attached again after the cable came back");
  }

  void aDroppedConnectionIsAttachedAgain() {
    relay_->drop();
    QVERIFY2(QTest::qWaitFor([&] { return !linkOpen(); }, 15000),
             "the console did not see its connection dropped");
    QVERIFY2(attachedAgain("connection dropped"), "not attached again after the drop");
  }

  void aStalledAgentIsAttachedAgainOnceItAnswers() {
    const qint64 pid = agent_.pid();
    QVERIFY(pid > 0);
    ::kill(static_cast<pid_t>(pid), SIGSTOP);
    const bool noticed = QTest::qWaitFor([&] { return !linkOpen(); }, 15000);
    ::kill(static_cast<pid_t>(pid), SIGCONT);  // (before any check can end the test)
    QVERIFY2(noticed, "the console did not notice the stalled agent");
    QVERIFY2(attachedAgain("agent stalled (SIGSTOP, then SIGCONT)"),
             "not attached again after the agent answered");
  }
};

QTEST_MAIN(RemoteTest)
#include "remote_test.moc"
