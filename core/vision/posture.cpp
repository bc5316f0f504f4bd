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
       paramField(&P::max_candidates,
                  {"max_candidates", "Candidates", "", 3, 5000, 1,
                   "Candidates grouped into triples (beyond 24, each with its nearest). Typical "
                   "1500."}),
       paramField(&P::max_codes, {"max_codes", "Max codes", "", 0, 10000, 1,
                                  "Codes read per image at most; 0: every one. Typical 0."})}};
  return g;
}

int snapDimension(double modules) {
  const int v = static_cast<int>(std::lround((modules - 17) / 4));
  if (v < 1) return modules > 14 ? 21 : 0;
  if (v > 40) return modules < 190 ? 177 : 0;
  return 17 + 4 * v;
}

namespace {

// Beyond kExhaustiveCandidates, each candidate's triples with two of its kNeighbours nearest of a
// similar size.
constexpr int kNeighbours = 16;

// Every posture triple {i, j, k} of candidates can make (none, one, or two with the second
// vertex as top-left), appended to `all`.
void addTriple(const std::vector<FinderCandidate>& cand, const PostureParams& p, double max_cos,
               int i, int j, int k, std::vector<CodePosture>& all) {
  const int idx[3] = {i, j, k};
  float mn = 1e9f, mx = 0;
  for (int q : idx) {
    mn = std::min(mn, cand[q].module_px);
    mx = std::max(mx, cand[q].module_px);
  }
  if (mx / mn > p.max_module_ratio) return;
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

// The candidates near each candidate of a similar module size and at least half its hits,
// nearest first: a symbol's three finders are each other's near neighbours (its legs are at
// most 1.7 times apart, and a neighbouring symbol's finders are beyond its quiet zone). The
// candidates are put in a grid of cells as wide as their mean spacing (one a cell on average),
// and each one's neighbours are looked for ring by ring outwards until `k` are found and the next
// ring is farther than the k-th: about n log n work for n candidates spread over the picture.
std::vector<std::vector<int>> nearNeighbours(const std::vector<FinderCandidate>& cand, int n,
                                             const PostureParams& p, int k) {
  float x0 = 1e30f, y0 = 1e30f, x1 = -1e30f, y1 = -1e30f;
  for (int i = 0; i < n; ++i) {
    x0 = std::min(x0, cand[i].centre.x);
    y0 = std::min(y0, cand[i].centre.y);
    x1 = std::max(x1, cand[i].centre.x);
    y1 = std::max(y1, cand[i].centre.y);
  }
  const float cell = std::max(1.0f, std::sqrt((x1 - x0 + 1) * (y1 - y0 + 1) / n));
  const int gw = static_cast<int>((x1 - x0) / cell) + 1,
            gh = static_cast<int>((y1 - y0) / cell) + 1;
  std::vector<std::vector<int>> grid(static_cast<size_t>(gw) * gh);
  auto cellOf = [&](int i) {
    return std::make_pair(static_cast<int>((cand[i].centre.x - x0) / cell),
                          static_cast<int>((cand[i].centre.y - y0) / cell));
  };
  for (int i = 0; i < n; ++i) {
    const auto c = cellOf(i);
    grid[static_cast<size_t>(c.second) * gw + c.first].push_back(i);
  }
  std::vector<std::vector<int>> out(n);
  std::vector<std::pair<float, int>> found;
  for (int i = 0; i < n; ++i) {
    const auto c = cellOf(i);
    found.clear();
    for (int ring = 0; ring <= std::max(gw, gh); ++ring) {
      // Every point of a ring farther out is at least (ring − 1) cells away.
      if (static_cast<int>(found.size()) >= k) {
        std::nth_element(found.begin(), found.begin() + (k - 1), found.end());
        if (found[k - 1].first <= std::pow((ring - 1) * cell, 2.0f)) break;
      }
      for (int gy = c.second - ring; gy <= c.second + ring; ++gy)
        for (int gx = c.first - ring; gx <= c.first + ring; ++gx) {
          if (gx < 0 || gy < 0 || gx >= gw || gy >= gh) continue;
          if (std::max(std::abs(gx - c.first), std::abs(gy - c.second)) != ring) continue;
          for (int j : grid[static_cast<size_t>(gy) * gw + gx]) {
            if (j == i) continue;
            const float m = std::max(cand[i].module_px, cand[j].module_px) /
                            std::min(cand[i].module_px, cand[j].module_px);
            if (m > p.max_module_ratio) continue;
            // A symbol's three finders are crossed by as many scan lines; the specks in its data
            // that pass for finders by far fewer, and they are what lies nearest.
            if (2 * cand[j].hits() < cand[i].hits()) continue;
            const cv::Point2f d = cand[j].centre - cand[i].centre;
            found.emplace_back(d.dot(d), j);
          }
        }
    }
    std::sort(found.begin(), found.end());
    for (size_t q = 0; q < found.size() && static_cast<int>(q) < k; ++q)
      out[i].push_back(found[q].second);
  }
  return out;
}

}  // namespace

PostureOutput findPostures(const std::vector<FinderCandidate>& cand, const PostureParams& p) {
  PostureOutput out;
  const int n = std::min(static_cast<int>(cand.size()), p.max_candidates);
  std::vector<CodePosture> all;
  const double max_cos = std::sin(p.max_angle_deviation_deg * M_PI / 180);
  if (n <= kExhaustiveCandidates) {
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j)
        for (int k = j + 1; k < n; ++k) addTriple(cand, p, max_cos, i, j, k, all);
  } else {
    // Many codes in one picture: the triples of each candidate with two of its near neighbours,
    // each triple once.
    const std::vector<std::vector<int>> near = nearNeighbours(cand, n, p, kNeighbours);
    std::vector<uint64_t> seen;
    for (int i = 0; i < n; ++i)
      for (size_t a = 0; a < near[i].size(); ++a)
        for (size_t b = a + 1; b < near[i].size(); ++b) {
          int t[3] = {i, near[i][a], near[i][b]};
          std::sort(t, t + 3);
          seen.push_back((static_cast<uint64_t>(t[0]) << 42) | (static_cast<uint64_t>(t[1]) << 21) |
                         static_cast<uint64_t>(t[2]));
        }
    std::sort(seen.begin(), seen.end());
    seen.erase(std::unique(seen.begin(), seen.end()), seen.end());
    constexpr uint64_t kMask = (1u << 21) - 1;
    for (uint64_t key : seen)
      addTriple(cand, p, max_cos, static_cast<int>(key >> 42),
                static_cast<int>((key >> 21) & kMask), static_cast<int>(key & kMask), all);
  }
  // The runner tries them best first and retires the finders of every code it decodes, so one
  // wrong triple cannot hide a right one. Only the best are kept (64, and 4 per candidate): their
  // order (score, then the order found, for equal scores) is sorted by key, not by moving whole
  // postures.
  const size_t keep = std::min(all.size(), static_cast<size_t>(64 + 4 * n));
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
