#include "vision/edges.h"

#include <algorithm>
#include <cmath>

namespace waymark::vision {

const ParamGroup<EdgeParams>& edgeParamGroup() {
  using P = EdgeParams;
  static const ParamGroup<P> g{
      "edges",
      "Edges and corners",
      {paramField(&P::lines_per_finder, {"lines_per_finder", "Lines per finder", "", 1, 15, 1,
                                         "Scan lines across each finder's outer side. Typical 7."}),
       paramField(&P::scan_margin_modules, {"scan_margin_modules", "Scan margin", "modules", 0.5, 4,
                                            0.25, "Scans start this far outside. Typical 1.5."}),
       paramField(&P::march_step_modules, {"march_step_modules", "March step", "modules", 0.1, 2,
                                           0.1, "Spacing along right/bottom edges. Typical 0.5."}),
       paramField(&P::lost_finder_fraction,
                  {"lost_finder_fraction", "Lost after", "finder widths", 0.1, 2, 0.1,
                   "Edge lost after no dark for this much of a finder width. Typical 0.5."}),
       paramField(&P::inlier_modules, {"inlier_modules", "Inlier band", "modules", 0.2, 2, 0.1,
                                       "Points deeper than this are off the edge. Typical 0.6."})}};
  return g;
}

namespace {

// Walks from `from` along `dir` for at most `len` px; returns the first dark position (the edge,
// half a step back), or false.
bool firstDark(const cv::Mat& bin, cv::Point2f from, cv::Point2f dir, float len, cv::Point2f& hit) {
  const float step = 0.5f;
  cv::Point2f p = from;
  for (float t = 0; t <= len; t += step, p += dir * step) {
    if (darkAt(bin, p)) {
      hit = p - dir * (step * 0.5f);
      return true;
    }
  }
  return false;
}

// Outer extent of a finder from its centre along dir: skips dark, light, dark; returns the
// distance to the last dark→light transition (≈ 3.5 modules), or 0.
float finderHalfWidth(const cv::Mat& bin, cv::Point2f c, cv::Point2f dir, float max_len) {
  const float step = 0.5f;
  int transitions = 0;
  bool prev = true;
  for (float t = step; t <= max_len; t += step) {
    const bool d = darkAt(bin, c + dir * t);
    if (d != prev) {
      ++transitions;
      prev = d;
      if (transitions == 3) return t - step * 0.5f;
    }
  }
  return 0;
}

// Refits `fit` from its points, keeping those within `band` px of the outer envelope. `outward`
// is the unit normal pointing away from the code.
void robustFit(EdgeFit& fit, cv::Point2f outward, float band) {
  fit.inlier.assign(fit.points.size(), true);
  thread_local std::vector<cv::Point2f> in;  // the march refits every few points: no allocations
  for (int iter = 0; iter < 4; ++iter) {
    in.clear();
    for (size_t i = 0; i < fit.points.size(); ++i)
      if (fit.inlier[i]) in.push_back(fit.points[i]);
    if (!fitLine(in, fit.line, &fit.rms_px)) return;
    // Orient the normal: signedDistance > 0 means outward.
    const cv::Point2f n(-fit.line.dir.y, fit.line.dir.x);
    if (n.dot(outward) < 0) fit.line.dir = -fit.line.dir;
    bool changed = false;
    for (size_t i = 0; i < fit.points.size(); ++i) {
      const bool keep = std::abs(fit.line.signedDistance(fit.points[i])) <= band;
      changed = changed || keep != fit.inlier[i];
      fit.inlier[i] = keep;
    }
    if (!changed && iter > 0) break;
  }
}

// Module size across the finders along u and v, and the symbol size they give.
void measureModules(const cv::Mat& bin, const CodePosture& cp, cv::Point2f u, cv::Point2f v,
                    EdgesOutput& out) {
  const float m0 = cp.module_px;
  const float max_len = 6.0f * m0 + 4;
  double wu = 0, wv = 0;
  int nu = 0, nv = 0;
  for (cv::Point2f c : {cp.tl_c, cp.tr_c, cp.bl_c}) {
    const float a = finderHalfWidth(bin, c, u, max_len), b = finderHalfWidth(bin, c, -u, max_len);
    if (a > 0 && b > 0) {
      wu += a + b;
      ++nu;
    }
    const float e = finderHalfWidth(bin, c, v, max_len), f = finderHalfWidth(bin, c, -v, max_len);
    if (e > 0 && f > 0) {
      wv += e + f;
      ++nv;
    }
  }
  out.module_u_px = nu ? wu / nu / 7.0 : m0;
  out.module_v_px = nv ? wv / nv / 7.0 : m0;
  const double du = std::hypot((cp.tr_c - cp.tl_c).x, (cp.tr_c - cp.tl_c).y);
  const double dv = std::hypot((cp.bl_c - cp.tl_c).x, (cp.bl_c - cp.tl_c).y);
  out.estimated_dim = snapDimension((du / out.module_u_px + dv / out.module_v_px) / 2 + 7);
  if (out.estimated_dim == 0) out.estimated_dim = cp.estimated_dim;
}

// Blank-to-dark scans across a finder's outer side. `along` runs along the edge, `inward` points
// into the code; the finder's edge lies 3.5 modules from its centre.
void finderSide(const cv::Mat& bin, const EdgeParams& p, cv::Point2f c, cv::Point2f along,
                float m_along, cv::Point2f inward, float m_in, EdgeFit& fit) {
  const int n = std::max(1, p.lines_per_finder);
  for (int i = 0; i < n; ++i) {
    const float s = n == 1 ? 0 : (-3.0f + 6.0f * i / (n - 1)) * m_along;
    const cv::Point2f start = c + along * s - inward * ((3.5f + p.scan_margin_modules) * m_in);
    cv::Point2f hit;
    if (firstDark(bin, start, inward, (p.scan_margin_modules + 2.0f) * m_in, hit))
      fit.points.push_back(hit);
  }
}

// Follows an edge from a finder (the right edge down from the top-right finder, the bottom edge
// right from the bottom-left one), scanning from the blank side inward, until the edge is lost.
void march(const cv::Mat& bin, const EdgeParams& p, int estimated_dim, cv::Point2f c,
           cv::Point2f along, float m_along, cv::Point2f outward, float m_out, EdgeFit& fit) {
  if (fit.points.size() < 2) return;
  const float step = static_cast<float>(p.march_step_modules) * m_along;
  const float lost = static_cast<float>(p.lost_finder_fraction) * 7.0f * m_along;
  const float band = static_cast<float>(p.inlier_modules) * m_out;
  const float max_t = (estimated_dim - 3.5f + 3.0f) * m_along;
  float gap = 0;
  int since_fit = 0;
  for (float t = 3.5f * m_along + step; t < max_t; t += step) {
    // Point on the current edge estimate level with c + along·t.
    const cv::Point2f q = c + along * t;
    const float off = fit.line.signedDistance(q);
    const cv::Point2f base = q - outward * off;
    const cv::Point2f start = base + outward * (p.scan_margin_modules * m_out);
    cv::Point2f hit;
    if (!firstDark(bin, start, -outward, (p.scan_margin_modules + 2.5f) * m_out, hit)) {
      gap += step;
      if (gap > lost) break;
      continue;
    }
    gap = 0;
    const float depth = fit.line.signedDistance(hit);  // > 0 outward
    if (depth < -band || depth > band) continue;       // a light edge module, or clutter
    fit.points.push_back(hit);
    if (++since_fit >= 4) {
      robustFit(fit, outward, band);
      since_fit = 0;
    }
  }
  robustFit(fit, outward, band);
}

// The corners from the four fitted edges: ok, or why there is no plausible quadrilateral.
Status findCorners(EdgesOutput& out, float mu, float mv) {
  const EdgeFit* fits[4] = {&out.top, &out.right, &out.bottom, &out.left};
  for (const EdgeFit* f : fits)
    if (f->points.size() < 2)
      return {StatusCode::kNotFound, "an outer edge of the code was not found", "edges"};
  // Corners: TL = top∩left, TR = top∩right, BR = right∩bottom, BL = bottom∩left.
  if (!intersect(out.top.line, out.left.line, out.corners[0]) ||
      !intersect(out.top.line, out.right.line, out.corners[1]) ||
      !intersect(out.right.line, out.bottom.line, out.corners[2]) ||
      !intersect(out.bottom.line, out.left.line, out.corners[3]))
    return {StatusCode::kNotFound, "edge lines do not intersect", "edges"};
  // The quadrilateral must be convex and about the size the finders promise.
  double area2 = 0;
  for (int i = 0; i < 4; ++i) {
    const cv::Point2f a = out.corners[i], b = out.corners[(i + 1) % 4];
    area2 += a.x * b.y - a.y * b.x;
  }
  const double expect = out.estimated_dim * out.estimated_dim * mu * mv;
  if (area2 / 2 < 0.3 * expect || area2 / 2 > 3.0 * expect)
    return {StatusCode::kNotFound, "corner quadrilateral implausible", "edges"};
  return Status::ok();
}

}  // namespace

EdgesOutput findEdges(const cv::Mat& bin, const CodePosture& cp, const EdgeParams& p) {
  EdgesOutput out;
  const cv::Point2f u = unit(cp.tr_c - cp.tl_c), v = unit(cp.bl_c - cp.tl_c);
  measureModules(bin, cp, u, v, out);
  const float mu = static_cast<float>(out.module_u_px), mv = static_cast<float>(out.module_v_px);
  finderSide(bin, p, cp.tl_c, u, mu, v, mv, out.top);
  finderSide(bin, p, cp.tr_c, u, mu, v, mv, out.top);
  finderSide(bin, p, cp.tl_c, v, mv, u, mu, out.left);
  finderSide(bin, p, cp.bl_c, v, mv, u, mu, out.left);
  finderSide(bin, p, cp.tr_c, v, mv, -u, mu, out.right);
  finderSide(bin, p, cp.bl_c, u, mu, -v, mv, out.bottom);
  robustFit(out.top, -v, p.inlier_modules * mv);
  robustFit(out.left, -u, p.inlier_modules * mu);
  robustFit(out.right, u, p.inlier_modules * mu);
  robustFit(out.bottom, v, p.inlier_modules * mv);
  march(bin, p, out.estimated_dim, cp.tr_c, v, mv, u, mu, out.right);
  march(bin, p, out.estimated_dim, cp.bl_c, u, mu, v, mv, out.bottom);
  out.status = findCorners(out, mu, mv);
  return out;
}

}  // namespace waymark::vision
