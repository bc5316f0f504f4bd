#include "qt_image.h"

namespace waymark::widgets {

QImage toQImage(const cv::Mat& m) {
  if (m.empty() || m.depth() != CV_8U) return {};
  QImage::Format f;
  switch (m.channels()) {
    case 1:
      f = QImage::Format_Grayscale8;
      break;
    case 3:
      f = QImage::Format_BGR888;
      break;
    case 4:
      f = QImage::Format_ARGB32;
      break;
    default:
      return {};
  }
  return QImage(m.data, m.cols, m.rows, static_cast<int>(m.step), f).copy();
}

}  // namespace waymark::widgets
