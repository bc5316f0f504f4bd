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

namespace waymark::widgets {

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
  void setResult(const QString& text);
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
};

}  // namespace waymark::widgets
