#include "vision/finder_scan.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <opencv2/core.hpp>

namespace waymark::vision {

const ParamGroup<FinderScanParams>& finderScanParamGroup() {
  using P = FinderScanParams;
  static const ParamGroup<P> g{
      "finder",
      "Finder scan",
      {paramField(&P::ratio_tolerance, {"ratio_tolerance", "Ratio tolerance", "", 0.1, 0.9, 0.05,
                                        "Allowed deviation from 1:1:3:1:1 per run. Typical 0.5."}),
       paramField(&P::line_step, {"line_step", "Line step", "lines", 1, 8, 1,
                                  "Scan every n-th row/column. Typical 1."}),
       paramField(&P::min_module_px, {"min_module_px", "Min module", "px", 0.5, 20, 0.5,
                                      "Smallest module accepted. Typical 1."}),
       paramField(&P::cluster_radius_modules,
                  {"cluster_radius_modules", "Cluster radius", "modules", 0.5, 4, 0.25,
                   "Hits closer than this join one candidate. Typical 1.5."}),
       paramField(&P::min_hits_per_direction,
                  {"min_hits_per_direction", "Min hits/direction", "hits", 1, 10, 1,
                   "Row and column hits a candidate needs each. Typical 1."}),
       paramField(&P::min_row_hits_per_module,
                  {"min_row_hits_per_module", "Row hits per module px", "", 0, 3, 0.05,
                   "Row hits needed per pixel of module size. Typical 0.75."}),
       paramField(&P::max_candidates, {"max_candidates", "Max candidates", "", 3, 200, 1,
                                       "Candidates kept, most concentrated first. Typical 40."})}};
  return g;
}

namespace {

struct Run {
  int start, len;
  bool dark;
};

// Looks for 1:1:3:1:1 in one line of pixels (255 = dark); appends hits at (pos, line).
void scanLine(const uint8_t* px, int n, int line, bool vertical, const FinderScanParams& p,
              std::vector<Run>& runs, std::vector<FinderHit>& hits) {
  runs.clear();
  for (int i = 0; i < n;) {
    const bool d = px[i] != 0;
    const int s = i;
    // The binary image holds only 0 and 255: the run ends at the next byte of the other value,
    // which memchr finds with vector instructions.
    const void* end = std::memchr(px + i, d ? 0 : 255, static_cast<size_t>(n - i));
    i = end ? static_cast<int>(static_cast<const uint8_t*>(end) - px) : n;
    runs.push_back({s, i - s, d});
  }
  const double tol = p.ratio_tolerance;
  for (size_t k = 0; k + 5 <= runs.size(); ++k) {
    if (!runs[k].dark) continue;
    const Run* r = &runs[k];
    const double total = r[0].len + r[1].len + r[2].len + r[3].len + r[4].len;
    const double m = total / 7.0;
    if (m < p.min_module_px) continue;
    bool ok = true;
    for (int j = 0; j < 5 && ok; ++j) {
      const double ideal = j == 2 ? 3 * m : m;
      ok = std::abs(r[j].len - ideal) <= tol * ideal + 0.5;
    }
    if (!ok) continue;
    const float centre = static_cast<float>(r[2].start + r[2].len / 2.0);
    FinderHit h;
    h.module_px = static_cast<float>(m);
    h.vertical = vertical;
    h.x = vertical ? static_cast<float>(line) + 0.5f : centre;
    h.y = vertical ? centre : static_cast<float>(line) + 0.5f;
    hits.push_back(h);
  }
}

}  // namespace

FinderScanOutput scanFinders(const cv::Mat& binary, const FinderScanParams& p) {
  FinderScanOutput out;
  if (binary.empty()) return out;
  const int step = std::max(1, p.line_step);
  std::vector<Run> runs;
  for (int y = 0; y < binary.rows; y += step)
    scanLine(binary.ptr<uint8_t>(y), binary.cols, y, false, p, runs, out.hits);
  // Columns: scanned where the rows found something — a segment of ±6 modules of the column
  // through each row hit (a column already scanned within a module of it is skipped). A finder
  // has the same 1:1:3:1:1 profile along every line through its centre, so this finds what a
  // full column scan would, at a fraction of the cost.
  const size_t n_row_hits = out.hits.size();
  std::vector<int> last_y(binary.cols, -1000000);
  std::vector<uint8_t> col;
  std::vector<FinderHit> vhits;
  for (size_t k = 0; k < n_row_hits; ++k) {
    const FinderHit h = out.hits[k];
    const int x = static_cast<int>(h.x);
    if (x < 0 || x >= binary.cols || std::abs(last_y[x] - h.y) < h.module_px) continue;
    last_y[x] = static_cast<int>(h.y);
    const int y0 = std::max(0, static_cast<int>(h.y - 6 * h.module_px));
    const int y1 = std::min(binary.rows, static_cast<int>(h.y + 6 * h.module_px) + 1);
    col.resize(y1 - y0);
    for (int y = y0; y < y1; ++y) col[y - y0] = binary.ptr<uint8_t>(y)[x];
    vhits.clear();
    scanLine(col.data(), y1 - y0, x, true, p, runs, vhits);
    for (FinderHit& v : vhits) {
      v.y += static_cast<float>(y0);
      if (std::abs(v.y - h.y) <= 1.5f * h.module_px + 1) out.hits.push_back(v);
    }
  }

  // Cluster: a hit joins the nearest candidate whose running centre is within the radius and
  // whose module size is alike. Candidates are filed in a coarse grid by their first hit, so each
  // hit looks only at nearby cells and the pass stays near linear in the number of hits.
  struct Acc {
    double sx = 0, sy = 0, sm = 0;
    int n = 0, nh = 0, nv = 0;
    cv::Point2f c() const { return {static_cast<float>(sx / n), static_cast<float>(sy / n)}; }
    float m() const { return static_cast<float>(sm / n); }
  };
  constexpr int kCell = 16;
  const int gw = binary.cols / kCell + 1, gh = binary.rows / kCell + 1;
  std::vector<std::vector<int>> grid(static_cast<size_t>(gw) * gh);
  std::vector<Acc> acc;
  for (const FinderHit& h : out.hits) {
    const int cx = static_cast<int>(h.x) / kCell, cy = static_cast<int>(h.y) / kCell;
    const int reach = static_cast<int>(p.cluster_radius_modules * h.module_px * 1.8f / kCell) + 1;
    int best = -1;
    double best_d = 1e30;
    for (int gy = std::max(0, cy - reach); gy <= std::min(gh - 1, cy + reach); ++gy)
      for (int gx = std::max(0, cx - reach); gx <= std::min(gw - 1, cx + reach); ++gx)
        for (int k : grid[static_cast<size_t>(gy) * gw + gx]) {
          const cv::Point2f c = acc[k].c();
          const float m = acc[k].m();
          const double r = p.cluster_radius_modules * std::max(m, h.module_px);
          const double dx = c.x - h.x, dy = c.y - h.y;
          const double d2 = dx * dx + dy * dy;
          if (d2 > r * r || d2 >= best_d) continue;
          const float ratio = m > h.module_px ? m / h.module_px : h.module_px / m;
          if (ratio > 1.8f) continue;
          best = k;
          best_d = d2;
        }
    if (best < 0) {
      acc.emplace_back();
      best = static_cast<int>(acc.size()) - 1;
      grid[static_cast<size_t>(std::min(cy, gh - 1)) * gw + std::min(cx, gw - 1)].push_back(best);
    }
    Acc& a = acc[best];
    a.sx += h.x;
    a.sy += h.y;
    a.sm += h.module_px;
    ++a.n;
    (h.vertical ? a.nv : a.nh)++;
  }
  for (const Acc& a : acc) {
    if (a.nh < p.min_hits_per_direction || a.nv < p.min_hits_per_direction) continue;
    // A finder's 3-module core crosses about 3·module rows; a speck of noise one or two.
    if (a.nh < std::ceil(p.min_row_hits_per_module * a.m())) continue;
    FinderCandidate c;
    c.centre = a.c();
    c.module_px = a.m();
    c.hits_h = a.nh;
    c.hits_v = a.nv;
    out.candidates.push_back(c);
  }
  std::sort(out.candidates.begin(), out.candidates.end(),
            [](const FinderCandidate& a, const FinderCandidate& b) { return a.hits() > b.hits(); });
  if (static_cast<int>(out.candidates.size()) > p.max_candidates)
    out.candidates.resize(p.max_candidates);
  return out;
}

}  // namespace waymark::vision
