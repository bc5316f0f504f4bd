// Refitting an affine module grid to the module edges of the symbol as read
// (refineAffineFromEdges, declared in correction.h): every dark/light boundary located to
// sub-pixel precision across the edge, and the six affine parameters fitted to those point-to-line
// constraints by reweighted least squares.
#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/core.hpp>

#include "vision/correction.h"
#include "vision/geometry.h"

namespace waymark::vision {

namespace {

// An edge between two modules of different colour, where the image shows it.
struct EdgeConstraint {
  cv::Point2d m;  // module coordinate on the edge
  cv::Point2d n;  // unit normal of the edge in the image
  double d;       // n · observed point
};

// Locates one edge across the current grid: the steepest step of the expected sign,
// refined by a parabola through its neighbours; appended to `cs` when found inside the window.
void locateEdge(const cv::Mat& gray, const ModuleMapping& current, cv::Point2d m,
                cv::Point2d step_m, bool dark_first, std::vector<EdgeConstraint>& cs) {
  constexpr int kSamples = 13;  // across ±0.6 module
  constexpr double kHalf = 0.6;
  const cv::Point2f p0 = current.map(m.x, m.y);
  const cv::Point2f pa = current.map(m.x - step_m.x * 0.5, m.y - step_m.y * 0.5);
  const cv::Point2f pb = current.map(m.x + step_m.x * 0.5, m.y + step_m.y * 0.5);
  const cv::Point2f u = pb - pa;  // one module across, image px
  const double len = std::hypot(u.x, u.y);
  if (len < 1.0) return;
  float prof[kSamples];
  for (int i = 0; i < kSamples; ++i) {
    const double t = -kHalf + 2 * kHalf * i / (kSamples - 1);
    prof[i] = grayAt(gray, p0 + u * static_cast<float>(t));
  }
  const double sign = dark_first ? 1 : -1;  // dark → light rises
  int best = -1;
  double best_g = 0;
  for (int i = 1; i + 1 < kSamples; ++i) {
    const double g = (prof[i + 1] - prof[i - 1]) * sign;
    if (g > best_g) {
      best_g = g;
      best = i;
    }
  }
  if (best < 2 || best > kSamples - 3) return;  // at the window's end: not this edge
  const double gm = (prof[best] - prof[best - 2]) * sign, gp = (prof[best + 2] - prof[best]) * sign;
  const double den = gm - 2 * best_g + gp;
  const double off = std::abs(den) > 1e-9 ? std::clamp(0.5 * (gm - gp) / den, -0.5, 0.5) : 0.0;
  const double t = -kHalf + 2 * kHalf * (best + off) / (kSamples - 1);
  const cv::Point2d q(p0.x + u.x * t, p0.y + u.y * t), n(u.x / len, u.y / len);
  cs.push_back({m, n, n.x * q.x + n.y * q.y});
}

// n · (A m̃) = d, A = [a b c; d e f]: linear in the six parameters. Reweighted: constraints
// over a third of a module from the fit (a misread module's edge) drop out. False when the
// system is singular, too few edges stay, or they do not agree tightly.
bool fitAffineToEdges(const std::vector<EdgeConstraint>& cs, double module_px,
                      cv::Matx<double, 6, 1>& sol) {
  std::vector<char> in(cs.size(), 1);
  int inliers = 0;
  double ss = 0;
  for (int iter = 0; iter < 4; ++iter) {
    cv::Matx<double, 6, 6> ata = cv::Matx<double, 6, 6>::zeros();
    cv::Matx<double, 6, 1> atb = cv::Matx<double, 6, 1>::zeros();
    for (size_t i = 0; i < cs.size(); ++i) {
      if (!in[i]) continue;
      const auto& k = cs[i];
      const double row[6] = {k.n.x * k.m.x, k.n.x * k.m.y, k.n.x,
                             k.n.y * k.m.x, k.n.y * k.m.y, k.n.y};
      for (int r = 0; r < 6; ++r) {
        atb(r) += row[r] * k.d;
        for (int q = 0; q < 6; ++q) ata(r, q) += row[r] * row[q];
      }
    }
    if (!cv::solve(ata, atb, sol, cv::DECOMP_CHOLESKY)) return false;
    inliers = 0;
    ss = 0;
    for (size_t i = 0; i < cs.size(); ++i) {
      const auto& k = cs[i];
      const double px = sol(0) * k.m.x + sol(1) * k.m.y + sol(2),
                   py = sol(3) * k.m.x + sol(4) * k.m.y + sol(5);
      const double r = k.n.x * px + k.n.y * py - k.d;
      in[i] = std::abs(r) < module_px / 3;
      if (in[i]) {
        ++inliers;
        ss += r * r;
      }
    }
    if (inliers < 40) return false;
  }
  // Most edges must agree, tightly: a grid fitted to the wrong edges agrees with few.
  return !(inliers < 0.7 * cs.size() || std::sqrt(ss / inliers) > 0.2 * module_px);
}

// Whether the modules read through `fit` are the symbol that was decoded: a grid slipped by a
// module can still sit on edges, but not on the same modules.
bool readsTheSameModules(const cv::Mat& gray, const qr::BitMatrix& bits, int dim,
                         const ModuleMapping& fit) {
  double sum_dark = 0, sum_light = 0;
  int n_dark = 0, n_light = 0;
  std::vector<float> g(static_cast<size_t>(dim) * dim);
  for (int y = 0; y < dim; ++y)
    for (int x = 0; x < dim; ++x) {
      const float v = grayAt(gray, fit.map(x + 0.5, y + 0.5));
      g[static_cast<size_t>(y) * dim + x] = v;
      (bits.get(x, y) ? sum_dark : sum_light) += v;
      ++(bits.get(x, y) ? n_dark : n_light);
    }
  if (n_dark == 0 || n_light == 0) return false;
  const double lo = sum_dark / n_dark, hi = sum_light / n_light, thr = (lo + hi) / 2;
  int agree = 0;
  for (int y = 0; y < dim; ++y)
    for (int x = 0; x < dim; ++x)
      agree += (g[static_cast<size_t>(y) * dim + x] < thr) == bits.get(x, y);
  return !(hi - lo < 20 || agree < 0.85 * dim * dim);  // a slipped grid agrees ~50 %
}

}  // namespace

bool refineAffineFromEdges(const cv::Mat& gray, const qr::BitMatrix& bits, CorrectionOutput& c) {
  const int dim = c.dim;
  if (gray.empty() || gray.type() != CV_8UC1 || bits.dim() != dim || dim < 21 ||
      !c.mapping.isAffine())
    return false;
  const cv::Matx33d h0 = c.mapping.matrix();
  const double module_px = std::hypot(h0(0, 0), h0(1, 0));
  // Module value with the quiet zone (light) around the symbol.
  auto dark = [&](int x, int y) {
    return x >= 0 && y >= 0 && x < dim && y < dim && bits.get(x, y);
  };
  ModuleMapping current = c.mapping;
  std::vector<EdgeConstraint> cs;
  cv::Matx<double, 6, 1> sol;
  // Edges are found around the current grid and the grid refitted to them. (Seeking the edges
  // again around the refit widens the capture range, but on the localization benchmark it made
  // the worst frame worse: one round.)
  constexpr int kRounds = 1;
  for (int round = 0; round < kRounds; ++round) {
    cs.clear();
    for (int y = 0; y < dim; ++y)
      for (int x = -1; x < dim; ++x)
        if (dark(x, y) != dark(x + 1, y))
          locateEdge(gray, current, {x + 1.0, y + 0.5}, {1, 0}, dark(x, y), cs);
    for (int x = 0; x < dim; ++x)
      for (int y = -1; y < dim; ++y)
        if (dark(x, y) != dark(x, y + 1))
          locateEdge(gray, current, {x + 0.5, y + 1.0}, {0, 1}, dark(x, y), cs);
    if (cs.size() < 40) return false;
    if (!fitAffineToEdges(cs, module_px, sol)) return false;
    const ModuleMapping fit = ModuleMapping::homography(
        cv::Matx33d(sol(0), sol(1), sol(2), sol(3), sol(4), sol(5), 0, 0, 1));
    if (!readsTheSameModules(gray, bits, dim, fit)) return false;
    current = fit;
  }
  // The refined grid must stay within a module of the first one at every corner (it may correct
  // a scale error that the three finder centres extrapolate to the far corner).
  for (auto [mx, my] :
       {std::pair{0.0, 0.0}, {double(dim), 0.0}, {0.0, double(dim)}, {double(dim), double(dim)}}) {
    const cv::Point2f a = c.mapping.map(mx, my), b = current.map(mx, my);
    if (std::hypot(a.x - b.x, a.y - b.y) > module_px) return false;
  }
  c.mapping = current;
  c.from_finders_only = false;
  c.refined_from_edges = true;
  return true;
}

}  // namespace waymark::vision
