// bench-record's comparison of image encoders on a session's frames (png_bench.cpp).
#pragma once

#include <vector>

#include <opencv2/core.hpp>

namespace waymark::cli {

/// Encodes every frame with each encoder, checks that OpenCV decodes it to the same pixels, and
/// prints per encoder the median time per frame and the size per minute at `frames_per_minute`
/// (both cameras together); then the floor for any lossless coder, from the sensor noise
/// measured between the last frames and `*_again`, the same views rendered again.
void printPngComparison(const std::vector<cv::Mat>& ceiling, const std::vector<cv::Mat>& front,
                        const cv::Mat& ceiling_again, const cv::Mat& front_again,
                        double frames_per_minute);
/// The same for jpeg at `quality`: OpenCV's baseline against optimized Huffman tables and
/// progressive order, each checked to decode to the baseline's pixels.
void printJpegComparison(const std::vector<cv::Mat>& ceiling, const std::vector<cv::Mat>& front,
                         double frames_per_minute, int quality);

}  // namespace waymark::cli
