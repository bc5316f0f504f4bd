#include "vision/binarize.h"

#include <algorithm>
#include <array>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace waymark::vision {

const ParamGroup<BinarizeParams>& binarizeParamGroup() {
  using P = BinarizeParams;
  static const ParamGroup<P> g{
      "binarize",
      "Threshold",
      {paramField(&P::method, {"method",
                               "Method",
                               "enum",
                               0,
                               2,
                               1,
                               "Global mean (the paper), Otsu, or local adaptive (default: handles "
                               "shadows and uneven light).",
                               {"mean", "otsu", "adaptive"}}),
       paramField(&P::block_px,
                  {"block_px", "Block", "px", 4, 64, 1,
                   "Adaptive block side. Keep it at least one module wide. Typical 8."}),
       paramField(&P::window_blocks,
                  {"window_blocks", "Window", "blocks", 1, 15, 2,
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

// An output image for this thread, reused from an earlier call when nothing holds it any more.
// A fresh 2-megapixel image is some 500 pages the kernel must fault in on first touch, on every
// frame: several milliseconds of a 1920x1080 frame under virtualisation. Images still held (a
// trace kept for the display) are never reused.
cv::Mat reusableImage(cv::Size size) {
  thread_local std::array<cv::Mat, 4> pool;
  for (cv::Mat& m : pool)
    if (!m.empty() && m.size() == size && m.u && m.u->refcount == 1) return m;
  cv::Mat fresh(size, CV_8UC1);
  for (cv::Mat& m : pool)
    if (m.empty() || !m.u || m.u->refcount == 1) {  // a free slot, or one of another size
      m = fresh;
      break;
    }
  return fresh;
}

// Per-block thresholds: the block mean where the block has contrast; flat blocks are light
// (half their minimum) unless they are clearly darker than their already-computed upper/left
// neighbours' threshold, in which case they take that threshold and so read dark.
cv::Mat blockThresholds(const cv::Mat& gray, const BinarizeParams& p) {
  const int bs = std::max(2, p.block_px);
  const int bw = (gray.cols + bs - 1) / bs, bh = (gray.rows + bs - 1) / bs;
  // Per-block min, max and sum. Each band of `bs` rows is first folded column-wise (one
  // vectorisable min/max/add per pixel), then each column group of the band is reduced.
  std::vector<int> mn(static_cast<size_t>(bw) * bh), mx(mn.size()), sum(mn.size()), cnt(mn.size());
  const int cols = gray.cols;
  std::vector<uint8_t> cmin(cols), cmax(cols);
  std::vector<uint16_t> csum(cols);
  for (int by = 0; by < bh; ++by) {
    const int y0 = by * bs, y1 = std::min(gray.rows, y0 + bs);
    std::fill(cmin.begin(), cmin.end(), 255);
    std::fill(cmax.begin(), cmax.end(), 0);
    std::fill(csum.begin(), csum.end(), 0);
    for (int y = y0; y < y1; ++y) {
      const uint8_t* __restrict row = gray.ptr<uint8_t>(y);
      uint8_t* __restrict lo = cmin.data();
      uint8_t* __restrict hi = cmax.data();
      uint16_t* __restrict su = csum.data();
      for (int x = 0; x < cols; ++x) {
        lo[x] = std::min(lo[x], row[x]);
        hi[x] = std::max(hi[x], row[x]);
        su[x] = static_cast<uint16_t>(su[x] + row[x]);
      }
    }
    for (int bx = 0; bx < bw; ++bx) {
      const int x0 = bx * bs, x1 = std::min(gray.cols, x0 + bs);
      int lo = 255, hi = 0, su = 0;
      for (int x = x0; x < x1; ++x) {
        lo = std::min<int>(lo, cmin[x]);
        hi = std::max<int>(hi, cmax[x]);
        su += csum[x];
      }
      const size_t k = static_cast<size_t>(by) * bw + bx;
      mn[k] = lo;
      mx[k] = hi;
      sum[k] = su;
      cnt[k] = (x1 - x0) * (y1 - y0);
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
        // Dark only when clearly darker than the neighbours' threshold — by half the contrast a
        // block needs, less in deep shadow where every level is compressed: a flat block near
        // the threshold (a dim ceiling beside a code) would otherwise inherit it, pass it on
        // down the column and read as speckle.
        const float mean_k = static_cast<float>(sum[k]) / cnt[k];
        auto darker = [&](float nb) {
          return mean_k + std::min(p.min_contrast / 2.0f, 0.25f * nb) < nb;
        };
        if (by > 0 && bx > 0) {
          const float nb = (t.at<float>(by - 1, bx) + 2 * t.at<float>(by, bx - 1) +
                            t.at<float>(by - 1, bx - 1)) /
                           4.0f;
          if (darker(nb)) thr = nb;
        } else if (by > 0 || bx > 0) {
          const float nb = by > 0 ? t.at<float>(by - 1, bx) : t.at<float>(by, bx - 1);
          if (darker(nb)) thr = nb;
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

BinarizeOutput binarize(const cv::Mat& gray, const BinarizeParams& p, bool invert,
                        bool want_histogram) {
  BinarizeOutput out;
  if (gray.empty() || gray.type() != CV_8UC1) return out;
  const bool global = p.manual_threshold >= 0 || p.method != ThresholdMethod::kAdaptive;
  out.has_histogram = want_histogram || global;
  uint64_t sum = 0;
  if (out.has_histogram) {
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
  const int mean = static_cast<int>(sum / (static_cast<uint64_t>(gray.total())));  // 0 without

  out.binary = reusableImage(gray.size());
  const uint8_t dark = invert ? 0 : 255, light = invert ? 255 : 0;

  if (global) {
    out.threshold = p.manual_threshold >= 0              ? std::min(255, p.manual_threshold)
                    : p.method == ThresholdMethod::kMean ? mean
                                                         : otsuThreshold(out.histogram);
    // A frame whose two classes differ by less than min_contrast is flat (a bare ceiling, a wall):
    // splitting its noise would only manufacture finder-like specks, so nothing is dark.
    double m0 = 0, n0 = 0, m1 = 0, n1 = 0;
    for (int i = 0; i < 256; ++i) {
      if (i <= out.threshold) {
        m0 += static_cast<double>(i) * out.histogram[i];
        n0 += out.histogram[i];
      } else {
        m1 += static_cast<double>(i) * out.histogram[i];
        n1 += out.histogram[i];
      }
    }
    const bool flat =
        p.manual_threshold < 0 && (n0 == 0 || n1 == 0 || m1 / n1 - m0 / n0 < p.min_contrast);
    if (flat) {
      out.binary.setTo(light);
      return out;
    }
    const uint8_t thr = static_cast<uint8_t>(out.threshold);
    const int rows = gray.rows, cols = gray.cols;  // locals: the stores below cannot alias them
    for (int y = 0; y < rows; ++y) {
      const uint8_t* __restrict in = gray.ptr<uint8_t>(y);
      uint8_t* __restrict o = out.binary.ptr<uint8_t>(y);
      for (int x = 0; x < cols; ++x) o[x] = in[x] <= thr ? dark : light;
    }
    return out;
  }

  out.threshold = mean;
  const cv::Mat t = blockThresholds(gray, p);
  const int bs = std::max(2, p.block_px);
  // Expand each block row's thresholds to one value per column once, then compare row by row.
  const int rows = gray.rows, cols = gray.cols;  // locals: the stores below cannot alias them
  std::vector<uint8_t> thr_row(cols);
  const uint8_t* __restrict thr = thr_row.data();
  for (int y = 0; y < rows; ++y) {
    if (y % bs == 0) {
      const float* trow = t.ptr<float>(y / bs);
      for (int x0 = 0, b = 0; x0 < cols; x0 += bs, ++b)
        std::fill(thr_row.begin() + x0, thr_row.begin() + std::min(cols, x0 + bs),
                  static_cast<uint8_t>(std::clamp(static_cast<int>(trow[b]), 0, 255)));
    }
    const uint8_t* __restrict in = gray.ptr<uint8_t>(y);
    uint8_t* __restrict o = out.binary.ptr<uint8_t>(y);
    for (int x = 0; x < cols; ++x) o[x] = in[x] <= thr[x] ? dark : light;
  }
  return out;
}

}  // namespace waymark::vision
