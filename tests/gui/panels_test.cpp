// Each panel fed a recorded trace or state draws the right things (Qt Test, offscreen).
#include <QCheckBox>
#include <QClipboard>
#include <QComboBox>
#include <QLabel>
#include <QPushButton>
#include <QSignalSpy>
#include <QSlider>
#include <QtTest>

#include <fstream>

#include "camera_view.h"
#include "decoded_panel.h"
#include "decoders/qr_writer.h"
#include "device_panels.h"
#include "map_view.h"
#include "param_panel.h"
#include "threshold_panel.h"
#include "tuning_panel.h"
#include "vision/symbol_render.h"
#include "warped_grid_view.h"

using namespace waymark;
Q_DECLARE_METATYPE(waymark::vision::ThresholdMethod)
Q_DECLARE_METATYPE(waymark::vision::QrPipelineParams)

namespace {

/// A real trace: a rendered symbol with a few flipped modules, through the real pipeline.
vision::PipelineTrace traceOf(const std::string& text, int flips, cv::Mat* image = nullptr) {
  qr::BitMatrix m;
  dev::QrWriteRequest req;
  req.data = text;
  req.version = 2;
  req.level = qr::EcLevel::kH;
  if (!dev::writeQr(req, m)) return {};
  // Flip modules inside the data region (bottom-right area, away from function patterns).
  for (int i = 0; i < flips; ++i) m.flip(m.dim() - 2 - i, m.dim() - 3);
  cv::Mat img = vision::renderSymbol(m, 8, 4);
  cv::Mat big(480, 640, CV_8UC1, cv::Scalar(255));
  img.copyTo(big(cv::Rect(100, 80, img.cols, img.rows)));
  if (image) *image = big;
  return vision::runQrPipeline(big, {}, true);
}

}  // namespace

class PanelsTest : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase() {
    // Registered under the names the signals are declared with.
    qRegisterMetaType<vision::ThresholdMethod>("vision::ThresholdMethod");
    qRegisterMetaType<vision::QrPipelineParams>("vision::QrPipelineParams");
  }

  void cameraViewDrawsEveryOverlayOfADecodedCode() {
    cv::Mat img;
    auto trace = std::make_shared<vision::PipelineTrace>(traceOf("WAYMARK-42", 0, &img));
    QCOMPARE(int(trace->decoded.size()), 1);
    widgets::CameraView v;
    v.resize(640, 480);
    v.setFrame(img, img, trace);
    v.show();
    QVERIFY(QTest::qWaitForWindowExposed(&v));
    v.repaint();
    const auto c = v.lastDrawCounts();
    QVERIFY(c.hits >= 9);  // three finders, each crossed by rows and columns
    QVERIFY(c.candidates >= 3);
    QCOMPARE(c.postures, 1);
    QVERIFY(c.edge_points > 20);
    QCOMPARE(c.lines, 4);
    QCOMPARE(c.outlines, 1);
    QCOMPARE(c.texts, 1);
    // Overlays off: nothing but the image.
    widgets::OverlayOptions none{false, false, false, false, false, false, false};
    v.setOverlays(none);
    v.repaint();
    QCOMPARE(v.lastDrawCounts().hits + v.lastDrawCounts().outlines + v.lastDrawCounts().texts, 0);
    // The binary view shows the pipeline's binary image (light background stays light).
    v.setMode(widgets::ImageMode::kBinary);
    const QImage shot = v.grab().toImage();
    QVERIFY(!shot.isNull());
  }

  void thresholdPanelShowsTheHistogramAndEmitsTheOperatorsChoice() {
    widgets::ThresholdPanel p;
    cv::Mat img(100, 100, CV_8UC1, cv::Scalar(200));
    img(cv::Rect(0, 0, 50, 100)) = 40;
    vision::BinarizeParams bp;
    bp.method = vision::ThresholdMethod::kMean;
    const auto out = vision::binarize(img, bp);
    p.setBinarization(out, bp.method);
    QCOMPARE(p.shownThreshold(), out.threshold);
    QCOMPARE(p.shownPeak(), 5000.0);
    QSignalSpy spy(&p, &widgets::ThresholdPanel::paramsEdited);
    p.setParams(bp);  // showing parameters emits nothing
    QCOMPARE(spy.count(), 0);
    auto* combo = p.findChild<QComboBox*>();
    QVERIFY(combo);
    combo->setCurrentIndex(1);  // Otsu
    QCOMPARE(spy.count(), 1);
    QCOMPARE(spy.last().at(0).value<vision::ThresholdMethod>(), vision::ThresholdMethod::kOtsu);
    QCOMPARE(spy.last().at(1).toInt(), -1);
    auto* manual = p.findChild<QCheckBox*>();
    manual->setChecked(true);
    auto* slider = p.findChild<QSlider*>();
    slider->setValue(77);
    QCOMPARE(spy.last().at(1).toInt(), 77);
    // Manual replaces the method: the method is greyed and the threshold line says "manual".
    QVERIFY(!combo->isEnabled());
    bp.manual_threshold = 77;
    p.setBinarization(vision::binarize(img, bp), bp.method);
    auto* info = p.findChild<QLabel*>("threshold_info");
    QVERIFY(info);
    QVERIFY2(info->text().startsWith("threshold 77 — manual"), qPrintable(info->text()));
    manual->setChecked(false);
    QVERIFY(combo->isEnabled());
  }

  void warpedGridMarksTheCorrectedCodewords() {
    const auto clean = traceOf("WAYMARK-42", 0);
    const auto damaged = traceOf("WAYMARK-42", 3);
    QCOMPARE(int(damaged.decoded.size()), 1);
    const auto& ct = *damaged.decodedCode(0);
    QVERIFY(!ct.decode.corrected_positions.empty());
    QVERIFY(!ct.correction.rectified.empty());
    widgets::WarpedGridView v;
    v.setCode(&ct);
    QCOMPARE(v.shownDim(), 25);
    QCOMPARE(v.correctedModules(), 8 * int(ct.decode.corrected_positions.size()));
    const auto& cc = *clean.decodedCode(0);
    v.setCode(&cc);
    QCOMPARE(v.correctedModules(), 0);
    v.setCode(nullptr);
    QCOMPARE(v.shownDim(), 0);
  }

  void decodedPanelEscapesControlsAndKeepsAHistory() {
    QCOMPARE(QString::fromStdString(widgets::escapeForDisplay("a\nb\tc\x01\x7f")),
             QString("a\\nb\\tc\\x01\\x7F"));
    QCOMPARE(QString::fromStdString(widgets::escapeForDisplay("\xff\xc3(")),
             QString("\\xFF\\xC3("));
    QCOMPARE(QString::fromStdString(widgets::escapeForDisplay("Grüße \xc2\x85")),
             QString::fromUtf8("Grüße \\x85"));
    QCOMPARE(QString::fromStdString(widgets::escapeForDisplay(std::string(10, 'x'), 4)),
             QString::fromUtf8("xxxx…"));
    widgets::DecodedPanel p;
    const auto t = traceOf("LINE1\nLINE2", 0);
    QCOMPARE(int(t.decoded.size()), 1);
    p.setTrace(t, 1.0);
    p.setTrace(t, 1.0);
    QCOMPARE(p.shownText(), QString("LINE1\\nLINE2"));
    QCOMPARE(p.historySize(), 1);  // the same read twice is one history entry
    p.copyToClipboard();
    QCOMPARE(QApplication::clipboard()->text(), QString("LINE1\nLINE2"));
  }

  void tuningPanelEditsSavesLoadsAndRefusesBadProfiles() {
    widgets::TuningPanel p;
    QSignalSpy spy(&p, &widgets::TuningPanel::paramsEdited);
    QVERIFY(p.editValue("binarize.block_px", 12));
    QCOMPARE(spy.count(), 1);
    QCOMPARE(spy.last().at(0).value<vision::QrPipelineParams>().binarize.block_px, 12);
    QCOMPARE(p.params().binarize.block_px, 12);
    const QString dir = QDir::tempPath() + "/waymark_gui_test";
    QDir().mkpath(dir);
    const std::string path = (dir + "/profile.yaml").toStdString();
    QVERIFY(p.saveProfileTo(path));
    p.resetToDefaults();
    QCOMPARE(p.params().binarize.block_px, vision::QrPipelineParams{}.binarize.block_px);
    QVERIFY(p.loadProfileFrom(path));
    QCOMPARE(p.params().binarize.block_px, 12);
    // A corrupt profile is refused and loses nothing.
    const std::string bad = (dir + "/bad.yaml").toStdString();
    std::ofstream(bad) << "binarize: {block_px: [1, 2\n";
    QVERIFY(!p.loadProfileFrom(bad));
    QCOMPARE(p.params().binarize.block_px, 12);
    p.applyPaperPreset();
    QCOMPARE(int(p.params().binarize.method), int(vision::paperParams().binarize.method));
    // Undo walks back: the preset, the profile that came back, the defaults, the edit.
    const int before = spy.count();
    QVERIFY(p.panel()->undo());
    QCOMPARE(p.params().binarize.block_px, 12);  // the loaded profile's
    QCOMPARE(int(p.params().binarize.method), int(vision::QrPipelineParams{}.binarize.method));
    QVERIFY(p.panel()->undo());
    QCOMPARE(p.params().binarize.block_px, vision::QrPipelineParams{}.binarize.block_px);
    QVERIFY(p.panel()->undo());
    QCOMPARE(p.params().binarize.block_px, 12);
    QVERIFY(p.panel()->undo());
    QCOMPARE(p.params().binarize.block_px, vision::QrPipelineParams{}.binarize.block_px);
    QVERIFY(!p.panel()->undo());        // nothing left; the refused profile was not a change
    QCOMPARE(spy.count(), before + 4);  // each undo told the owner
    // Shown values are not a change to undo.
    vision::QrPipelineParams q;
    q.binarize.block_px = 20;
    p.setParams(q);
    QVERIFY(!p.panel()->undo());
    QVERIFY(p.editValue("binarize.block_px", 24));
    QVERIFY(p.panel()->undo());
    QCOMPARE(p.params().binarize.block_px, 20);
  }

  void mapPainterViewDrawsTheSceneAndAsksForAGoalWhereClicked() {
    widgets::MapPainterView v;
    v.resize(500, 400);
    widgets::MapScene s;
    s.bounds = {-1, -1, 6, 5};
    s.landmarks.push_back({3, 1.0, 1.0, 0, 0.12});
    s.pose_valid = true;
    s.pose = {0.5, 0.5, 0.3};
    s.covariance = cv::Matx33d(1e-4, 0, 0, 0, 4e-4, 0, 0, 0, 1e-4);
    s.grid = cv::Mat(40, 60, CV_8U, cv::Scalar(255));
    s.grid(cv::Rect(10, 10, 5, 5)) = 254;
    s.grid_origin = {-1, -1};
    s.resolution_m = 0.1;
    v.setScene(s);
    v.show();
    QVERIFY(QTest::qWaitForWindowExposed(&v));
    QSignalSpy spy(&v, &widgets::MapView::goalRequested);
    const QPointF at = v.toWidget(2.0, 1.5);
    QTest::mouseClick(&v, Qt::LeftButton, {}, at.toPoint());
    QCOMPARE(spy.count(), 1);
    QVERIFY(std::abs(spy.last().at(0).toDouble() - 2.0) < 0.05);
    QVERIFY(std::abs(spy.last().at(1).toDouble() - 1.5) < 0.05);
    // The occupied block is drawn dark where the grid says.
    const QImage img = v.grab().toImage();
    const QPointF occ = v.toWidget(-1 + 1.25, -1 + 1.25);
    QVERIFY(qGray(img.pixel(occ.toPoint())) < 40);
  }

  void mapPainterViewFitsTheFirstSceneAfterAnEmptyPaint() {
    // The console shows the map before the first scene comes: the world's bounds then must be
    // fitted again (they were drawn small and off centre), until the operator moves the view.
    widgets::MapPainterView v;
    v.resize(480, 400);
    v.show();
    QVERIFY(QTest::qWaitForWindowExposed(&v));
    (void)v.grab();  // painted, and fitted, with the empty scene's bounds
    widgets::MapScene s;
    s.bounds = {0, 0, 10, 6};
    v.setScene(s);
    (void)v.grab();
    QVERIFY((v.toWidget(5, 3) - QPointF(240, 200)).manhattanLength() < 1);
    QVERIFY(std::abs(v.toWidget(10, 3).x() - v.toWidget(0, 3).x()) > 0.9 * 480);
    // Once the operator has zoomed, a new scene keeps the view.
    QWheelEvent wheel(QPointF(100, 100), QPointF(v.mapToGlobal(QPoint(100, 100))), {}, {0, 120},
                      Qt::NoButton, Qt::NoModifier, Qt::NoScrollPhase, false);
    QApplication::sendEvent(&v, &wheel);
    const QPointF zoomed = v.toWidget(5, 3);
    s.bounds = {0, 0, 12, 8};
    v.setScene(s);
    (void)v.grab();
    QCOMPARE(v.toWidget(5, 3), zoomed);
    v.resetView();
    (void)v.grab();
    QVERIFY((v.toWidget(6, 4) - QPointF(240, 200)).manhattanLength() < 1);
  }

  void teleopCombinesHeldDirectionsAndReleasesOnce() {
    widgets::TeleopPanel t;
    t.setEnabledForLink(true);
    t.setSpeeds(0.5, 45);
    QSignalSpy press(&t, &widgets::TeleopPanel::motionPressed);
    QSignalSpy release(&t, &widgets::TeleopPanel::motionReleased);
    t.setDirectionHeld(widgets::TeleopPanel::kForward, true);
    QCOMPARE(press.count(), 1);
    QCOMPARE(press.last().at(0).toDouble(), 0.5);
    QCOMPARE(press.last().at(1).toDouble(), 0.0);
    t.setDirectionHeld(widgets::TeleopPanel::kLeft, true);
    QCOMPARE(press.count(), 2);
    QVERIFY(std::abs(press.last().at(1).toDouble() - M_PI / 4) < 1e-9);
    t.setDirectionHeld(widgets::TeleopPanel::kForward, false);
    QCOMPARE(release.count(), 0);
    t.setDirectionHeld(widgets::TeleopPanel::kLeft, false);
    QCOMPARE(release.count(), 1);
    t.releaseAll();
    QCOMPARE(release.count(), 1);  // nothing held: no second STOP
  }

  void connectionPanelShowsTheLinkLostBanner() {
    widgets::ConnectionPanel c;
    widgets::LinkDisplay d;
    d.state = "connected";
    d.connected = true;
    c.setDisplay(d);
    QVERIFY(!c.bannerVisible());
    d.connected = false;
    d.lost = true;
    d.state = "lost";
    d.last_packet_age_s = 1.4;
    d.port = "/dev/ttyUSB0";
    c.setDisplay(d);
    QVERIFY(c.bannerVisible());
    QVERIFY(c.bannerText().contains("LINK LOST"));
    QVERIFY(c.bannerText().contains("/dev/ttyUSB0"));
  }

  void graspPanelShowsGripperAndBeams() {
    widgets::GraspPanel g;
    QVERIFY(g.stateText().contains("no gripper"));
    widgets::GripperDisplay d;
    d.present = true;
    d.closed = true;
    d.lift_up = true;
    d.inner_beam = true;
    g.setDisplay(d);
    QVERIFY(g.stateText().contains("closed"));
    QVERIFY(g.stateText().contains("lift: up"));
    QSignalSpy spy(&g, &widgets::GraspPanel::actionRequested);
    for (auto* b : g.findChildren<QPushButton*>())
      if (b->text().startsWith("Grasp")) b->click();
    QCOMPARE(spy.count(), 1);
    QCOMPARE(spy.last().at(0).toInt(), int(widgets::GraspPanel::kGrasp));
  }
};

QTEST_MAIN(PanelsTest)
#include "panels_test.moc"
