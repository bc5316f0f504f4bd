#include "vision/sampling.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "vision/geometry.h"

namespace waymark::vision {

const ParamGroup<SamplingParams>& samplingParamGroup() {
  using P = SamplingParams;
  static const ParamGroup<P> g{
      "sampling",
      "Sampling",
      {paramField(&P::points_per_side,
                  {"points_per_side", "Points per side", "", 1, 7, 1,
                   "n x n samples in the central ninth; the ceiling camera takes 3. Typical 1."})}};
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
  // Dark samples per module of the current row. For a projective grid the mapping's terms in
  // the column coordinate are computed once per column and the row's once per sample row: a
  // sample then costs three additions and a division (the same arithmetic as map()).
  std::vector<int> dark_in(dim);
  const bool projective = c.mapping.isProjective();
  const cv::Matx33d& h = c.mapping.matrix();
  std::vector<double> tx(dim * n), ty(dim * n), tw(dim * n);
  if (projective)
    for (int j = 0; j < dim * n; ++j) {
      tx[j] = h(0, 0) * mx[j];
      ty[j] = h(1, 0) * mx[j];
      tw[j] = h(2, 0) * mx[j];
    }
  std::vector<int> xi(projective ? dim * n : 0), yi(xi.size());
  const float cols = static_cast<float>(bin.cols), rows = static_cast<float>(bin.rows);
  const size_t step = bin.step[0];
  const uint8_t* data = bin.data;
  double sum_conf = 0;
  for (int row = 0; row < dim; ++row) {
    std::fill(dark_in.begin(), dark_in.end(), 0);
    for (int a = 0; a < n; ++a) {
      const double yy = my[row * n + a];
      if (!projective) {
        for (int j = 0; j < dim * n; ++j) dark_in[j / n] += darkAt(bin, c.mapping.map(mx[j], yy));
        continue;
      }
      const double rx = h(0, 1) * yy + h(0, 2), ry = h(1, 1) * yy + h(1, 2),
                   rw = h(2, 1) * yy + h(2, 2);
      // Where each sample of the row falls (its pixel, or row -1 outside the image), then
      // the lookups: the first loop has no branch and reads no pixel, so it vectorises. The
      // arithmetic is map()'s, and the range test darkAt's.
      for (int j = 0; j < dim * n; ++j) {
        const double w = tw[j] + rw;
        const double iw = 1.0 / (std::abs(w) > 1e-12 ? w : HUGE_VAL);
        const float x = static_cast<float>((tx[j] + rx) * iw),
                    y = static_cast<float>((ty[j] + ry) * iw);
        const bool in = (x >= 0) & (y >= 0) & (x < cols) & (y < rows);  // NaN is outside
        // Converted only in range (an out-of-range float has no int), chosen without a branch.
        const float xs = in ? x : 0.f, ys = in ? y : 0.f;
        xi[j] = static_cast<int>(xs);
        yi[j] = in ? static_cast<int>(ys) : -1;
      }
      for (int col = 0, j = 0; col < dim; ++col)
        for (int b = 0; b < n; ++b, ++j)
          dark_in[col] += yi[j] >= 0 && data[static_cast<size_t>(yi[j]) * step + xi[j]] != 0;
    }
    for (int col = 0; col < dim; ++col) {
      const int dark = dark_in[col];
      const double share = static_cast<double>(dark) / (n * n);
      out.bits.set(col, row, share > 0.5);
      const float conf = static_cast<float>(std::abs(share - 0.5) * 2);
      out.confidence[static_cast<size_t>(row) * dim + col] = conf;
      sum_conf += conf;
    }
  }
  out.mean_confidence = sum_conf / (static_cast<double>(dim) * dim);
  return out;
}

namespace {

// grayModuleLevels into `v`. The revision acts on each axis alone, so the module coordinates are
// one list per axis; for a projective grid each column's terms of map() are computed once and
// each row's once, and every module then costs two additions and a division, with map()'s own
// operations in map()'s order (the same positions to the last bit).
void grayLevelsInto(const cv::Mat& gray, const CorrectionOutput& c, const RevisionOutput& r,
                    cv::Point2d shift, std::vector<float>& v) {
  const int dim = c.dim;
  v.resize(static_cast<size_t>(dim) * dim);
  thread_local std::vector<double> mx, tx, ty, tw;
  mx.resize(dim);
  for (int k = 0; k < dim; ++k) mx[k] = r.x.toMapped(k + 0.5 + shift.x);
  if (!c.mapping.isProjective()) {
    for (int row = 0; row < dim; ++row) {
      const double my = r.y.toMapped(row + 0.5 + shift.y);
      for (int col = 0; col < dim; ++col)
        v[static_cast<size_t>(row) * dim + col] = grayAt(gray, c.mapping.map(mx[col], my));
    }
    return;
  }
  const cv::Matx33d& h = c.mapping.matrix();
  tx.resize(dim);
  ty.resize(dim);
  tw.resize(dim);
  for (int k = 0; k < dim; ++k) {
    tx[k] = h(0, 0) * mx[k];
    ty[k] = h(1, 0) * mx[k];
    tw[k] = h(2, 0) * mx[k];
  }
  for (int row = 0; row < dim; ++row) {
    const double my = r.y.toMapped(row + 0.5 + shift.y);
    const double ax = h(0, 1) * my, ay = h(1, 1) * my, aw = h(2, 1) * my;
    float* out = v.data() + static_cast<size_t>(row) * dim;
    for (int col = 0; col < dim; ++col) {
      const double w = tw[col] + aw + h(2, 2);
      const double iw = std::abs(w) > 1e-12 ? 1.0 / w : 0.0;
      out[col] = grayAt(gray, {static_cast<float>((tx[col] + ax + h(0, 2)) * iw),
                               static_cast<float>((ty[col] + ay + h(1, 2)) * iw)});
    }
  }
}

}  // namespace

std::vector<float> grayModuleLevels(const cv::Mat& gray, const CorrectionOutput& c,
                                    const RevisionOutput& r, cv::Point2d shift) {
  std::vector<float> v;
  grayLevelsInto(gray, c, r, shift, v);
  return v;
}

SamplingOutput sampleGridGray(const cv::Mat& gray, const CorrectionOutput& c,
                              const RevisionOutput& r, double threshold_share, cv::Point2d shift) {
  return thresholdGrayLevels(grayModuleLevels(gray, c, r, shift), c.dim, threshold_share);
}

void finderLevels(const std::vector<float>& v, int dim, double& dark_level, double& light_level) {
  // Known modules of the three finders: ring at Chebyshev distance 3 and core <= 1 are dark, the
  // ring at distance 2 is light.
  double dark = 0, light = 0;
  int nd = 0, nl = 0;
  for (auto [ox, oy] : {std::pair{0, 0}, {dim - 7, 0}, {0, dim - 7}})
    for (int y = 0; y < 7; ++y)
      for (int x = 0; x < 7; ++x) {
        const float g = v[static_cast<size_t>(oy + y) * dim + ox + x];
        if (std::max(std::abs(x - 3), std::abs(y - 3)) == 2) {
          light += g;
          ++nl;
        } else {
          dark += g;
          ++nd;
        }
      }
  dark_level = dark / nd;
  light_level = light / nl;
}

SamplingOutput thresholdGrayLevels(const std::vector<float>& v, int dim, double threshold_share) {
  SamplingOutput out;
  out.bits = qr::BitMatrix(dim);
  out.confidence.assign(static_cast<size_t>(dim) * dim, 0.f);
  double md = 0, ml = 0;
  finderLevels(v, dim, md, ml);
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

bool refineGridByContrast(const cv::Mat& gray, CorrectionOutput& c) {
  const int dim = c.dim;
  if (gray.empty() || gray.type() != CV_8UC1 || dim < 21 || !c.mapping.isProjective()) return false;
  const bool affine = c.mapping.isAffine();
  const int n = affine ? 3 : 4;
  const float far = dim - 3.5f;
  const cv::Point2f mods[4] = {{3.5f, 3.5f}, {far, 3.5f}, {3.5f, far}, {far, far}};
  cv::Point2f anchor[4];
  for (int k = 0; k < 4; ++k) anchor[k] = c.mapping.map(mods[k].x, mods[k].y);
  auto mappingOf = [&](const cv::Point2f* a) {
    if (!affine) {
      const cv::Point2f dst[4] = {a[0], a[1], a[2], a[3]};
      return ModuleMapping::homography(cv::Matx33d(cv::getPerspectiveTransform(mods, dst)));
    }
    return ModuleMapping::throughFinderCentres(a[0], a[1], a[2], dim);
  };
  const double module_px = cv::norm(anchor[1] - anchor[0]) / (far - 3.5);
  CorrectionOutput trial_grid;
  trial_grid.dim = dim;
  const RevisionOutput none;
  std::vector<float> v;
  auto objective = [&](const cv::Point2f* a) {
    trial_grid.mapping = mappingOf(a);
    grayLevelsInto(gray, trial_grid, none, {}, v);
    double dark = 0, light = 0;
    finderLevels(v, dim, dark, light);
    const double thr = (dark + light) / 2;
    double s = 0;
    for (float g : v) s += std::abs(g - thr);
    return s / v.size();
  };
  double best = objective(anchor);
  const double start = best;
  for (double step_modules : {0.25, 0.125, 0.0625}) {
    const float step = static_cast<float>(step_modules * module_px);
    for (int sweep = 0; sweep < 4; ++sweep) {
      bool moved = false;
      for (int k = 0; k < n; ++k)
        for (const cv::Point2f d : {cv::Point2f(step, 0), cv::Point2f(-step, 0),
                                    cv::Point2f(0, step), cv::Point2f(0, -step)}) {
          cv::Point2f trial[4] = {anchor[0], anchor[1], anchor[2], anchor[3]};
          trial[k] += d;
          const double o = objective(trial);
          if (o > best) {
            best = o;
            anchor[k] = trial[k];
            moved = true;
          }
        }
      if (!moved) break;
    }
  }
  if (!(best > start)) return false;
  c.mapping = mappingOf(anchor);
  return true;
}

}  // namespace waymark::vision
