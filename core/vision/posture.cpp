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
                                         "Finder module sizes may differ by this. Typical 2.2."}),
       paramField(&P::max_candidates, {"max_candidates", "Candidates", "", 3, 60, 1,
                                       "Candidates grouped into triples. Typical 24."}),
       paramField(&P::max_codes,
                  {"max_codes", "Max codes", "", 1, 32, 1, "Codes kept per image. Typical 8."})}};
  return g;
}

int snapDimension(double modules) {
  const int v = static_cast<int>(std::lround((modules - 17) / 4));
  if (v < 1) return modules > 14 ? 21 : 0;
  if (v > 40) return modules < 190 ? 177 : 0;
  return 17 + 4 * v;
}

PostureOutput findPostures(const std::vector<FinderCandidate>& cand, const PostureParams& p) {
  PostureOutput out;
  const int n = std::min(static_cast<int>(cand.size()), p.max_candidates);
  std::vector<CodePosture> all;
  const double max_cos = std::sin(p.max_angle_deviation_deg * M_PI / 180);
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
        // The vertex with the largest angle is the top-left finder: it faces the longest side.
        double side2[3];
        for (int q = 0; q < 3; ++q) {
          const cv::Point2f d = cand[idx[(q + 1) % 3]].centre - cand[idx[(q + 2) % 3]].centre;
          side2[q] = d.x * d.x + d.y * d.y;
        }
        // Strong perspective can make the top-left angle smaller than another: when the two
        // longest sides are within 10 %, the vertex facing the second is tried as well (scored
        // worse), and the timing test and the decode tell which is right.
        auto add = [&](int t, double penalty) {
          const int a = idx[t], b = idx[(t + 1) % 3], c = idx[(t + 2) % 3];
          const cv::Point2f tl = cand[a].centre;
          cv::Point2f vb = cand[b].centre - tl, vc = cand[c].centre - tl;
          const double lb = std::sqrt(side2[(t + 2) % 3]), lc = std::sqrt(side2[(t + 1) % 3]);
          if (lb == 0 || lc == 0 || std::max(lb, lc) / std::min(lb, lc) > p.max_leg_ratio) return;
          const double cos_a = (vb.x * vc.x + vb.y * vc.y) / (lb * lc);
          if (std::abs(cos_a) > max_cos) return;
          const double angle = std::acos(std::clamp(cos_a, -1.0, 1.0)) * 180.0 / M_PI;
          const float module = (cand[a].module_px + cand[b].module_px + cand[c].module_px) / 3;
          // A finder's module is measured along the image's rows and columns, which cross a
          // turned code on a slant (about 1.3× long at 45°): the size of the code follows from
          // that estimate put back on the code's own axes, and its module from the size.
          const double turn = std::abs(std::remainder(std::atan2(vb.y, vb.x), M_PI / 2));
          const double modules = (lb + lc) / 2 / (module * std::cos(turn)) + 7;
          const int dim = snapDimension(modules);
          if (dim == 0) return;
          // Rotation test: with y pointing down, cross(TR − TL, BL − TL) > 0.
          const double cross = vb.x * vc.y - vb.y * vc.x;
          CodePosture cp;
          cp.tl = a;
          cp.tr = cross > 0 ? b : c;
          cp.bl = cross > 0 ? c : b;
          cp.tl_c = tl;
          cp.tr_c = cand[cp.tr].centre;
          cp.bl_c = cand[cp.bl].centre;
          cp.module_px = static_cast<float>((lb + lc) / 2 / (dim - 7));
          cp.angle_deg = angle;
          cp.estimated_dim = dim;
          // Score: squareness, equal legs, equal modules, well-supported finders.
          const int support = std::min({cand[a].hits(), cand[b].hits(), cand[c].hits()});
          cp.score = std::abs(angle - 90) / 10.0 + (std::max(lb, lc) / std::min(lb, lc) - 1) * 3 +
                     (mx / mn - 1) * 2 + 2.0 / (1 + support) + penalty;
          all.push_back(cp);
        };
        int order[3] = {0, 1, 2};
        std::sort(order, order + 3, [&](int x, int y) { return side2[x] > side2[y]; });
        add(order[0], 0);
        if (side2[order[1]] >= 0.81 * side2[order[0]]) add(order[1], 1.0);
      }
  // The runner tries them best first and retires the finders of every code it decodes, so one
  // wrong triple cannot hide a right one. Only the best are kept: their order (score, then the
  // order found, for equal scores) is sorted by key, not by moving whole postures.
  const size_t keep = std::min(all.size(), static_cast<size_t>(p.max_codes) * 8);
  std::vector<std::pair<double, size_t>> order(all.size());
  for (size_t i = 0; i < all.size(); ++i) order[i] = {all[i].score, i};
  std::partial_sort(order.begin(), order.begin() + static_cast<long>(keep), order.end());
  out.codes.reserve(keep);
  for (size_t i = 0; i < keep; ++i) {
    CodePosture& cp = all[order[i].second];
    const cv::Point2f r = cp.tr_c - cp.tl_c;
    cp.orientation_deg = std::atan2(r.y, r.x) * 180.0 / M_PI;
    out.codes.push_back(cp);
  }
  return out;
}

}  // namespace waymark::vision
