// The threshold panel: the live 256-bin histogram of the frame (QtCharts) with the threshold used
// drawn as a line, the method (the paper's mean, Otsu, adaptive) and a manual threshold. Emits the
// operator's choice; the controller applies it from the next frame.
#pragma once

#include <QWidget>

#include "vision/binarize.h"

class QComboBox;
class QCheckBox;
class QSlider;
class QLabel;
namespace QtCharts {
class QChartView;
class QLineSeries;
class QAreaSeries;
class QValueAxis;
}  // namespace QtCharts

namespace waymark::widgets {

class ThresholdPanel : public QWidget {
  Q_OBJECT
 public:
  explicit ThresholdPanel(QWidget* parent = nullptr);
  /// The histogram and threshold of the frame just processed; `copy_scale` 2 or 4 when the
  /// pipeline read it from the frame's half- or quarter-size copy (the histogram counts its
  /// pixels).
  void setBinarization(const vision::BinarizeOutput& out, vision::ThresholdMethod used,
                       double copy_scale = 1);
  /// Shows the current parameters without emitting anything.
  void setParams(const vision::BinarizeParams& p);
  int shownThreshold() const { return shown_threshold_; }
  double shownPeak() const { return shown_peak_; }

 signals:
  void paramsEdited(vision::ThresholdMethod method, int manual_threshold);  // −1 = none

 private:
  void emitEdited();
  void showManual(bool on);
  QComboBox* method_;
  QCheckBox* manual_;
  QSlider* slider_;
  QLabel* value_;
  QLabel* info_;
  QtCharts::QChartView* view_;
  QtCharts::QLineSeries* hist_;
  QtCharts::QLineSeries* line_;
  QtCharts::QValueAxis* ay_;
  int shown_threshold_ = -1;
  double shown_peak_ = 0;
  bool updating_ = false;
};

}  // namespace waymark::widgets
