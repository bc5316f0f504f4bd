// The console's Survey mode and map check, end to end on the simulator: the Survey panel started,
// the robot driven under a row of codes while the console records, the codes surveyed to within
// centimetres of the world's, the panel's rows, Use (localization runs on the surveyed map); then
// a map that puts one code 8 cm off, flagged by the map check on the map and in the log; and
// `waymark-cli survey` on the console's own recording (WAYMARK_CLI).
#include <QDockWidget>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QPushButton>
#include <QtTest>
#include <cmath>

#include "console_fixture.h"
#include "sim/world.h"
#include "survey_panel.h"

using namespace waymark;

class SurveyTest : public QObject, ConsoleFixture {
  Q_OBJECT

  /// Drives to the goal and waits until it is reached (a busy machine: as long as it takes).
  bool driveTo(double x, double y) {
    c_->drive().setGoal({x, y});
    return QTest::qWaitFor([&] { return c_->map().nav_state == plan::NavState::kReached; }, 120000);
  }

 private slots:
  void init() { startConsole(); }
  void cleanup() { stopConsole(); }

  void surveysARowOfCodesAndUsesTheMap() {
    auto* start = w_->findChild<QPushButton*>("survey_start");
    QVERIFY(start);
    start->click();
    QVERIFY(c_->survey().active());
    QVERIFY2(c_->recorder().startRecording(), c_->recorder().recording().error.c_str());
    const std::string rec = c_->recorder().recording().path;
    c_->drive().enableMotors(true);
    // Along the second row of codes (y = 1.5) and back: codes 6 to 10, seen from both sides.
    QVERIFY2(driveTo(5.3, 1.3), "the robot did not reach the row's far end");
    QVERIFY2(driveTo(1.0, 1.7), "the robot did not come back along the row");
    c_->recorder().stopRecording();
    start->click();  // stop: one last solve with every frame
    QVERIFY(!c_->survey().active());
    QVERIFY(QTest::qWaitFor(
        [&] {
          const auto v = c_->survey().view();
          return v.settled && v.result->status && v.result->codes.size() >= 5;
        },
        60000));
    const console::SurveyService::View v = c_->survey().view();
    const sim::World world = sim::defaultWorld();
    int checked = 0;
    for (const survey::SurveyedCode& code : v.result->codes) {
      for (const auto& l : world.landmarks)
        if (l.id == code.id && !code.anchored) {
          const double e = std::hypot(code.landmark.x - l.x, code.landmark.y - l.y);
          qInfo("code %ld: %.2f cm from the world's, sigma %.2f mm, %d views", code.id, 100 * e,
                1000 * code.landmark.sigma_x, code.views);
          QVERIFY2(e < 0.02, qPrintable(QString("code %1 is %2 cm off").arg(code.id).arg(100 * e)));
          QVERIFY(code.landmark.sigma_x > 0 && code.landmark.sigma_x < 0.02);
          ++checked;
        }
    }
    QVERIFY(checked >= 4);
    // The panel shows them; the map draws them.
    QVERIFY(QTest::qWaitFor(
        [&] {
          auto* p = w_->findChild<widgets::SurveyPanel*>();
          return p && p->rows() == static_cast<int>(v.result->codes.size());
        },
        5000));
    QCOMPARE(c_->map().survey.size(), v.result->codes.size());
    // SURVEY_SHOT=FILE.png: the window as it is now, to look at.
    if (const QString shot = qEnvironmentVariable("SURVEY_SHOT"); !shot.isEmpty()) {
      w_->resize(1600, 1000);
      if (auto* dock = w_->findChild<QDockWidget*>("survey")) dock->raise();
      QTest::qWait(1200);
      w_->grab().save(shot);
    }
    // Use: localization's map is the survey's.
    auto* use = w_->findChild<QPushButton*>("survey_use");
    QVERIFY(use && use->isEnabled());
    use->click();
    const auto map = c_->localization().landmarkMap();
    const survey::SurveyedCode& some = v.result->codes.back();
    QVERIFY(map->find(some.id));
    QCOMPARE(map->find(some.id)->x, some.landmark.x);
    // The CLI surveys the console's own recording.
    const QString cli = qEnvironmentVariable("WAYMARK_CLI");
    if (cli.isEmpty()) QSKIP("WAYMARK_CLI not set");
    QProcess p;
    p.start(cli, {"survey", QString::fromStdString(rec), "--json"});
    QVERIFY(p.waitForFinished(180000));
    const QByteArray out = p.readAllStandardOutput();
    QVERIFY2(p.exitCode() == 0, p.readAllStandardError().constData());
    const QJsonObject j = QJsonDocument::fromJson(out).object();
    QVERIFY2(j["codes"].toInt() >= 5, out.constData());
    QVERIFY2(j["truth"].toBool(), out.constData());  // the simulator's truth was recorded
    QVERIFY2(j["max_cm"].toDouble() < 2.0, out.constData());
  }

  void flagsACodeTheMapPutsEightCentimetresOff() {
    // The map as a careless tape measure made it: code 8 (3.0, 1.5) 8 cm off.
    loc::LandmarkMap wrong = *c_->localization().landmarkMap();
    loc::Landmark l = *wrong.find(8);
    l.x += 0.08;
    wrong.add(l);
    c_->localization().useLandmarks(wrong);
    c_->drive().enableMotors(true);
    QVERIFY2(driveTo(5.3, 1.4), "the robot did not reach the row's far end");
    QVERIFY(QTest::qWaitFor([&] { return c_->localization().mapFlags().count(8) > 0; }, 30000));
    const auto flags = c_->localization().mapFlags();
    QCOMPARE(int(flags.size()), 1);  // that code, and no other
    QVERIFY(flags.at(8).position);
    QVERIFY2(std::abs(flags.at(8).offset_m - 0.08) < 0.03,
             qPrintable(QString::fromStdString(flags.at(8).text)));
    const auto m = c_->map();
    if (const QString shot = qEnvironmentVariable("SURVEY_SHOT"); !shot.isEmpty()) {
      w_->resize(1600, 1000);
      QTest::qWait(1200);
      if (auto* map = w_->findChild<QDockWidget*>("map")) map->grab().save(shot + ".map.png");
    }
    QCOMPARE(int(m.flagged.size()), 1);
    QCOMPARE(m.flagged[0].first, 8L);
    bool logged = false;
    for (const auto& line : c_->takeLog())
      logged = logged || line.text.find("map check: code 8 is") != std::string::npos;
    QVERIFY(logged);
  }
};

QTEST_MAIN(SurveyTest)
#include "survey_test.moc"
