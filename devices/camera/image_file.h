// Reading still images from files with clear errors: a missing, empty, truncated or non-image
// file, or one whose header promises an absurd size, is refused with a message, never a crash or
// an out-of-memory kill.
#pragma once

#include <string>

#include <opencv2/core.hpp>

#include "common/status.h"

namespace waymark::dev {

struct ImageLimits {
  /// Largest accepted image, pixels (width × height). 100 MP covers any camera frame.
  long long max_pixels = 100LL * 1000 * 1000;
  /// Largest accepted file, bytes.
  long long max_file_bytes = 512LL * 1024 * 1024;
};

/// Width and height from the file header (PNG, JPEG, WebP, BMP, PNM, TIFF unknown → 0×0).
/// Returns false when the header is recognised but broken.
bool peekImageSize(const std::string& bytes, int& width, int& height);

/// Loads `path` as 8-bit gray. On failure returns a status and leaves `gray` empty.
Status loadGrayImage(const std::string& path, cv::Mat& gray, const ImageLimits& limits = {});
/// Loads `path` in colour (BGR, 8-bit).
Status loadColorImage(const std::string& path, cv::Mat& bgr, const ImageLimits& limits = {});

}  // namespace waymark::dev
