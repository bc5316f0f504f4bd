#include "vision/binarize.h"

#include <algorithm>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace waymark::vision {

const ParamGroup<BinarizeParams>& binarizeParamGroup() {
  using P = BinarizeParams;
  static const ParamGroup<P> g{
      "binarize",
      "Threshold",
      {paramField(&P::method, {"method", "Method", "enum", 0, 2, 1,
                               "Global mean (the paper), Otsu, or local adaptive (default: handles "
                               "shadows and uneven light).",
                               {"mean", "otsu", "adaptive"}}),
       paramField(&P::block_px, {"block_px", "Block", "px", 4, 64, 1,
                                 "Adaptive block side. Keep it at least one module wide. Typical 8."}),
       paramField(&P::window_blocks, {"window_blocks", "Window", "blocks", 1, 15, 2,
                                      "Adaptive: blocks averaged around each block (odd). Typical 5."}),
       paramField(&P::min_contrast, {"min_contrast", "Min contrast", "gray", 0, 128, 1,
                                     "Adaptive: flatter blocks inherit neighbours' threshold. "
                                     "Typical 24."}),
       paramField(&P::manual_threshold,
                  {"manual_threshold", "Manual threshold", "gray", -1, 255, 1,
                   "Forces one global threshold (0-255); -1 leaves it to the method."})}};
  return g;
}

int otsuThreshold(const std::array<uint32_t, 256>& h) {
  double total = 0, sum = 0;
  for (int i = 0; i < 256; ++i) {
    total += h[i];
    sum += static_cast<double>(i) * h[i];
  }
  if (total == 0) return 128;
  double w0 = 0, sum0 = 0, best = -1;
  int best_t = 128;
  for (int t = 0; t < 256; ++t) {
    w0 += h[t];
    sum0 += static_cast<double>(t) * h[t];
    const double w1 = total - w0;
    if (w0 == 0 || w1 == 0) continue;
    const double m0 = sum0 / w0, m1 = (sum - sum0) / w1;
    const double between = w0 * w1 * (m0 - m1) * (m0 - m1);
    if (between > best) {
      best = between;
      best_t = t;
    }
  }
  return best_t;
}

namespace {

// Per-block thresholds: the block mean where the block has contrast; flat blocks are light
// (half their minimum) unless they are darker than their already-computed upper/left
// neighbours' threshold, in which case they take that threshold and so read dark.
cv::Mat blockThresholds(const cv::Mat& gray, const BinarizeParams& p) {
  const int bs = std::max(2, p.block_px);
  const int bw = (gray.cols + bs - 1) / bs, bh = (gray.rows + bs - 1) / bs;
  // Per-block min, max and sum, accumulated row by row (tight loops the compiler vectorises).
  std::vector<int> mn(static_cast<size_t>(bw) * bh, 255), mx(mn.size(), 0), sum(mn.size(), 0),
      cnt(mn.size(), 0);
  for (int y = 0; y < gray.rows; ++y) {
    const uint8_t* row = gray.ptr<uint8_t>(y);
    const size_t base = static_cast<size_t>(y / bs) * bw;
    for (int bx = 0; bx < bw; ++bx) {
      const int x0 = bx * bs, x1 = std::min(gray.cols, x0 + bs);
      int lo = 255, hi = 0, s = 0;
      for (int x = x0; x < x1; ++x) {
        const int v = row[x];
        lo = std::min(lo, v);
        hi = std::max(hi, v);
        s += v;
      }
      const size_t k = base + bx;
      mn[k] = std::min(mn[k], lo);
      mx[k] = std::max(mx[k], hi);
      sum[k] += s;
      cnt[k] += x1 - x0;
    }
  }
  cv::Mat t(bh, bw, CV_32F);
  for (int by = 0; by < bh; ++by)
    for (int bx = 0; bx < bw; ++bx) {
      const size_t k = static_cast<size_t>(by) * bw + bx;
      float thr;
      if (mx[k] - mn[k] >= p.min_contrast) {
        thr = static_cast<float>(sum[k]) / cnt[k];
      } else {
        thr = mn[k] / 2.0f;
        if (by > 0 && bx > 0) {
          const float nb = (t.at<float>(by - 1, bx) + 2 * t.at<float>(by, bx - 1) +
                            t.at<float>(by - 1, bx - 1)) / 4.0f;
          if (mn[k] < nb) thr = nb;
        } else if (by > 0 || bx > 0) {
          const float nb = by > 0 ? t.at<float>(by - 1, bx) : t.at<float>(by, bx - 1);
          if (mn[k] < nb) thr = nb;
        }
      }
      t.at<float>(by, bx) = thr;
    }
  const int win = std::max(1, p.window_blocks | 1);
  cv::Mat smooth;
  cv::blur(t, smooth, cv::Size(win, win), cv::Point(-1, -1), cv::BORDER_REPLICATE);
  return smooth;
}

}  // namespace

BinarizeOutput binarize(const cv::Mat& gray, const BinarizeParams& p, bool invert) {
  BinarizeOutput out;
  if (gray.empty() || gray.type() != CV_8UC1) return out;
  uint64_t sum = 0;
  {
    // Four interleaved histograms avoid the store-to-load stall on runs of equal pixels.
    std::array<std::array<uint32_t, 256>, 4> h{};
    for (int y = 0; y < gray.rows; ++y) {
      const uint8_t* row = gray.ptr<uint8_t>(y);
      int x = 0;
      for (; x + 4 <= gray.cols; x += 4) {
        ++h[0][row[x]];
        ++h[1][row[x + 1]];
        ++h[2][row[x + 2]];
        ++h[3][row[x + 3]];
      }
      for (; x < gray.cols; ++x) ++h[0][row[x]];
    }
    for (int i = 0; i < 256; ++i) out.histogram[i] = h[0][i] + h[1][i] + h[2][i] + h[3][i];
  }
  for (int i = 0; i < 256; ++i) sum += static_cast<uint64_t>(i) * out.histogram[i];
  const int mean = static_cast<int>(sum / (static_cast<uint64_t>(gray.total())));
  out.binary.create(gray.size(), CV_8UC1);
  const uint8_t dark = invert ? 0 : 255, light = invert ? 255 : 0;

  if (p.manual_threshold >= 0 || p.method != ThresholdMethod::kAdaptive) {
    out.threshold = p.manual_threshold >= 0 ? std::min(255, p.manual_threshold)
                    : p.method == ThresholdMethod::kMean ? mean
                                                          : otsuThreshold(out.histogram);
    const int thr = out.threshold;
    for (int y = 0; y < gray.rows; ++y) {
      const uint8_t* in = gray.ptr<uint8_t>(y);
      uint8_t* o = out.binary.ptr<uint8_t>(y);
      for (int x = 0; x < gray.cols; ++x) o[x] = in[x] <= thr ? dark : light;
    }
    return out;
  }

  out.threshold = mean;
  const cv::Mat t = blockThresholds(gray, p);
  const int bs = std::max(2, p.block_px);
  // Expand each block row's thresholds to one value per column once, then compare row by row.
  std::vector<uint8_t> thr(gray.cols);
  for (int y = 0; y < gray.rows; ++y) {
    if (y % bs == 0) {
      const float* trow = t.ptr<float>(y / bs);
      for (int x = 0; x < gray.cols; ++x)
        thr[x] = static_cast<uint8_t>(std::clamp(static_cast<int>(trow[x / bs]), 0, 255));
    }
    const uint8_t* in = gray.ptr<uint8_t>(y);
    uint8_t* o = out.binary.ptr<uint8_t>(y);
    for (int x = 0; x < gray.cols; ++x) o[x] = in[x] <= thr[x] ? dark : light;
  }
  return out;
}

}  // namespace waymark::vision
