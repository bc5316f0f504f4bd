// The console's fleet view (waymark --fleet) against two VDA 5050 vehicles written apart from
// Waymark (tests/interop/vda5050/fake_fleet.py, which checks every message the console sends
// them against the standard's schemas and rules). The console runs on its own simulator; the
// vehicles are on the broker of MQTT_URL. The test works the Fleet panel as an operator would:
// the vehicles and their orders on the map and in the table, Pause, Resume, Cancel order, an
// order through two points clicked on the map, Pause every vehicle, and the E-STOP.
#include <QPushButton>
#include <QTableWidget>
#include <QtTest>

#include <cmath>
#include "console_fixture.h"
#include "fleet_panel.h"
#include "map/map_scene.h"
#include "map_view.h"

using namespace waymark;

class FleetConsoleTest : public QObject, public ConsoleFixture {
  Q_OBJECT

  widgets::FleetPanel* panel() const { return w_->findChild<widgets::FleetPanel*>(); }
  QPushButton* button(const QString& text) const {
    for (QPushButton* b : panel()->findChildren<QPushButton*>())
      if (b->text() == text) return b;
    return nullptr;
  }
  int row(const QString& serial) const {
    for (int r = 0; r < panel()->rows(); ++r)
      if (panel()->cell(r, 0) == serial) return r;
    return -1;
  }
  /// Waits until the vehicle's "Doing" cell says `doing`.
  bool waitDoing(const QString& serial, const QString& doing, int ms = 20000) {
    return QTest::qWaitFor(
        [&] { return row(serial) >= 0 && panel()->cell(row(serial), 2) == doing; }, ms);
  }
  void pick(const QString& serial) {
    auto* table = panel()->findChild<QTableWidget*>("fleetTable");
    QVERIFY(table);
    table->selectRow(row(serial));
    QCOMPARE(panel()->picked(), "acme/" + serial);
  }
  /// Outside the default world's box (centre 2.25, 3.05; 0.5 m square) by 0.1 m. (The node keeps
  /// its clearance from the faces the console's laser has seen; the far ones it has not.)
  static bool outsideBox(double x, double y) {
    return x < 2.0 - 0.1 || x > 2.5 + 0.1 || y < 2.8 - 0.1 || y > 3.3 + 0.1;
  }
  const map::OtherRobot* onMap(const std::string& name) {
    static map::MapScene m;
    m = c_->map();
    for (const map::OtherRobot& o : m.others)
      if (o.name == name) return &o;
    return nullptr;
  }

 private slots:
  void initTestCase() {
    QStandardPaths::setTestModeEnabled(true);
    const QString url = qEnvironmentVariable("MQTT_URL");
    QVERIFY2(!url.isEmpty(), "MQTT_URL names the broker the fake vehicles are on");
    console::ConsoleOptions o;  // the console's own simulator, and the fleet beside it
    o.fleet_url = url.toStdString();
    openConsole(o);
  }
  void cleanupTestCase() { stopConsole(); }

  void theVehiclesAndTheOrderOfOneAreShown() {
    QVERIFY(panel());
    QVERIFY2(QTest::qWaitFor([&] { return panel()->rows() == 2; }, 20000),
             "the panel does not list the broker's two vehicles");
    QVERIFY(waitDoing("fake-01", "driving"));
    QVERIFY(waitDoing("fake-02", "idle"));
    QCOMPARE(panel()->cell(row("fake-01"), 1), QString("ONLINE"));
    QVERIFY(panel()->cell(row("fake-01"), 3).startsWith("own-1"));
    // On the map: both, and fake-01's order, its base to the decision point and the horizon.
    QVERIFY(QTest::qWaitFor([&] { return onMap("fake-01") && onMap("fake-02"); }, 5000));
    const map::OtherRobot* f1 = onMap("fake-01");
    QVERIFY(f1->base.size() >= 2);
    QVERIFY(!f1->horizon.empty());
    QVERIFY(f1->live);
  }

  void pauseResumeAndCancelGoToThePickedVehicle() {
    pick("fake-01");
    button(tr("Pause"))->click();
    QVERIFY2(waitDoing("fake-01", "paused"), "startPause did not reach fake-01");
    QCOMPARE(panel()->cell(row("fake-02"), 2), QString("idle"));  // only the picked one
    button(tr("Resume"))->click();
    QVERIFY(waitDoing("fake-01", "driving"));
    button(tr("Cancel order"))->click();
    QVERIFY(waitDoing("fake-01", "idle"));
    QVERIFY(
        QTest::qWaitFor([&] { return onMap("fake-01") && onMap("fake-01")->base.empty(); }, 5000));
  }

  void anOrderThroughClickedPointsDrivesTheVehicle() {
    pick("fake-02");
    QPushButton* by_clicks = button(tr("Order by clicks"));
    by_clicks->click();
    QVERIFY(panel()->orderByClicks());
    // The console's own laser has seen enough of the default world's box (its centre 2.25, 3.05)
    // that a node clicked in it moves out of it (a young grid holds free cells inside its faces).
    QVERIFY2(QTest::qWaitFor(
                 [&] {
                   const auto at = map::nearestFree(c_->map(), {2.25, 3.05}, 0.3, 1.0);
                   return at && outsideBox(at->x, at->y);
                 },
                 40000),
             "the console's map never showed the box");
    // Two clicks on the map are nodes, not goals for the console's own robot; the one inside
    // the box moves to free space.
    emit w_->mapView()->goalRequested(2.25, 3.05);
    emit w_->mapView()->goalRequested(3.0, 2.0);
    QVERIFY(c_->navState() != plan::NavState::kActive);
    button(tr("Send order"))->click();
    QVERIFY2(waitDoing("fake-02", "driving"), "fake-02 did not take the console's order");
    QVERIFY(panel()->cell(row("fake-02"), 3).startsWith("console-fake-02-"));
    for (const fleet::FleetVehicle& v : c_->fleet()->vehicles())
      for (const fleet::FleetNode& n : v.nodes)
        if (v.serial == "fake-02" && n.id == "p1")
          QVERIFY2(outsideBox(n.x, n.y),
                   qPrintable(QString("node p1 (%1, %2) is in the box").arg(n.x).arg(n.y)));
    by_clicks->click();
    QVERIFY(!panel()->orderByClicks());
  }

  void pauseEveryVehiclePausesThemAll() {
    button(tr("Pause every vehicle"))->click();
    QVERIFY(waitDoing("fake-02", "paused"));
    QVERIFY(waitDoing("fake-01", "paused"));
  }

  void theEStopPausesEveryVehicleToo() {
    pick("fake-02");
    button(tr("Resume"))->click();
    QVERIFY(waitDoing("fake-02", "driving"));
    c_->drive().estop();  // what the E-STOP button and keys do
    QVERIFY2(waitDoing("fake-02", "paused"), "the E-STOP did not pause the fleet's vehicle");
  }
};

QTEST_MAIN(FleetConsoleTest)
#include "fleet_console_test.moc"
