// Exposure control (the ceiling paper's camera policy): keep the mean intensity of the frame at
// a target by adjusting the exposure time multiplicatively, damped, within limits.
#pragma once

#include <opencv2/core.hpp>

#include "common/params.h"

namespace waymark::vision {

enum class ExposureMode { kFixed = 0, kMeanTarget = 1 };

struct ExposureParams {
  ExposureMode mode = ExposureMode::kMeanTarget;
  /// Mean gray level to hold, 0–255. Typical 110.
  double target_mean = 110;
  /// Fraction of the log-ratio correction applied per frame (1 = jump at once). Typical 0.5.
  double gain = 0.5;
  /// Errors below this many gray levels are left alone (avoids hunting). Typical 4.
  double deadband = 4;
  /// Exposure limits, ms. Short exposures limit motion blur (2.5 m/s × 1 ms = 2.5 mm).
  double min_ms = 0.05, max_ms = 20;
  /// Fixed mode: the exposure used, ms.
  double fixed_ms = 1.0;
};

const ParamGroup<ExposureParams>& exposureParamGroup();

/// The next exposure for a frame of mean `mean_gray` taken at `current_ms`.
double nextExposure(double mean_gray, double current_ms, const ExposureParams& p);

/// Mean gray level of an 8-bit image (colour images are averaged over channels).
double meanGray(const cv::Mat& img);

}  // namespace waymark::vision
