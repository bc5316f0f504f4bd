// Several robots on one console (--agent repeated): two waymark-agents on the simulator. Both are
// on the map, the one shown in its colour and the other from its own localization; picking the
// second shows it in the panels and drives it, and the first no longer moves. One press of the
// E-STOP stops both robots (each latched, in the picker); "Stop picked" stops the picked alone.
#include <QAction>
#include <QComboBox>
#include <QToolButton>
#include <QtTest>

#include "common/stats.h"
#include "console_fixture.h"
#include "remote_fixture.h"

using namespace waymark;

class RemoteFleetTest : public QObject, public ConsoleFixture {
  Q_OBJECT
  AgentProcess a1_, a2_;
  Watcher w1_, w2_;

 private slots:
  void initTestCase() {
    QStandardPaths::setTestModeEnabled(true);
    const QString binary = qEnvironmentVariable("WAYMARK_AGENT");
    QVERIFY2(!binary.isEmpty(), "WAYMARK_AGENT names the agent's binary");
    for (AgentProcess* a : {&a1_, &a2_}) {
      const QString why = a->start(binary, "fleet", {"--fps", "15"});
      QVERIFY2(why.isEmpty(), qPrintable(why));
    }
    QVERIFY(w1_.start(a1_.url()) && w2_.start(a2_.url()));
    console::ConsoleOptions o;
    o.agent_url = a1_.url().toStdString();
    o.other_agents = {a2_.url().toStdString() + "/?token=fleet"};  // a URL's own token
    o.agent_token = "fleet";
    openConsole(o);
  }

  void cleanupTestCase() {
    stopConsole();
    a1_.stop();
    a2_.stop();
  }

  void cleanup() { printLogsIfFailed({&a1_, &a2_}, c_->takeLog()); }

  void bothRobotsAreOnTheMapAndThePickedOneIsDriven() {
    QCOMPARE(c_->drive().robots().size(), size_t(2));
    QVERIFY(QTest::qWaitFor(
        [&] {
          return c_->robot().link == dev::arcos::LinkState::kConnected && c_->map().pose_valid;
        },
        15000));
    // The other robot, from its own localization, in its own colour.
    QVERIFY2(QTest::qWaitFor(
                 [&] {
                   const auto m = c_->map();
                   return m.others.size() == 1 && m.others[0].live && m.others[0].colour == 1 &&
                          m.colour == 0;
                 },
                 10000),
             "the second robot is not on the map");
    auto* picker = w_->findChild<QComboBox*>("robot_picker");
    QVERIFY(picker && picker->count() == 2);
    QVERIFY(!picker->itemText(1).contains("token"));  // a secret stays off the screen
    picker->setCurrentIndex(1);
    QVERIFY2(QTest::qWaitFor(
                 [&] {
                   return c_->robot().link == dev::arcos::LinkState::kConnected &&
                          c_->robot().port.find(a2_.url().toStdString()) == 0;
                 },
                 10000),
             "the console did not attach to the robot picked");
    QVERIFY(QTest::qWaitFor(
        [&] {
          const auto m = c_->map();
          return m.colour == 1 && m.others.size() == 1 && m.others[0].colour == 0 && m.pose_valid;
        },
        10000));
    QVERIFY(c_->drive().holdMotion(0.3, 0));
    QVERIFY2(QTest::qWaitFor([&] { return w2_.speed() > 0.15; }, 3000),
             "the robot picked does not move");
    QVERIFY(std::abs(w1_.speed()) < 0.01);  // the other one stays
    c_->drive().releaseMotion();
    QVERIFY(QTest::qWaitFor([&] { return std::abs(w2_.speed()) < 0.02; }, 3000));
  }

  void stopPickedStopsThatOneOnly() {
    // Robot 2 is picked (above), both are armed.
    auto* stop_one = w_->findChild<QAction*>("estop_picked");
    QVERIFY(stop_one);
    const uint64_t t0 = bus::wallNs(steadySeconds());
    stop_one->trigger();
    QVERIFY2(QTest::qWaitFor([&] { return !w2_.sentAfter(Watcher::kEStop, t0).empty(); }, 3000),
             "the robot picked got no ESTOP");
    QTest::qWait(500);  // the other robot's connection is as fast: nothing comes after this either
    QVERIFY2(w1_.sentAfter(Watcher::kEStop, t0).empty(), "Stop picked stopped the other robot too");
    QCOMPARE(c_->drive().robotLatches(), (std::vector<bool>{false, true}));
    c_->drive().enableMotors(
        true);  // the latch clears when the agent's answer comes (a busy machine's guard)
    QVERIFY2(QTest::qWaitFor(
                 [&] {
                   return c_->drive().robotLatches() == std::vector<bool>{false, false};
                 },
                 15000),
             "Motors on did not clear the picked robot's latch");
  }

  void onePressStopsBoth() {
    auto* button = w_->findChild<QToolButton*>("estop");
    QVERIFY(button);
    // The agent re-armed robot 2 (Motors on above) before its latch repeats stop.
    QTest::qWait(600);
    const uint64_t t0 = bus::wallNs(steadySeconds());
    QTest::mouseClick(button, Qt::LeftButton);
    QVERIFY2(QTest::qWaitFor([&] { return !w2_.sentAfter(Watcher::kEStop, t0).empty(); }, 3000),
             "the robot picked got no ESTOP");
    QVERIFY2(QTest::qWaitFor([&] { return !w1_.sentAfter(Watcher::kEStop, t0).empty(); }, 3000),
             "the robot not picked got no ESTOP");
    qInfo("one press: ESTOP on robot 2's wire after %.2f ms, on robot 1's after %.2f ms",
          (w2_.sentAfter(Watcher::kEStop, t0).front() - t0) * 1e-6,
          (w1_.sentAfter(Watcher::kEStop, t0).front() - t0) * 1e-6);
    QCOMPARE(c_->drive().robotLatches(), (std::vector<bool>{true, true}));
    auto* picker = w_->findChild<QComboBox*>("robot_picker");
    QTRY_VERIFY(picker->itemText(0).contains("LATCHED") && picker->itemText(1).contains("LATCHED"));
  }
};

QTEST_MAIN(RemoteFleetTest)
#include "remote_fleet_test.moc"
