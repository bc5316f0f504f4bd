// cv::Mat → QImage (a deep copy, so the QImage outlives the frame).
#pragma once

#include <QImage>
#include <opencv2/core.hpp>

namespace waymark::widgets {

/// 8-bit gray, BGR or BGRA images; anything else gives a null QImage.
QImage toQImage(const cv::Mat& m);

}  // namespace waymark::widgets
