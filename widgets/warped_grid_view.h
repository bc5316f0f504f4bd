// The warped-grid panel: the rectified code with its module grid, the sampled bit of every module,
// the function patterns (finders, separators, timing, alignment, format and version areas) tinted,
// the timing rows the linear revision proofreads against marked, and the codewords Reed–Solomon
// corrected outlined in red.
#pragma once

#include <QImage>
#include <QWidget>

#include "vision/qr_pipeline.h"

namespace waymark::widgets {

class WarpedGridView : public QWidget {
  Q_OBJECT
 public:
  explicit WarpedGridView(QWidget* parent = nullptr);
  /// The code to show (a decoded one, or the best attempt); nullptr clears.
  void setCode(const vision::CodeTrace* code);
  int shownDim() const { return dim_; }
  int correctedModules() const { return corrected_modules_; }
  QSize sizeHint() const override { return {300, 300}; }

 protected:
  void paintEvent(QPaintEvent*) override;
  void resizeEvent(QResizeEvent*) override { overlay_ = QImage(); }

 private:
  /// The grid, the bits, the tints, the corrections and the caption over a transparent image of
  /// the widget's size: drawn once per code shown (a frame's code is the last one's most of the
  /// time, at 30 fps), then laid over each new rectified frame.
  void drawOverlay();
  cv::Mat rectified_;
  qr::BitMatrix bits_{0};
  qr::BitMatrix function_{0};
  std::vector<uint8_t> corrected_;  // per module, 1 when in a corrected codeword
  int dim_ = 0, version_ = 0, corrected_modules_ = 0;
  bool decoded_ = false;
  QString caption_;
  QImage overlay_;  // null: to be drawn again
};

}  // namespace waymark::widgets
