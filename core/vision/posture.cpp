#include "vision/posture.h"

#include <algorithm>
#include <cmath>

namespace waymark::vision {

const ParamGroup<PostureParams>& postureParamGroup() {
  using P = PostureParams;
  static const ParamGroup<P> g{
      "posture",
      "Posture",
      {paramField(&P::max_angle_deviation_deg,
                  {"max_angle_deviation_deg", "Max angle deviation", "deg", 5, 60, 1,
                   "Largest angle must be 90 deg +/- this. Typical 35."}),
       paramField(&P::max_leg_ratio, {"max_leg_ratio", "Max leg ratio", "", 1.05, 3, 0.05,
                                      "Top-left legs may differ by this factor. Typical 1.7."}),
       paramField(&P::max_module_ratio, {"max_module_ratio", "Max module ratio", "", 1.05, 3, 0.05,
                                         "Finder module sizes may differ by this. Typical 1.8."}),
       paramField(&P::max_candidates, {"max_candidates", "Candidates", "", 3, 60, 1,
                                       "Candidates grouped into triples. Typical 24."}),
       paramField(&P::max_codes, {"max_codes", "Max codes", "", 1, 32, 1,
                                  "Codes kept per image. Typical 8."})}};
  return g;
}

int snapDimension(double modules) {
  const int v = static_cast<int>(std::lround((modules - 17) / 4));
  if (v < 1) return modules > 14 ? 21 : 0;
  if (v > 40) return modules < 190 ? 177 : 0;
  return 17 + 4 * v;
}

namespace {

double angleAt(cv::Point2f a, cv::Point2f b, cv::Point2f c) {  // angle at a in triangle abc
  const cv::Point2f u = b - a, v = c - a;
  const double nu = std::hypot(u.x, u.y), nv = std::hypot(v.x, v.y);
  if (nu == 0 || nv == 0) return 0;
  const double cs = std::clamp((u.x * v.x + u.y * v.y) / (nu * nv), -1.0, 1.0);
  return std::acos(cs) * 180.0 / M_PI;
}

}  // namespace

PostureOutput findPostures(const std::vector<FinderCandidate>& cand, const PostureParams& p) {
  PostureOutput out;
  const int n = std::min(static_cast<int>(cand.size()), p.max_candidates);
  std::vector<CodePosture> all;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      for (int k = j + 1; k < n; ++k) {
        const int idx[3] = {i, j, k};
        float mn = 1e9f, mx = 0;
        for (int q : idx) {
          mn = std::min(mn, cand[q].module_px);
          mx = std::max(mx, cand[q].module_px);
        }
        if (mx / mn > p.max_module_ratio) continue;
        // The vertex with the largest angle is the top-left finder.
        double ang[3];
        for (int q = 0; q < 3; ++q)
          ang[q] = angleAt(cand[idx[q]].centre, cand[idx[(q + 1) % 3]].centre,
                           cand[idx[(q + 2) % 3]].centre);
        const int t = static_cast<int>(std::max_element(ang, ang + 3) - ang);
        if (std::abs(ang[t] - 90) > p.max_angle_deviation_deg) continue;
        const int a = idx[t], b = idx[(t + 1) % 3], c = idx[(t + 2) % 3];
        const cv::Point2f tl = cand[a].centre;
        cv::Point2f vb = cand[b].centre - tl, vc = cand[c].centre - tl;
        const double lb = std::hypot(vb.x, vb.y), lc = std::hypot(vc.x, vc.y);
        if (std::max(lb, lc) / std::min(lb, lc) > p.max_leg_ratio) continue;
        const float module = (cand[a].module_px + cand[b].module_px + cand[c].module_px) / 3;
        const double modules = (lb + lc) / 2 / module + 7;
        const int dim = snapDimension(modules);
        if (dim == 0) continue;
        // Rotation test: with y pointing down, cross(TR − TL, BL − TL) > 0.
        const double cross = vb.x * vc.y - vb.y * vc.x;
        CodePosture cp;
        cp.tl = a;
        cp.tr = cross > 0 ? b : c;
        cp.bl = cross > 0 ? c : b;
        cp.tl_c = tl;
        cp.tr_c = cand[cp.tr].centre;
        cp.bl_c = cand[cp.bl].centre;
        cp.module_px = module;
        cp.angle_deg = ang[t];
        const cv::Point2f r = cp.tr_c - tl;
        cp.orientation_deg = std::atan2(r.y, r.x) * 180.0 / M_PI;
        cp.estimated_dim = dim;
        // Score: squareness, equal legs, equal modules, well-supported finders.
        const int support = std::min({cand[a].hits(), cand[b].hits(), cand[c].hits()});
        cp.score = std::abs(ang[t] - 90) / 10.0 + (std::max(lb, lc) / std::min(lb, lc) - 1) * 3 +
                   (mx / mn - 1) * 2 + 2.0 / (1 + support);
        all.push_back(cp);
      }
  std::sort(all.begin(), all.end(),
            [](const CodePosture& x, const CodePosture& y) { return x.score < y.score; });
  // The runner tries them best first and retires the finders of every code it decodes, so one
  // wrong triple cannot hide a right one.
  const size_t keep = static_cast<size_t>(p.max_codes) * 8;
  if (all.size() > keep) all.resize(keep);
  out.codes = std::move(all);
  return out;
}

}  // namespace waymark::vision
