// Stage 1 of the wall-target method: gray image → histogram, threshold, binary image.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "common/params.h"

namespace waymark::vision {

enum class ThresholdMethod {
  kMean = 0,      // the paper: the mean of all pixel values (§II.A.2)
  kOtsu = 1,      // between-class variance maximum of the histogram
  kAdaptive = 2,  // local: per-block thresholds, smoothed; survives shadows and uneven light
};

struct BinarizeParams {
  ThresholdMethod method = ThresholdMethod::kAdaptive;
  /// Adaptive: side of the blocks thresholds are computed on, px. Smaller follows light changes
  /// faster but needs modules smaller than the block; typical 8.
  int block_px = 8;
  /// Adaptive: the threshold of a block is the mean over this many blocks square around it
  /// (odd). Larger is steadier on big modules; typical 5.
  int window_blocks = 5;
  /// Adaptive: a block whose max − min is below this is flat (inside a module or the background)
  /// and takes its threshold from its neighbours. Mean/Otsu: a frame whose dark and light class
  /// means differ by less is flat and has no dark pixels. Raise on noisy sensors; typical 24.
  int min_contrast = 24;
  /// 0–255 forces this global threshold; −1 uses the method. For tuning by hand.
  int manual_threshold = -1;
};

const ParamGroup<BinarizeParams>& binarizeParamGroup();

struct BinarizeOutput {
  std::array<uint32_t, 256> histogram{};  // filled when has_histogram
  bool has_histogram = false;
  int threshold = 0;  // the global threshold used (adaptive: the image mean, for display)
  cv::Mat binary;     // CV_8U, 255 = dark, 0 = light; same size as the input
};

/// Binarises an 8-bit gray image (any size ≥ 1×1). `invert` swaps dark and light, for
/// light-on-dark codes. The histogram is computed when a global method needs it or when
/// `want_histogram` (for display). An empty input gives an empty output.
BinarizeOutput binarize(const cv::Mat& gray, const BinarizeParams& params, bool invert = false,
                        bool want_histogram = true);

/// Otsu's threshold of a 256-bin histogram.
int otsuThreshold(const std::array<uint32_t, 256>& histogram);

}  // namespace waymark::vision
