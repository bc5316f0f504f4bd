#include "vision/sampling.h"

#include <algorithm>
#include <cmath>

#include "vision/geometry.h"

namespace waymark::vision {

const ParamGroup<SamplingParams>& samplingParamGroup() {
  using P = SamplingParams;
  static const ParamGroup<P> g{
      "sampling",
      "Sampling",
      {paramField(&P::points_per_side, {"points_per_side", "Points per side", "", 1, 7, 1,
                                        "n x n samples in the central ninth. Typical 3."})}};
  return g;
}

cv::Point2f moduleCentre(const CorrectionOutput& c, const RevisionOutput& r, double col,
                         double row) {
  return c.mapping.map(r.x.toMapped(col), r.y.toMapped(row));
}

SamplingOutput sampleGrid(const cv::Mat& bin, const CorrectionOutput& c, const RevisionOutput& r,
                          const SamplingParams& p) {
  SamplingOutput out;
  const int dim = c.dim;
  out.bits = qr::BitMatrix(dim);
  out.confidence.assign(static_cast<size_t>(dim) * dim, 0.f);
  const int n = std::max(1, p.points_per_side);
  // Offsets inside the cell, spread over the middle third [1/3, 2/3].
  std::vector<double> off(n);
  for (int i = 0; i < n; ++i) off[i] = n == 1 ? 0.5 : 1.0 / 3 + (1.0 / 3) * (i + 0.5) / n;
  std::vector<double> mx(dim * n), my(dim * n);
  for (int k = 0; k < dim; ++k)
    for (int i = 0; i < n; ++i) {
      mx[k * n + i] = r.x.toMapped(k + off[i]);
      my[k * n + i] = r.y.toMapped(k + off[i]);
    }
  double sum_conf = 0;
  for (int row = 0; row < dim; ++row)
    for (int col = 0; col < dim; ++col) {
      int dark = 0;
      for (int a = 0; a < n; ++a)
        for (int b = 0; b < n; ++b)
          dark += darkAt(bin, c.mapping.map(mx[col * n + b], my[row * n + a]));
      const double share = static_cast<double>(dark) / (n * n);
      out.bits.set(col, row, share > 0.5);
      const float conf = static_cast<float>(std::abs(share - 0.5) * 2);
      out.confidence[static_cast<size_t>(row) * dim + col] = conf;
      sum_conf += conf;
    }
  out.mean_confidence = sum_conf / (static_cast<double>(dim) * dim);
  return out;
}


SamplingOutput sampleGridGray(const cv::Mat& gray, const CorrectionOutput& c,
                              const RevisionOutput& r, double threshold_share, cv::Point2d shift) {
  SamplingOutput out;
  const int dim = c.dim;
  out.bits = qr::BitMatrix(dim);
  out.confidence.assign(static_cast<size_t>(dim) * dim, 0.f);
  std::vector<float> v(static_cast<size_t>(dim) * dim);
  for (int row = 0; row < dim; ++row)
    for (int col = 0; col < dim; ++col)
      v[static_cast<size_t>(row) * dim + col] =
          grayAt(gray, moduleCentre(c, r, col + 0.5 + shift.x, row + 0.5 + shift.y));
  // Known modules of the three finders: ring at Chebyshev distance 3 and core ≤ 1 are dark, the
  // ring at distance 2 is light.
  double dark = 0, light = 0;
  int nd = 0, nl = 0;
  for (auto [ox, oy] : {std::pair{0, 0}, {dim - 7, 0}, {0, dim - 7}})
    for (int y = 0; y < 7; ++y)
      for (int x = 0; x < 7; ++x) {
        const int d = std::max(std::abs(x - 3), std::abs(y - 3));
        const float g = v[static_cast<size_t>(oy + y) * dim + ox + x];
        if (d == 2) {
          light += g;
          ++nl;
        } else {
          dark += g;
          ++nd;
        }
      }
  const double md = dark / nd, ml = light / nl;
  const double thr = md + threshold_share * (ml - md), contrast = std::max(1.0, ml - md);
  double sum_conf = 0;
  for (int row = 0; row < dim; ++row)
    for (int col = 0; col < dim; ++col) {
      const float g = v[static_cast<size_t>(row) * dim + col];
      out.bits.set(col, row, g < thr);
      const float conf = static_cast<float>(std::min(1.0, std::abs(g - thr) / (contrast / 2)));
      out.confidence[static_cast<size_t>(row) * dim + col] = conf;
      sum_conf += conf;
    }
  out.mean_confidence = sum_conf / (static_cast<double>(dim) * dim);
  return out;
}

}  // namespace waymark::vision
