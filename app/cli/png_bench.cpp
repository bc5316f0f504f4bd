// bench-record's comparison of lossless encoders on the session's own frames: OpenCV's imencode
// (libpng with its filter chosen per row) against libpng with one filter for the whole image, and
// how far each is from the frames' entropy.
#include "cli/png_bench.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "common/stats.h"
#include "record/png_encoder.h"

namespace waymark::cli {
namespace {

struct EncoderFigures {
  std::vector<double> ms;  // per frame
  double bytes = 0;        // all frames
  bool lossless = true;    // every frame decoded (by OpenCV) to its own pixels
};

/// Each frame encoded by `encode`; `same_as(i)` is what frame i must decode to (the frame itself
/// for a lossless coder).
template <class Encode, class Expect>
EncoderFigures measure(const std::vector<cv::Mat>& frames, Encode encode, Expect same_as) {
  EncoderFigures f;
  for (size_t i = 0; i < frames.size(); ++i) {
    const cv::Mat& img = frames[i];
    const auto t0 = std::chrono::steady_clock::now();
    const std::vector<uint8_t> bytes = encode(img);
    f.ms.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    f.bytes += double(bytes.size());
    const cv::Mat back = cv::imdecode(bytes, cv::IMREAD_UNCHANGED), want = same_as(i);
    f.lossless = f.lossless && back.size() == want.size() && back.type() == want.type() &&
                 cv::norm(back, want, cv::NORM_INF) == 0;
  }
  return f;
}

/// The sensor noise's standard deviation, gray levels, from two frames of the same view (the
/// simulator draws each frame's noise anew): their difference holds two noises.
double noiseSigma(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat d;
  cv::subtract(a, b, d, cv::noArray(), CV_32F);
  cv::Scalar mean, sd;
  cv::meanStdDev(d.reshape(1), mean, sd);
  return sd[0] / std::sqrt(2.0);
}

}  // namespace

namespace {

struct Row {
  std::string name;
  std::function<std::vector<uint8_t>(const cv::Mat&)> encode;
};

double bytesOf(const cv::Mat& m) {
  return double(m.total() * m.elemSize());
}

/// One line per encoder: median ms per frame per camera, MB per minute, share of raw, whether
/// every frame decodes (with OpenCV) to `expect(camera, i)`, and the time against the first row.
template <class Expect>
void printRows(const std::vector<Row>& rows, const std::vector<cv::Mat>& ceiling,
               const std::vector<cv::Mat>& front, double frames_per_minute, const char* same,
               Expect expect) {
  const double raw_per_pair = bytesOf(ceiling.front()) + bytesOf(front.front());
  std::printf("  %-58s %10s %10s %9s %8s %9s %9s\n", "encoder", "ceiling_ms", "front_ms", "MB/min",
              "of_raw", same, "time/ref");
  double reference_ms = 0;
  for (const Row& r : rows) {
    const EncoderFigures c = measure(ceiling, r.encode, [&](size_t i) { return expect(0, i); }),
                         f = measure(front, r.encode, [&](size_t i) { return expect(1, i); });
    const double per_pair = c.bytes / double(ceiling.size()) + f.bytes / double(front.size());
    const double ms = median(c.ms) + median(f.ms);
    if (reference_ms == 0) reference_ms = ms;
    std::printf("  %-58s %10.2f %10.2f %9.1f %7.0f%% %9s %9.2f\n", r.name.c_str(), median(c.ms),
                median(f.ms), per_pair * frames_per_minute / 2 / 1e6, 100 * per_pair / raw_per_pair,
                c.lossless && f.lossless ? "yes" : "NO", ms / reference_ms);
  }
}

std::vector<uint8_t> opencvEncode(const cv::Mat& m, const char* ext,
                                  const std::vector<int>& params) {
  std::vector<uint8_t> b;
  cv::imencode(ext, m, b, params);
  return b;
}

}  // namespace

void printPngComparison(const std::vector<cv::Mat>& ceiling, const std::vector<cv::Mat>& front,
                        const cv::Mat& ceiling_again, const cv::Mat& front_again,
                        double frames_per_minute) {
  std::vector<Row> rows;
  rows.push_back({"opencv imencode (level 1, Huffman only; the reference)", [](const cv::Mat& m) {
                    return opencvEncode(m, ".png",
                                        {cv::IMWRITE_PNG_COMPRESSION, 1, cv::IMWRITE_PNG_STRATEGY,
                                         cv::IMWRITE_PNG_STRATEGY_HUFFMAN_ONLY});
                  }});
  for (rec::PngFilter f : {rec::PngFilter::kSub, rec::PngFilter::kUp, rec::PngFilter::kAverage,
                           rec::PngFilter::kPaeth, rec::PngFilter::kAdaptive})
    rows.push_back({"libpng, filter " + rec::pngFilterName(f) + ", Huffman only" +
                        (f == rec::PngFilter::kAverage ? " (the recorder's)" : ""),
                    [f](const cv::Mat& m) {
                      return rec::encodePng(m, {f, 1, true});
                    }});
  std::printf(
      "png on these frames (%zu ceiling, %zu front; MB per minute for both cameras at "
      "the session's rate; of_raw: of the frames' pixels):\n",
      ceiling.size(), front.size());
  printRows(rows, ceiling, front, frames_per_minute, "lossless",
            [&](int cam, size_t i) { return cam == 0 ? ceiling[i] : front[i]; });
  // Noise drawn independently for each sample cannot be predicted: a lossless coder must store
  // at least its entropy, log2(σ·√(2πe)) bits per sample (the Gaussian's, for σ of a gray level
  // or more), whatever it does with the picture under it.
  const double sc = noiseSigma(ceiling.back(), ceiling_again),
               sf = noiseSigma(front.back(), front_again);
  auto bits = [](double sigma) { return std::log2(sigma * std::sqrt(2 * M_PI * M_E)); };
  const double floor_pair =
      bits(sc) / 8 * bytesOf(ceiling.front()) + bits(sf) / 8 * bytesOf(front.front());
  std::printf(
      "  the cameras' noise, from two frames of the same view: ceiling %.2f, front %.2f "
      "gray levels, %.2f and %.2f bits per sample that no lossless coder removes: at "
      "least %.1f MB per minute (%.0f %% of raw)\n",
      sc, sf, bits(sc), bits(sf), floor_pair * frames_per_minute / 2 / 1e6,
      100 * floor_pair / (bytesOf(ceiling.front()) + bytesOf(front.front())));
}

void printJpegComparison(const std::vector<cv::Mat>& ceiling, const std::vector<cv::Mat>& front,
                         double frames_per_minute, int quality) {
  // Optimized Huffman tables and progressive order change the file, not the coefficients: the
  // decoded pixels must equal the baseline's.
  std::vector<cv::Mat> base_c, base_f;
  for (const cv::Mat& m : ceiling)
    base_c.push_back(
        cv::imdecode(opencvEncode(m, ".jpg", {cv::IMWRITE_JPEG_QUALITY, quality}), -1));
  for (const cv::Mat& m : front)
    base_f.push_back(
        cv::imdecode(opencvEncode(m, ".jpg", {cv::IMWRITE_JPEG_QUALITY, quality}), -1));
  const std::vector<Row> rows = {
      {"opencv imencode, baseline (the reference)",
       [quality](const cv::Mat& m) {
         return opencvEncode(m, ".jpg", {cv::IMWRITE_JPEG_QUALITY, quality});
       }},
      {"opencv imencode, optimized Huffman tables (the recorder's)",
       [quality](const cv::Mat& m) {
         return opencvEncode(m, ".jpg",
                             {cv::IMWRITE_JPEG_QUALITY, quality, cv::IMWRITE_JPEG_OPTIMIZE, 1});
       }},
      {"opencv imencode, optimized and progressive",
       [quality](const cv::Mat& m) {
         return opencvEncode(m, ".jpg",
                             {cv::IMWRITE_JPEG_QUALITY, quality, cv::IMWRITE_JPEG_OPTIMIZE, 1,
                              cv::IMWRITE_JPEG_PROGRESSIVE, 1});
       }},
  };
  std::printf(
      "jpeg at quality %d on these frames (%zu ceiling, %zu front; same_px: decoded to the "
      "baseline's pixels):\n",
      quality, ceiling.size(), front.size());
  printRows(rows, ceiling, front, frames_per_minute, "same_px",
            [&](int cam, size_t i) { return cam == 0 ? base_c[i] : base_f[i]; });
}

}  // namespace waymark::cli
