// Several robots on one console (--agent repeated): two waymark-agents on the simulator. Both are
// on the map, the one shown in its colour and the other from its own localization; picking the
// second shows it in the panels and drives it, and the first no longer moves.
#include <QComboBox>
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

  void bothRobotsAreOnTheMapAndThePickedOneIsDriven() {
    QCOMPARE(c_->robots().size(), size_t(2));
    QVERIFY(QTest::qWaitFor([&] { return c_->robot().link == dev::arcos::LinkState::kConnected && c_->map().pose_valid; }, 15000));
    // The other robot, from its own localization, in its own colour.
    QVERIFY2(QTest::qWaitFor([&] {
      const auto m = c_->map();
      return m.others.size() == 1 && m.others[0].live && m.others[0].colour == 1 && m.colour == 0;
    }, 10000), "the second robot is not on the map");
    auto* picker = w_->findChild<QComboBox*>("robot_picker");
    QVERIFY(picker && picker->count() == 2);
    QVERIFY(!picker->itemText(1).contains("token"));  // a secret stays off the screen
    picker->setCurrentIndex(1);
    QVERIFY2(QTest::qWaitFor([&] {
      return c_->robot().link == dev::arcos::LinkState::kConnected && c_->robot().port.find(a2_.url().toStdString()) == 0;
    }, 10000), "the console did not attach to the robot picked");
    QVERIFY(QTest::qWaitFor([&] {
      const auto m = c_->map();
      return m.colour == 1 && m.others.size() == 1 && m.others[0].colour == 0 && m.pose_valid;
    }, 10000));
    QVERIFY(c_->holdMotion(0.3, 0));
    QVERIFY2(QTest::qWaitFor([&] { return w2_.speed() > 0.15; }, 3000), "the robot picked does not move");
    QVERIFY(std::abs(w1_.speed()) < 0.01);  // the other one stays
    c_->releaseMotion();
    QVERIFY(QTest::qWaitFor([&] { return std::abs(w2_.speed()) < 0.02; }, 3000));
  }
};

QTEST_MAIN(RemoteFleetTest)
#include "remote_fleet_test.moc"
