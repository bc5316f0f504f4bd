// The console on the hardware path with both of a robot's cameras: two video files (rendered here
// from the simulated world) as --ceiling-camera and --front-camera, with their calibrations and
// mounts. The upward one localizes, the forward one is shown on demand, both are listed in the
// Connection panel, and the Cameras… settings replace them while the console runs.
#include <QFile>
#include <QLabel>
#include <QSettings>
#include <QtTest>

#include <fstream>

#include <opencv2/videoio.hpp>

#include "console/console_controller.h"
#include "device_panels.h"
#include "gui/main_window.h"
#include "loc/camera_model.h"
#include "sim/simulation.h"

using namespace waymark;

namespace {

std::string mountText(const loc::Mount& m) {
  return std::to_string(m.x) + "," + std::to_string(m.y) + "," + std::to_string(m.z) + "," +
         std::to_string(m.roll_deg) + "," + std::to_string(m.pitch_deg) + "," +
         std::to_string(m.yaw_deg);
}

}  // namespace

class HardwareCamerasTest : public QObject {
  Q_OBJECT
  QTemporaryDir dir_;
  console::CameraOptions ceiling_, front_;

 private slots:
  void initTestCase() {
    QStandardPaths::setTestModeEnabled(true);
    QVERIFY(dir_.isValid());
    const std::string d = dir_.path().toStdString();
    // Ten seconds of the default world's robot turning slowly under the ceiling grid.
    sim::Simulation s(sim::defaultWorld());
    s.robot().enable(true);
    s.robot().setRotVelocity(0.2);
    cv::VideoWriter up, ahead;
    for (int i = 0; i < 300; ++i) {
      s.step(1 / 30.0);
      const cv::Mat c = s.renderCeiling().image, f = s.renderFront().image;
      if (i == 0) {
        QVERIFY(up.open(d + "/ceiling.avi", cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 30,
                        c.size(), c.channels() == 3));
        QVERIFY(ahead.open(d + "/front.avi", cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 30,
                           f.size(), f.channels() == 3));
      }
      up.write(c);
      ahead.write(f);
    }
    const sim::World w = sim::defaultWorld();
    QVERIFY(loc::saveCameraInfo(d + "/ceiling.yaml", w.ceiling_camera.info));
    QVERIFY(loc::saveCameraInfo(d + "/front.yaml", w.front_camera.info));
    ceiling_ = {d + "/ceiling.avi", d + "/ceiling.yaml", mountText(w.ceiling_camera.mount), ""};
    front_ = {d + "/front.avi", d + "/front.yaml", mountText(w.front_camera.mount), "exposure=4"};
  }

  void bothCamerasRunAtOnceAndTheCeilingOneLocalizes() {
    console::ConsoleOptions o;
    o.simulate = false;
    o.ceiling_camera = ceiling_;
    o.front_camera = front_;
    console::ConsoleController c(o);
    QVERIFY(c.start());
    gui::MainWindow w(c);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QCOMPARE(int(c.cameras().cameraNames().size()), 2);
    // The ceiling camera runs whether shown or not and fixes the pose from the codes.
    QVERIFY2(QTest::qWaitFor([&] { return c.map().pose_valid; }, 4000),
             "pose from the ceiling video");
    const auto m = c.map();
    QVERIFY2(m.pose.x > 0.2 && m.pose.x < 2.0 && m.pose.y > 0.2 && m.pose.y < 2.0,
             qPrintable(QString("pose %1, %2 (the robot turns on the spot at 1, 1)")
                            .arg(m.pose.x)
                            .arg(m.pose.y)));
    // Shown, the forward camera streams too, while the ceiling camera keeps localizing.
    c.cameras().selectCamera(1);
    QVERIFY(QTest::qWaitFor(
        [&] {
          const auto st = c.cameras().cameraStatus();
          return st.size() == 2 && st[1].fps > 5 && st[0].fps > 5;
        },
        3000));
    const auto st = c.cameras().cameraStatus();
    QCOMPARE(QString::fromStdString(st[0].role), QString("ceiling"));
    QCOMPARE(QString::fromStdString(st[1].role), QString("front"));
    QVERIFY(st[0].calibrated && st[1].calibrated);
    // A video file takes no camera controls, and says so.
    QVERIFY(QString::fromStdString(st[1].refused).contains("video file"));
    QVERIFY2(st[0].refused.empty(), "nothing asked of the ceiling video, nothing refused");
    QTest::qWait(200);
    bool listed = false;
    for (auto* l : w.connectionPanel()->findChildren<QLabel*>())
      listed = listed ||
               (l->text().contains("ceiling ceiling.avi") && l->text().contains("front front.avi"));
    QVERIFY2(listed, "both cameras in the Connection panel");
    // The Cameras… settings replace them while the console runs, and are remembered.
    w.applyCameras(
        {QString::fromStdString(ceiling_.source), QString::fromStdString(ceiling_.info_path),
         QString::fromStdString(ceiling_.mount), "size=640x480"},
        {});
    QCOMPARE(int(c.cameras().cameraNames().size()), 1);
    QCOMPARE(QSettings().value("hardware/ceiling_camera_controls").toString(),
             QString("size=640x480"));
    QVERIFY(QTest::qWaitFor([&] { return c.cameras().cameraStatus()[0].fps > 5; }, 3000));
    c.shutdown();
  }

  void aCorruptCalibrationOrLandmarkMapAtStartFallsBackToTheLastGoodOne() {
    const std::string d = dir_.path().toStdString();
    const std::string cache = d + "/last-good", lm = d + "/landmarks.yaml",
                      cal = d + "/ceiling-edit.yaml";
    std::ofstream(lm) << "landmarks:\n  - {id: 1, x: 0.2, y: 0.1}\n  - {id: 2, x: 1.6, y: 0.1}\n";
    QVERIFY(QFile::copy(QString::fromStdString(ceiling_.info_path), QString::fromStdString(cal)));
    console::ConsoleOptions o;
    o.simulate = false;
    o.ceiling_camera = {ceiling_.source, cal, ceiling_.mount, ""};
    o.landmarks_path = lm;
    o.last_good_dir = cache;
    {
      console::ConsoleController c(o);  // both load, and are kept
      QVERIFY(c.start());
      QCOMPARE(int(c.map().landmarks.size()), 2);
      c.shutdown();
    }
    // Both broken by an edit: a typo in the landmark map, a truncated calibration.
    const std::string bad_lm =
        "landmarks:\n  - {id: 1, x: 0.2, y: 0.1}\n  - {id: 2, x: 1,6, y: 0.1}\n";
    std::ofstream(lm) << bad_lm;
    std::ofstream(cal, std::ios::trunc)
        << "image_width: 640\nimage_height: 480\ncamera_matrix:\n  rows: 3\n";
    console::ConsoleController c(o);
    QVERIFY(c.start());
    // The last good ones are in use: the landmarks, and a calibrated camera that localizes.
    QCOMPARE(int(c.map().landmarks.size()), 2);
    QVERIFY(c.cameras().cameraStatus().at(0).calibrated);
    QVERIFY(QTest::qWaitFor([&] { return c.map().pose_valid; }, 4000));
    // The operator is told which file, where and why; the files are left as they were.
    bool named_lm = false, named_cal = false;
    for (const auto& l : c.takeLog()) {
      named_lm = named_lm || (l.text.find(lm + ":3:") != std::string::npos &&
                              l.text.find("last good copy") != std::string::npos);
      named_cal = named_cal || (l.text.find(cal) != std::string::npos &&
                                l.text.find("last good copy") != std::string::npos);
    }
    QVERIFY(named_lm);
    QVERIFY(named_cal);
    std::ifstream in(lm);
    QCOMPARE(std::string((std::istreambuf_iterator<char>(in)), {}), bad_lm);
    c.shutdown();
  }
};

QTEST_MAIN(HardwareCamerasTest)
#include "hardware_test.moc"
