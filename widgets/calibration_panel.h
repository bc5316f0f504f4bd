// The calibration panel: board geometry, capture a view from the live camera (or, on the
// simulator, a rendered board), the detected corners drawn on the last view, the list of views
// with their per-view error after calibrating, the RMS and intrinsics, and save as ROS
// camera_info YAML. The window runs the detection and calibration (core) and shows the results.
#pragma once

#include <QWidget>
#include <opencv2/core.hpp>

class QLabel;
class QListWidget;
class QSpinBox;
class QDoubleSpinBox;
class QCheckBox;
class QProgressBar;
class QPushButton;

namespace waymark::widgets {

/// The coverage bars (each 0 … 1), whether they are all full, and what is missing in words.
struct CoverageDisplay {
  double x = 0, y = 0, size = 0, skew = 0;
  bool complete = false;
  QString missing;
};

struct CalibrationViewDisplay {
  cv::Mat gray;
  bool found = false;
  std::vector<cv::Point2f> corners;
  double rms_px = -1;
};

class CalibrationPanel : public QWidget {
  Q_OBJECT
 public:
  explicit CalibrationPanel(QWidget* parent = nullptr);
  void setViews(const std::vector<CalibrationViewDisplay>& views, int cols, int rows);
  /// The result text; `trusted` false shows it as a warning.
  void setResult(const QString& text, bool trusted = true);
  /// Calibrate is enabled only once every bar is full.
  void setCoverage(const CoverageDisplay& c);
  bool calibrateEnabled() const;
  void setSimulatedBoardAvailable(bool on);
  bool simulatedBoard() const;
  int boardCols() const;
  int boardRows() const;
  double squareM() const;
  int shownViews() const;

 signals:
  void boardChanged(int cols, int rows, double square_m);
  void captureRequested(bool simulated_board);
  void computeRequested();
  void saveRequested(const QString& path);
  void clearRequested();

 private:
  QSpinBox* cols_;
  QSpinBox* rows_;
  QDoubleSpinBox* square_;
  QCheckBox* simulated_;
  QLabel* preview_;
  QListWidget* list_;
  QLabel* result_;
  QProgressBar* bars_[4];
  QLabel* missing_;
  QPushButton* compute_;
};

}  // namespace waymark::widgets
