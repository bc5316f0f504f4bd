// Lossless PNG for a recording's frames, written with libpng directly: one row filter for the
// whole image and Huffman-only deflate. A camera's frames are noisy, so LZ77 finds few matches
// and trying every filter on every row (libpng's default, which OpenCV's imencode keeps) costs
// more than it saves. The stream is standard PNG: any decoder reads it.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace waymark::rec {

/// PNG's row filters (ISO/IEC 15948, 9.2); kAdaptive lets libpng choose one per row.
enum class PngFilter { kNone, kSub, kUp, kAverage, kPaeth, kAdaptive };
std::string pngFilterName(PngFilter f);

struct PngSettings {
  PngFilter filter = PngFilter::kPaeth;
  int zlib_level = 1;        // 1-9
  bool huffman_only = true;  // Z_HUFFMAN_ONLY (else zlib's default strategy)
};

/// `image` (CV_8UC1 as gray, CV_8UC3 as BGR) as a PNG file's bytes; empty for any other image
/// or when libpng fails.
std::vector<uint8_t> encodePng(const cv::Mat& image, const PngSettings& s = {});

}  // namespace waymark::rec
