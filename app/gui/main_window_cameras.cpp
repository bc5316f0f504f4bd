// The window's cameras and calibration (main_window.h): the Cameras dialog and what it applies,
// the calibration view and its captures.
#include "gui/main_window.h"

#include "gui/console_windows.h"
#include "gui/state_banner.h"

#include "common/stats.h"

#include <algorithm>
#include <cmath>

#include <QAbstractSpinBox>
#include <QAction>
#include <QApplication>
#include <QCloseEvent>
#include <QComboBox>
#include <QDateTime>
#include <QDir>
#include <QDockWidget>
#include <QHBoxLayout>
#include <QKeyEvent>
#include <QLabel>
#include <QLineEdit>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>
#include <QMouseEvent>
#include <QPlainTextEdit>
#include <QScrollArea>
#include <QSettings>
#include <QSignalBlocker>
#include <QStatusBar>
#include <QTextEdit>
#include <QToolBar>
#include <QToolButton>
#include <QVBoxLayout>

#include "arcos/messages.h"
#include "calibration_panel.h"
#include "camera_settings_dialog.h"
#include "camera_view.h"
#include "decoded_panel.h"
#include "device_panels.h"
#include "map_view.h"
#include "mission_panel.h"
#include "param_form.h"
#include "sim/chessboard_sim.h"
#include "threshold_panel.h"
#include "transport/byte_stream.h"
#include "tuning_panel.h"
#include "warped_grid_view.h"

namespace waymark::gui {

namespace {

QString q(const std::string& s) {
  return QString::fromStdString(s);
}

}  // namespace

// The calibration panel, to its session.
void MainWindow::connectCalibration() {
  connect(calibration_, &widgets::CalibrationPanel::boardChanged, this,
          [this](int cols, int rows, double sq) {
            calib_.setBoard({cols, rows, sq});
            showCalibration();
          });
  calib_.setBoard({calibration_->boardCols(), calibration_->boardRows(), calibration_->squareM()});
  connect(calibration_, &widgets::CalibrationPanel::captureRequested, this,
          &MainWindow::captureCalibrationView);
  connect(calibration_, &widgets::CalibrationPanel::clearRequested, this, [this] {
    calib_.clear();
    showCalibration();
  });
  connect(calibration_, &widgets::CalibrationPanel::computeRequested, this, [this] {
    const loc::CalibrationResult r = calib_.compute();
    showCalibration();
    c_.log(r.status ? console::LogLine::kInfo : console::LogLine::kError,
           r.status ? "calibration: RMS " + std::to_string(r.rms_px) + " px"
                    : "calibration: " + r.status.text());
  });
  connect(calibration_, &widgets::CalibrationPanel::saveRequested, this,
          [this](const QString& path) {
            const Status st = calib_.save(path.toStdString());
            c_.log(st ? console::LogLine::kInfo : console::LogLine::kError,
                   st ? "calibration saved to " + path.toStdString()
                      : "calibration not saved: " + st.text());
          });
}

void MainWindow::captureCalibrationView(bool simulated_board) {
  cv::Mat gray;
  if (simulated_board) {
    const auto info = c_.cameras().simulatedCameraInfo();
    if (!info) return;
    // The simulated operator moves the board as the coverage bars ask: over the field of view,
    // near and far, tilted.
    cv::Vec3d rvec, tvec;
    sim::chessboardSweep(sim_board_views_++, calib_.board(), info->K(), {info->width, info->height},
                         rvec, tvec);
    std::vector<double> dist(info->dist.begin(), info->dist.end());
    gray = sim::renderChessboardView(calib_.board(), info->K(), dist, rvec, tvec,
                                     {info->width, info->height});
  } else {
    gray = c_.cameras().latestGray();
  }
  if (gray.empty()) {
    c_.log(console::LogLine::kWarning, "calibration: no frame to capture");
    return;
  }
  const auto& v = calib_.addView(gray);
  c_.log(console::LogLine::kInfo, std::string("calibration: view ") +
                                      std::to_string(calib_.views().size()) +
                                      (v.found ? " — board found" : " — no board found"));
  showCalibration();
}

void MainWindow::editCameras() {
  if (c_.simulated()) {
    c_.log(console::LogLine::kInfo,
           "cameras: the simulator's cameras are its world's; on hardware this sets the robot's");
    return;
  }
  openCamerasDialog();
}

QWidget* MainWindow::openCamerasDialog() {
  const auto& o = c_.options();
  auto w = [](const console::CameraOptions& c) {
    return widgets::CameraSetting{q(c.source), q(c.info_path), q(c.mount), q(c.controls)};
  };
  // Not modal: the window and its E-STOP stay live while the operator types.
  auto* d = new widgets::CameraSettingsDialog(w(o.ceiling_camera), w(o.front_camera), this);
  d->setObjectName("dialog_cameras");
  d->setAttribute(Qt::WA_DeleteOnClose);
  connect(d, &QDialog::accepted, this, [this, d] { applyCameras(d->ceiling(), d->front()); });
  d->show();
  return d;
}

void MainWindow::applyCameras(const widgets::CameraSetting& ceiling,
                              const widgets::CameraSetting& front) {
  auto back = [](const widgets::CameraSetting& s) {
    return console::CameraOptions{s.source.toStdString(), s.calibration.toStdString(),
                                  s.mount.toStdString(), s.controls.toStdString()};
  };
  if (!c_.cameras().setHardwareCameras(back(ceiling), back(front))) return;
  // Remembered as the command line's options are.
  QSettings st;
  st.setValue("hardware/remember", true);
  for (const auto& [key, s] :
       {std::pair<QString, widgets::CameraSetting>{"ceiling", ceiling}, {"front", front}}) {
    st.setValue("hardware/" + key + "_camera", s.source);
    st.setValue("hardware/" + key + "_camera_info", s.calibration);
    st.setValue("hardware/" + key + "_mount", s.mount);
    st.setValue("hardware/" + key + "_camera_controls", s.controls);
  }
  const QSignalBlocker block(camera_combo_);
  camera_combo_->clear();
  for (const auto& n : c_.cameras().cameraNames()) camera_combo_->addItem(q(n));
  camera_combo_->setCurrentIndex(c_.cameras().selectedCamera());
}

void MainWindow::showCalibration() {
  std::vector<widgets::CalibrationViewDisplay> views;
  for (const auto& v : calib_.views()) views.push_back({v.gray, v.found, v.corners, v.rms_px});
  calibration_->setViews(views, calib_.board().cols, calib_.board().rows);
  const loc::Coverage cov = calib_.coverage();
  calibration_->setCoverage({cov.x, cov.y, cov.size, cov.skew, cov.complete, q(cov.missing)});
  const auto& r = calib_.result();
  if (r.status && r.rms_px > 0) {
    calibration_->setResult(q(loc::describeCalibration(r)), r.trustworthy());
  } else if (!r.status && !r.status.message().empty()) {
    calibration_->setResult(q(r.status.text()), false);
  } else {
    calibration_->setResult(
        tr("%1 of %2 views show the board").arg(calib_.foundViews()).arg(calib_.views().size()),
        true);
  }
}

}  // namespace waymark::gui
