// waymark --replay: the console opened on a recording the console made with the paper's
// settings. Played under today's defaults it gains codes; with the paper's settings again it
// decodes what was recorded; seeks and steps land on frames; robot commands are refused.
#include <QDir>
#include <QPushButton>
#include <QtTest>

#include "console_fixture.h"
#include "device_panels.h"
#include "replay_panel.h"

using namespace waymark;

class ReplayTest : public QObject, public ConsoleFixture {
  Q_OBJECT
  std::string path_;

  /// Plays from the start to the end of the recording.
  bool playThrough() {
    rec::Player* p = c_->replayPlayer();
    p->seek(0);
    p->play();
    return QTest::qWaitFor([&] { return c_->replay().player.at_end; }, 30000);
  }

 private slots:
  void initTestCase() {
    QStandardPaths::setTestModeEnabled(true);
    // A recording by the console on the simulator: the robot driving, the paper's settings.
    console::ConsoleOptions o;
    console::ConsoleController rec(o);
    QVERIFY(rec.start());
    QVERIFY(QTest::qWaitFor([&] { return rec.robot().link == dev::arcos::LinkState::kConnected; },
                            8000));
    rec.tuning().setParams(vision::paperParams());
    QTest::qWait(500);  // frames already in the pipeline with today's settings are out
    path_ = (QDir::tempPath() +
             QString("/waymark-replay-%1.mcap").arg(QCoreApplication::applicationPid()))
                .toStdString();
    QVERIFY(rec.recorder().startRecording(path_));
    QVERIFY(rec.drive().holdMotion(0.25, 0.1));
    QTest::qWait(3500);
    rec.drive().releaseMotion();
    rec.recorder().stopRecording();
    QCOMPARE(rec.recorder().recording().error, std::string());
    QCOMPARE(rec.recorder().recording().images,
             std::string("png"));  // the default: replayed from png frames
    rec.shutdown();
  }

  void init() {
    console::ConsoleOptions o;
    o.replay_path = path_;
    openConsole(o);
    QVERIFY(c_ && c_->replaying());
  }

  void cleanup() { stopConsole(); }

  void cleanupTestCase() { QFile::remove(QString::fromStdString(path_)); }

  void todaysDefaultsGainCodesOnTheFramesThePapersSettingsMissed() {
    QVERIFY(w_->replayPanel());
    QVERIFY(playThrough());
    const auto r = c_->replay();
    QVERIFY2(r.score.frames >= 40, qPrintable(QString::number(r.score.frames)));
    QVERIFY2(r.score.codes_now > r.score.codes_then, qPrintable(w_->replayPanel()->scoreText()));
    QVERIFY(r.score.gained > 0);
    QVERIFY(r.score.localized_now > 0);
    // The simulator's truth was recorded: the poses of now are scored against it.
    QVERIFY2(r.score.mean_cm_now < 5, qPrintable(QString::number(r.score.mean_cm_now)));
    // Paused, and the frames in hand scored, so that the panel and the score are read at rest.
    c_->replayPlayer()->pause();
    QTest::qWait(400);
    w_->refresh();
    const auto shown = c_->replay().score;
    QVERIFY2(w_->replayPanel()->scoreText().contains(QString("now <b>%1</b>").arg(shown.codes_now)),
             qPrintable(w_->replayPanel()->scoreText()));
  }

  void theRecordedSettingsReproduceTheRecording() {
    c_->tuning().setParams(vision::paperParams());
    QVERIFY(playThrough());
    const auto r = c_->replay();
    QVERIFY(r.score.frames >= 40);
    QCOMPARE(r.score.gained, 0L);
    QCOMPARE(r.score.lost, 0L);
    QCOMPARE(r.score.codes_now, r.score.codes_then);
  }

  void seeksAndStepsLandOnFramesAndTheRobotIsNotCommanded() {
    rec::Player* p = c_->replayPlayer();
    const std::vector<uint64_t>& frames = p->frameTimes();
    QVERIFY(frames.size() > 40);
    p->seek(frames[20]);
    QTRY_COMPARE(c_->replay().player.position_ns, frames[20]);
    p->step(+1);
    QTRY_COMPARE(c_->replay().player.position_ns, frames[21]);
    p->step(-1);
    p->step(-1);
    QTRY_COMPARE(c_->replay().player.position_ns, frames[19]);
    // The frame there is shown and scored.
    QTRY_COMPARE(c_->replay().frame.stamp_ns, frames[19]);
    QVERIFY(!c_->replay().player.playing);
    // Robot commands are refused, and the robot's panels are disabled.
    QVERIFY(!c_->drive().holdMotion(0.2, 0));
    QVERIFY(!c_->drive().startMission(servo::ControllerKind::kProportional));
    QVERIFY(!w_->teleopPanel()->isEnabled());
    // A loop over a range keeps the position inside it.
    p->setLoop(true, frames[10], frames[30]);
    p->setSpeed(2);
    p->play();
    QTest::qWait(1500);
    const auto s = c_->replay().player;
    QVERIFY(s.playing);
    QVERIFY2(s.position_ns >= frames[10] && s.position_ns <= frames[30],
             qPrintable(QString::number(s.position_ns)));
  }
};

QTEST_MAIN(ReplayTest)
#include "replay_test.moc"
