// Small geometry helpers shared by the stages: lines fitted by least squares, intersections, and
// reading a binary image at sub-pixel positions.
#pragma once

#include <algorithm>
#include <cmath>

#include <vector>

#include <opencv2/core.hpp>

namespace waymark::vision {

/// A line through `point` with unit direction `dir`.
struct Line2 {
  cv::Point2f point;
  cv::Point2f dir{1, 0};
  /// Signed distance of q from the line; positive on the left of dir in image coordinates
  /// (i.e. towards dir rotated by +90°: (−dir.y, dir.x)).
  float signedDistance(cv::Point2f q) const {
    const cv::Point2f d = q - point;
    return d.x * -dir.y + d.y * dir.x;
  }
};

/// Total least squares fit (principal axis); rms = RMS perpendicular distance. Needs ≥ 2 points.
bool fitLine(const std::vector<cv::Point2f>& pts, Line2& line, double* rms = nullptr);

/// Intersection of two lines; false when they are (nearly) parallel.
bool intersect(const Line2& a, const Line2& b, cv::Point2f& out);

/// floor() for the pixel lookups: a truncation and a compare, where std::floor is a library call
/// on the baseline x86-64 instruction set (no SSE4.1 rounding). `v` is first limited to
/// [lo, hi] (NaN to lo), so the truncation is always defined.
inline int floorInt(float v, float lo, float hi) {
  v = !(v >= lo) ? lo : v > hi ? hi : v;
  const int t = static_cast<int>(v);
  return t - (v < static_cast<float>(t));
}

/// 1 when the binary pixel containing p is dark (255); pixels outside the image are light.
inline bool darkAt(const cv::Mat& binary, cv::Point2f p) {
  // Compared as floats first (NaN fails too), so the truncation below is a floor and in range.
  if (!(p.x >= 0 && p.y >= 0 && p.x < binary.cols && p.y < binary.rows)) return false;
  const int x = static_cast<int>(p.x), y = static_cast<int>(p.y);
  return binary.ptr<uint8_t>(y)[x] != 0;
}

/// grayAt near or beyond the border: the border pixels extend outwards.
float grayAtBorder(const cv::Mat& g, float x, float y);

/// Bilinear gray value at a position in pixel-edge coordinates (pixel i covers [i, i+1)); the
/// border pixels extend outwards.
inline float grayAt(const cv::Mat& g, cv::Point2f p) {
  const float x = p.x - 0.5f, y = p.y - 0.5f;
  if (!(x >= 0 && y >= 0 && x < g.cols - 1 && y < g.rows - 1))
    return grayAtBorder(g, x, y);                                // NaN too
  const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);  // all four pixels inside
  const float fx = x - x0, fy = y - y0;
  const uint8_t* a = g.ptr<uint8_t>(y0) + x0;
  const uint8_t* b = a + g.step[0];
  return (static_cast<float>(a[0]) * (1 - fx) + static_cast<float>(a[1]) * fx) * (1 - fy) +
         (static_cast<float>(b[0]) * (1 - fx) + static_cast<float>(b[1]) * fx) * fy;
}

inline cv::Point2f unit(cv::Point2f v) {
  const float n = std::hypot(v.x, v.y);
  return n > 0 ? v / n : cv::Point2f(1, 0);
}

}  // namespace waymark::vision
