#include "vision/correction.h"

#include <algorithm>
#include <cmath>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "qr/version.h"
#include "vision/geometry.h"

namespace waymark::vision {

const ParamGroup<CorrectionParams>& correctionParamGroup() {
  using P = CorrectionParams;
  static const ParamGroup<P> g{
      "correction",
      "Geometric correction",
      {paramField(&P::method, {"method",
                               "Mapping",
                               "enum",
                               0,
                               1,
                               1,
                               "Paper's 8-parameter bilinear, or projective homography (default).",
                               {"bilinear", "homography"}}),
       paramField(&P::use_alignment, {"use_alignment", "Use alignment patterns", "bool", 0, 1, 1,
                                      "Refine the homography with alignment patterns (v >= 2)."}),
       paramField(&P::alignment_search_modules,
                  {"alignment_search_modules", "Alignment search", "modules", 0.5, 8, 0.5,
                   "Search radius around the predicted alignment centre. Typical 3."}),
       paramField(&P::rectified_module_px, {"rectified_module_px", "Rectified module", "px", 1, 20,
                                            1, "Module size of the rectified view. Typical 6."}),
       paramField(
           &P::fit_decoded_grid,
           {"fit_decoded_grid", "Fit decoded grid", "bool", 0, 1, 1,
            "Fit a decoded small code's grid to its module edges: finer corners for the pose."})}};
  return g;
}

ModuleMapping ModuleMapping::bilinear(const std::array<cv::Point2f, 4>& c, int dim) {
  // Solve X = aX' + bX'Y' + cY' + d (and Y likewise) at the four corners.
  const double d = dim;
  const double src[4][2] = {{0, 0}, {d, 0}, {d, d}, {0, d}};
  cv::Matx44d A;
  cv::Vec4d bx, by;
  for (int i = 0; i < 4; ++i) {
    const double xs = src[i][0], ys = src[i][1];
    A(i, 0) = xs;
    A(i, 1) = xs * ys;
    A(i, 2) = ys;
    A(i, 3) = 1;
    bx[i] = c[i].x;
    by[i] = c[i].y;
  }
  cv::Vec4d px, py;
  cv::solve(A, bx, px, cv::DECOMP_LU);
  cv::solve(A, by, py, cv::DECOMP_LU);
  ModuleMapping m;
  m.bilinear_ = true;
  m.b_ = {px[0], px[1], px[2], px[3], py[0], py[1], py[2], py[3]};
  return m;
}

ModuleMapping ModuleMapping::homography(const cv::Matx33d& h) {
  ModuleMapping m;
  m.h_ = h;
  return m;
}

ModuleMapping ModuleMapping::throughFinderCentres(cv::Point2f tl, cv::Point2f tr, cv::Point2f bl,
                                                  int dim) {
  const float span = dim - 7.0f;
  const cv::Point2f ex = (tr - tl) / span, ey = (bl - tl) / span, o = tl - 3.5f * (ex + ey);
  return homography(cv::Matx33d(ex.x, ey.x, o.x, ex.y, ey.y, o.y, 0, 0, 1));
}

ModuleMapping ModuleMapping::lattice(std::vector<double> coords, std::vector<cv::Point2f> nodes,
                                     const cv::Matx33d& h) {
  ModuleMapping m;
  m.h_ = h;
  m.coords_ = std::move(coords);
  m.nodes_ = std::move(nodes);
  return m;
}

cv::Point2f ModuleMapping::map(double mx, double my) const {
  if (!coords_.empty()) {
    const int n = static_cast<int>(coords_.size());
    auto cell = [&](double v) {
      const int i =
          static_cast<int>(std::upper_bound(coords_.begin(), coords_.end(), v) - coords_.begin()) -
          1;
      return std::clamp(i, 0, n - 2);
    };
    const int i = cell(mx), j = cell(my);
    const double u = (mx - coords_[i]) / (coords_[i + 1] - coords_[i]);
    const double v = (my - coords_[j]) / (coords_[j + 1] - coords_[j]);
    const cv::Point2f a = nodes_[j * n + i], b = nodes_[j * n + i + 1], c = nodes_[(j + 1) * n + i],
                      d = nodes_[(j + 1) * n + i + 1];
    const double x = (1 - v) * ((1 - u) * a.x + u * b.x) + v * ((1 - u) * c.x + u * d.x);
    const double y = (1 - v) * ((1 - u) * a.y + u * b.y) + v * ((1 - u) * c.y + u * d.y);
    return {static_cast<float>(x), static_cast<float>(y)};
  }
  if (bilinear_) {
    return {static_cast<float>(b_[0] * mx + b_[1] * mx * my + b_[2] * my + b_[3]),
            static_cast<float>(b_[4] * mx + b_[5] * mx * my + b_[6] * my + b_[7])};
  }
  const double w = h_(2, 0) * mx + h_(2, 1) * my + h_(2, 2);
  const double iw = std::abs(w) > 1e-12 ? 1.0 / w : 0.0;
  return {static_cast<float>((h_(0, 0) * mx + h_(0, 1) * my + h_(0, 2)) * iw),
          static_cast<float>((h_(1, 0) * mx + h_(1, 1) * my + h_(1, 2)) * iw)};
}

// Renders the rectified view of the code (for display) through out.mapping.

namespace {

// Least-squares homography (h33 = 1) from module coordinates to image points: the direct linear
// transform on Hartley-normalised points, solved through its 8×8 normal equations. Far cheaper
// than a general robust estimator for the 4–50 clean correspondences a symbol gives.
bool fitHomography(const std::vector<cv::Point2f>& mod, const std::vector<cv::Point2f>& img,
                   cv::Matx33d& h, double& rms) {
  const size_t n = mod.size();
  if (n < 4 || img.size() != n) return false;
  auto normaliser = [](const std::vector<cv::Point2f>& p) {
    double mx = 0, my = 0;
    for (const auto& q : p) {
      mx += q.x;
      my += q.y;
    }
    mx /= p.size();
    my /= p.size();
    double d = 0;
    for (const auto& q : p) d += std::hypot(q.x - mx, q.y - my);
    d /= p.size();
    const double s = d > 1e-12 ? std::sqrt(2.0) / d : 1.0;
    return cv::Matx33d(s, 0, -s * mx, 0, s, -s * my, 0, 0, 1);
  };
  const cv::Matx33d tm = normaliser(mod), ti = normaliser(img);
  cv::Matx<double, 8, 8> ata = cv::Matx<double, 8, 8>::zeros();
  cv::Matx<double, 8, 1> atb = cv::Matx<double, 8, 1>::zeros();
  for (size_t i = 0; i < n; ++i) {
    const double x = tm(0, 0) * mod[i].x + tm(0, 2), y = tm(1, 1) * mod[i].y + tm(1, 2);
    const double u = ti(0, 0) * img[i].x + ti(0, 2), v = ti(1, 1) * img[i].y + ti(1, 2);
    const double r1[8] = {x, y, 1, 0, 0, 0, -u * x, -u * y};
    const double r2[8] = {0, 0, 0, x, y, 1, -v * x, -v * y};
    for (int a = 0; a < 8; ++a) {
      atb(a) += r1[a] * u + r2[a] * v;
      for (int b = 0; b < 8; ++b) ata(a, b) += r1[a] * r1[b] + r2[a] * r2[b];
    }
  }
  cv::Matx<double, 8, 1> sol;
  if (!cv::solve(ata, atb, sol, cv::DECOMP_CHOLESKY)) return false;
  const cv::Matx33d hn(sol(0), sol(1), sol(2), sol(3), sol(4), sol(5), sol(6), sol(7), 1.0);
  h = ti.inv() * hn * tm;
  if (std::abs(h(2, 2)) < 1e-12) return false;
  h *= 1.0 / h(2, 2);
  const ModuleMapping m = ModuleMapping::homography(h);
  double s = 0;
  for (size_t i = 0; i < n; ++i) {
    const cv::Point2f q = m.map(mod[i].x, mod[i].y) - img[i];
    s += q.dot(q);
  }
  rms = std::sqrt(s / n);
  return std::isfinite(rms);
}

// Searches for an alignment pattern (dark centre, light ring, dark ring: 5×5 modules) around
// module centre (mx, my) as predicted by `m`. Scores every candidate offset by how many of the
// 25 module centres match; returns the centroid of the best-scoring offsets.
bool findAlignment(const cv::Mat& bin, const ModuleMapping& m, double mx, double my, double radius,
                   cv::Point2f& found) {
  // Locally the mapping is affine: one module right is ex, one down is ey (image px).
  const cv::Point2f c0 = m.map(mx, my);
  const cv::Point2f ex = m.map(mx + 1, my) - c0, ey = m.map(mx, my + 1) - c0;
  // Every offset of a search is a multiple of its step and every module of the pattern a whole
  // module from its centre, so the samples of all offsets fall on one lattice of that step: each
  // lattice point is looked up once, and an offset's score is 25 reads of the table.
  std::vector<uint8_t> dark;
  std::vector<cv::Point2f> cols_term, rows_term;
  // Offsets a = a_lo + i·step, b = b_lo + j·step for i, j < n.
  auto search = [&](double a_lo, double b_lo, int n, double step, auto&& visit) {
    const int per_module = static_cast<int>(std::lround(1 / step));
    const int side = n + 4 * per_module;  // lattice points per axis
    const double u0 = a_lo - 2, v0 = b_lo - 2;
    dark.resize(static_cast<size_t>(side) * side);
    // The terms of c0 + ex·u + ey·v per column and per row (the same float operations in the
    // same order as one expression per point); when the lattice's four corners are inside the
    // image every point is, and the pixels are read without bounds tests.
    cols_term.resize(side);
    rows_term.resize(side);
    for (int i = 0; i < side; ++i) cols_term[i] = ex * static_cast<float>(u0 + i * step);
    for (int j = 0; j < side; ++j) rows_term[j] = ey * static_cast<float>(v0 + j * step);
    auto at = [&](int i, int j) { return c0 + cols_term[i] + rows_term[j]; };
    auto inside = [&](cv::Point2f q) {  // with half a pixel to spare for the rounding between
      return q.x >= 0.5f && q.y >= 0.5f && q.x < bin.cols - 0.5f && q.y < bin.rows - 0.5f;
    };
    const bool all_inside = inside(at(0, 0)) && inside(at(side - 1, 0)) &&
                            inside(at(0, side - 1)) && inside(at(side - 1, side - 1));
    for (int j = 0; j < side; ++j) {
      uint8_t* out = &dark[static_cast<size_t>(j) * side];
      if (all_inside) {
        const cv::Point2f r = rows_term[j];
        for (int i = 0; i < side; ++i) {
          const cv::Point2f q = c0 + cols_term[i] + r;
          out[i] = bin.ptr<uint8_t>(static_cast<int>(q.y))[static_cast<int>(q.x)] != 0;
        }
      } else {
        for (int i = 0; i < side; ++i) out[i] = darkAt(bin, at(i, j));
      }
    }
    for (int ia = 0; ia < n; ++ia)
      for (int ib = 0; ib < n; ++ib) {
        int s = 0;
        for (int dy = -2; dy <= 2; ++dy) {
          const uint8_t* row = &dark[static_cast<size_t>(ib + (dy + 2) * per_module) * side + ia];
          for (int dx = -2; dx <= 2; ++dx) {
            const bool want_dark = std::max(std::abs(dx), std::abs(dy)) != 1;
            s += (row[(dx + 2) * per_module] != 0) == want_dark;
          }
        }
        visit(a_lo + ia * step, b_lo + ib * step, s);
      }
  };
  // Coarse search at half a module, then a fine one around the best; the answer is the centroid
  // of the best-scoring fine offsets.
  int best = -1;
  double ba = 0, bb = 0;
  const int n_coarse = std::max(1, static_cast<int>(std::floor(4 * radius + 1e-9)) + 1);
  search(-radius, -radius, n_coarse, 0.5, [&](double a, double b, int s) {
    if (s > best) {
      best = s;
      ba = a;
      bb = b;
    }
  });
  if (best < 18) return false;
  best = -1;
  double sa = 0, sb = 0;
  int nbest = 0;
  search(ba - 0.5, bb - 0.5, 9, 0.125, [&](double a, double b, int s) {
    if (s > best) {
      best = s;
      sa = a;
      sb = b;
      nbest = 1;
    } else if (s == best) {
      sa += a;
      sb += b;
      ++nbest;
    }
  });
  if (best < 22) return false;
  // The plateau of best offsets is half open (a sample on a module boundary falls in the next
  // module), so its centroid sits half a step low.
  found = m.map(mx + sa / nbest + 0.0625, my + sb / nbest + 0.0625);
  return true;
}

// The least-squares affine map through module points → image points (three at least, not in a
// line); false when they do not fix one.
bool fitAffine(const std::vector<cv::Point2f>& mod, const std::vector<cv::Point2f>& img,
               ModuleMapping& out) {
  if (mod.size() < 3) return false;
  cv::Matx33d ata = cv::Matx33d::zeros();
  cv::Vec3d bx(0, 0, 0), by(0, 0, 0);
  for (size_t k = 0; k < mod.size(); ++k) {
    const cv::Vec3d r(mod[k].x, mod[k].y, 1);
    ata += r * r.t();
    bx += r * img[k].x;
    by += r * img[k].y;
  }
  if (std::abs(cv::determinant(ata)) < 1e-6) return false;
  cv::Vec3d ax, ay;
  if (!cv::solve(ata, bx, ax, cv::DECOMP_LU) || !cv::solve(ata, by, ay, cv::DECOMP_LU))
    return false;
  out = ModuleMapping::homography(cv::Matx33d(ax[0], ax[1], ax[2], ay[0], ay[1], ay[2], 0, 0, 1));
  return true;
}

// A symbol of version 7 and up, curved or on a page that bends, strays from any one homography
// by modules at its far side. Its alignment patterns (a lattice of them, every 16–28 modules)
// are found one at a time, outwards from the top-left finder, each where its neighbours found
// so far put it (the affine map through them), within a module and a half; a node left unfound
// is where its neighbours put it. When most are found, the lattice's mapping
// (ModuleMapping::lattice: each cell sampled by its own four corners) is the other reading of
// the symbol, and the first when the patterns stray from the homography by more than
// kLatticeStrayModules (RMS); the homography is the other then.
constexpr double kLatticeStrayModules = 0.25;

bool fitLattice(const cv::Mat& bin, int version, const ModuleMapping& h, bool first_if_stray,
                CorrectionOutput& out) {
  const std::vector<int> c = qr::alignmentCentres(version);
  const int n = static_cast<int>(c.size());
  if (n < 3) return false;
  std::vector<double> coords(n);
  for (int i = 0; i < n; ++i) coords[i] = c[i] + 0.5;
  std::vector<cv::Point2f> nodes(static_cast<size_t>(n) * n);
  std::vector<bool> placed(nodes.size(), false);
  auto finderNode = [&](int i, int j) {
    return (i == 0 && j == 0) || (i == n - 1 && j == 0) || (i == 0 && j == n - 1);
  };
  std::vector<std::pair<int, int>> order;  // (i, j): column, row
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      if (!finderNode(i, j)) {
        order.push_back({i, j});
        continue;
      }
      nodes[j * n + i] = h.map(coords[i], coords[j]);  // the homography is held by the finders
      placed[j * n + i] = true;
    }
  std::stable_sort(order.begin(), order.end(),
                   [](auto a, auto b) { return a.first + a.second < b.first + b.second; });
  int found = 0, missed = 0;
  double stray2 = 0;  // squared distances of the patterns found from the homography, modules²
  std::vector<cv::Point2f> mod, img;
  for (const auto& [i, j] : order) {
    mod.clear();
    img.clear();
    for (int dj = -2; dj <= 2; ++dj)
      for (int di = -2; di <= 2; ++di) {
        const int a = i + di, b = j + dj;
        if (a < 0 || b < 0 || a >= n || b >= n || !placed[b * n + a]) continue;
        mod.push_back({static_cast<float>(coords[a]), static_cast<float>(coords[b])});
        img.push_back(nodes[b * n + a]);
      }
    ModuleMapping local;
    if (!fitAffine(mod, img, local)) local = h;
    cv::Point2f f;
    if (findAlignment(bin, local, coords[i], coords[j], 1.5, f)) {
      ++found;
      out.alignment_found.push_back(f);
      const cv::Point2f at = h.map(coords[i], coords[j]);
      const double module = cv::norm(h.map(coords[i] + 1, coords[j]) - at);
      stray2 += module > 0 ? (f - at).dot(f - at) / (module * module) : 0;
    } else {
      f = local.map(coords[i], coords[j]);
      // More than half missed: the lattice will not be taken, the rest need not be searched.
      if (2 * (++missed) >= static_cast<int>(order.size())) return false;
    }
    nodes[j * n + i] = f;
    placed[j * n + i] = true;
  }
  // A flat symbol's patterns lie on the homography fitted to them all, within their own
  // measuring error (a tenth of a module or two): it then stays, as the better estimate.
  if (2 * found <= static_cast<int>(order.size())) return false;
  out.alternative_mapping = ModuleMapping::lattice(std::move(coords), std::move(nodes), h.matrix());
  // Found from the homography (`first_if_stray`) and straying from it: the lattice reads first.
  if (first_if_stray && std::sqrt(stray2 / found) > kLatticeStrayModules)
    std::swap(out.mapping, *out.alternative_mapping);
  return true;
}

}  // namespace

CorrectionOutput correctGeometry(const cv::Mat& bin, const cv::Mat& gray, const CodePosture& cp,
                                 const EdgesOutput& e, int dim, const CorrectionParams& p,
                                 bool want_rectified) {
  CorrectionOutput out;
  out.dim = dim;
  const float d = static_cast<float>(dim);
  if (p.method == CorrectionMethod::kBilinear) {
    out.mapping = ModuleMapping::bilinear(e.corners, dim);
  } else {
    std::vector<cv::Point2f> mod = {{0, 0},       {d, 0},           {d, d},          {0, d},
                                    {3.5f, 3.5f}, {d - 3.5f, 3.5f}, {3.5f, d - 3.5f}};
    std::vector<cv::Point2f> img = {e.corners[0], e.corners[1], e.corners[2], e.corners[3],
                                    cp.tl_c,      cp.tr_c,      cp.bl_c};
    cv::Matx33d h;
    if (!fitHomography(mod, img, h, out.fit_rms_px)) {
      out.status = {StatusCode::kNotFound, "homography fit failed", "correction"};
      return out;
    }
    out.mapping = ModuleMapping::homography(h);
    const int version = qr::versionForDimension(dim);
    if (p.use_alignment && version >= 2) {
      // The bottom-right alignment pattern first: it fixes what the bottom-right corner (the one
      // without a finder) got wrong. Then the rest, nearest first, each refit narrowing the search.
      const std::vector<int> c = qr::alignmentCentres(version);
      const int n = static_cast<int>(c.size());
      std::vector<std::pair<int, int>> order;
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          if ((i == 0 && j == 0) || (i == 0 && j == n - 1) || (i == n - 1 && j == 0)) continue;
          order.push_back({c[j], c[i]});
        }
      std::sort(order.begin(), order.end(),
                [&](auto a, auto b) { return (a.first + a.second) > (b.first + b.second); });
      bool dropped_corner = false;
      double radius = p.alignment_search_modules;
      for (size_t k = 0; k < order.size(); ++k) {
        const double ax = order[k].first + 0.5, ay = order[k].second + 0.5;
        out.alignment_predicted.push_back(out.mapping.map(ax, ay));
        cv::Point2f f;
        if (!findAlignment(bin, out.mapping, ax, ay, radius, f)) continue;
        out.alignment_found.push_back(f);
        mod.push_back({static_cast<float>(ax), static_cast<float>(ay)});
        img.push_back(f);
        if (!dropped_corner) {  // the found pattern replaces the extrapolated corner
          mod.erase(mod.begin() + 2);
          img.erase(img.begin() + 2);
          dropped_corner = true;
        }
        cv::Matx33d h2;
        double rms = 0;
        if (fitHomography(mod, img, h2, rms)) {
          out.mapping = ModuleMapping::homography(h2);
          out.fit_rms_px = rms;
        }
        radius = std::min(radius, 1.5);
      }
      // The lattice from the homography, or, when that is too far off to find it (the straight
      // edges of a curved symbol give poor corners), from the finder centres alone.
      if (version >= 7 && !fitLattice(bin, version, ModuleMapping(out.mapping), true, out))
        fitLattice(bin, version,
                   ModuleMapping::throughFinderCentres(cp.tl_c, cp.tr_c, cp.bl_c, dim), false, out);
    }
  }
  if (want_rectified) renderRectified(gray, p, out);
  out.status = Status::ok();
  return out;
}

void renderRectified(const cv::Mat& gray, const CorrectionParams& p, CorrectionOutput& out) {
  const int dim = out.dim;
  {
    const int px = std::max(1, std::min(p.rectified_module_px, 600 / std::max(1, dim)));
    const int side = (dim + 2) * px;  // one module of margin each side
    cv::Mat mapx(side, side, CV_32F), mapy(side, side, CV_32F);
    for (int y = 0; y < side; ++y)
      for (int x = 0; x < side; ++x) {
        const cv::Point2f q = out.mapping.map((x + 0.5) / px - 1.0, (y + 0.5) / px - 1.0);
        mapx.at<float>(y, x) = q.x - 0.5f;
        mapy.at<float>(y, x) = q.y - 0.5f;
      }
    cv::remap(gray, out.rectified, mapx, mapy, cv::INTER_LINEAR, cv::BORDER_CONSTANT,
              cv::Scalar(255));
  }
}

CorrectionOutput affineFromFinders(const CodePosture& cp, int dim, const cv::Mat& gray,
                                   const CorrectionParams& p, bool want_rectified) {
  CorrectionOutput out;
  out.dim = dim;
  out.mapping = ModuleMapping::throughFinderCentres(cp.tl_c, cp.tr_c, cp.bl_c, dim);
  out.from_finders_only = true;
  if (want_rectified) renderRectified(gray, p, out);
  out.status = Status::ok();
  return out;
}

}  // namespace waymark::vision
