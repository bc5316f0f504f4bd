#include "vision/finder_scan.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <opencv2/core.hpp>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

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
       paramField(&P::max_candidates,
                  {"max_candidates", "Max candidates", "", 3, 5000, 1,
                   "Candidates kept, most concentrated first. Typical 1500."})}};
  return g;
}

namespace {

// For each 8-bit mask, the positions of its set bits, lowest first, and their count.
struct BitPositions {
  uint8_t pos[256][8] = {};
  uint8_t count[256] = {};
  constexpr BitPositions() {
    for (int m = 0; m < 256; ++m)
      for (int j = 0; j < 8; ++j)
        if (m >> j & 1) pos[m][count[m]++] = static_cast<uint8_t>(j);
  }
};
constexpr BitPositions kBitPositions;

// Appends i + the positions of the set bits of the 8-bit mask m to e[ne...]: all eight table
// entries are stored and the count added, with no branch per change.
inline int appendChanges(int* e, int ne, int i, unsigned m) {
  const uint8_t* pos = kBitPositions.pos[m];
#if defined(__SSE2__)
  const __m128i zero = _mm_setzero_si128(), base = _mm_set1_epi32(i);
  const __m128i w = _mm_unpacklo_epi8(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(pos)), zero);
  _mm_storeu_si128(reinterpret_cast<__m128i*>(e + ne),
                   _mm_add_epi32(_mm_unpacklo_epi16(w, zero), base));
  _mm_storeu_si128(reinterpret_cast<__m128i*>(e + ne + 4),
                   _mm_add_epi32(_mm_unpackhi_epi16(w, zero), base));
#else
  for (int j = 0; j < 8; ++j) e[ne + j] = i + pos[j];
#endif
  return ne + kBitPositions.count[m];
}

// Positions where a line of the binary image changes between light and dark (a pixel of 128 or
// more is dark: binarize writes 0 and 255), with 0 first and n last: run k spans [e[k], e[k+1]).
// Sixteen bytes at a time (eight without SSE2) are compared with their left neighbours, by the
// top bit of their XOR; flat stretches, most of a frame, cost one compare per chunk. Where
// something changed, the top bits form a mask whose set bits' positions come from a table, with
// no branch per change: in a code's texture the number of changes in a chunk is random, and a
// loop over them would mispredict its exit nearly every time. A frame seen for the first time,
// as every frame of a camera is, pays each misprediction.
int lineEdges(const uint8_t* px, int n, std::vector<int>& edges) {
  edges.resize(static_cast<size_t>(n) + 9);  // the table's eight stores may pass the last change
  int* e = edges.data();
  int ne = 0;
  e[ne++] = 0;
  int i = 1;  // compares px[i] with px[i - 1]
#if defined(__SSE2__)
  for (; i + 16 <= n; i += 16) {
    const __m128i a = _mm_loadu_si128(reinterpret_cast<const __m128i*>(px + i));
    const __m128i b = _mm_loadu_si128(reinterpret_cast<const __m128i*>(px + i - 1));
    const unsigned m = static_cast<unsigned>(_mm_movemask_epi8(_mm_xor_si128(a, b)));
    if (!m) continue;
    ne = appendChanges(e, ne, i, m & 0xFF);
    ne = appendChanges(e, ne, i + 8, m >> 8);
  }
#else
  for (; i + 8 <= n; i += 8) {
    uint64_t a, b;
    std::memcpy(&a, px + i, 8);
    std::memcpy(&b, px + i - 1, 8);
    uint64_t x = (a ^ b) & 0x8080808080808080ull;  // the top bit of each changed byte
    if (!x) continue;
    if constexpr (__BYTE_ORDER__ != __ORDER_LITTLE_ENDIAN__) x = __builtin_bswap64(x);
    // Byte j's top bit to bit j of one byte: the products of the bits land apart, so none carry.
    ne = appendChanges(e, ne, i, static_cast<unsigned>(((x >> 7) * 0x0102040810204080ull) >> 56));
  }
#endif
  for (; i < n; ++i) {
    e[ne] = i;
    ne += (px[i] ^ px[i - 1]) >> 7;
  }
  e[ne++] = n;
  return ne;
}

// Looks for 1:1:3:1:1 in one line of pixels (255 = dark); appends hits at (pos, line).
void scanLine(const uint8_t* px, int n, int line, bool vertical, const FinderScanParams& p,
              std::vector<int>& edges, std::vector<FinderHit>& hits) {
  if (n <= 0) return;
  const int ne = lineEdges(px, n, edges);
  const int* e = edges.data();
  const double tol = p.ratio_tolerance, min_total = 7 * p.min_module_px;
  // A quick test of all five runs, scaled by 7 (no division), in float and a hair loose, so it
  // only rejects what the exact test below would; its comparisons are combined without branches:
  // in a textured line nearly every window fails, at random, and a branch per run would be
  // mispredicted every other time.
  const float qtol = static_cast<float>(tol) * 1.0001f,
              qmin = static_cast<float>(min_total) - 0.001f;
  // Runs alternate; the windows that start on a dark run are every other one.
  for (int k = px[0] >= 128 ? 0 : 1; k + 5 < ne; k += 2) {
    const int total = e[k + 5] - e[k];
    const float ft = static_cast<float>(total);
    bool quick = ft >= qmin;
    for (int j = 0; j < 5; ++j) {
      const float w = j == 2 ? 3.0f : 1.0f;
      const float len7 = 7.0f * static_cast<float>(e[k + j + 1] - e[k + j]);
      quick &= std::abs(len7 - w * ft) <= qtol * w * ft + 3.501f;
    }
    if (!quick) continue;
    if (total < min_total) continue;
    const int c = e[k + 3] - e[k + 2];
    const double m = total / 7.0;
    bool ok = true;
    for (int j = 0; j < 5 && ok; ++j) {
      const int len = e[k + j + 1] - e[k + j];
      const double ideal = j == 2 ? 3 * m : m;
      ok = std::abs(len - ideal) <= tol * ideal + 0.5;
    }
    if (!ok) continue;
    const float centre = static_cast<float>(e[k + 2] + c / 2.0);
    FinderHit h;
    h.module_px = static_cast<float>(m);
    h.vertical = vertical;
    h.x = vertical ? static_cast<float>(line) + 0.5f : centre;
    h.y = vertical ? centre : static_cast<float>(line) + 0.5f;
    hits.push_back(h);
  }
}

}  // namespace

namespace {

// Columns: scanned where the rows found something — a segment of ±6 modules of the column
// through each row hit (a column already scanned within a module of it is skipped). A finder
// has the same 1:1:3:1:1 profile along every line through its centre, so this finds what a
// full column scan would, at a fraction of the cost. The column hits are appended to `hits`.
void scanColumns(const cv::Mat& binary, const FinderScanParams& p, std::vector<int>& edges,
                 std::vector<FinderHit>& hits) {
  const size_t n_row_hits = hits.size();
  std::vector<int> last_y(binary.cols, -1000000);
  std::vector<uint8_t> col;
  std::vector<FinderHit> vhits;
  for (size_t k = 0; k < n_row_hits; ++k) {
    const FinderHit h = hits[k];
    const int x = static_cast<int>(h.x);
    if (x < 0 || x >= binary.cols || std::abs(last_y[x] - h.y) < h.module_px) continue;
    last_y[x] = static_cast<int>(h.y);
    const int y0 = std::max(0, static_cast<int>(h.y - 6 * h.module_px));
    const int y1 = std::min(binary.rows, static_cast<int>(h.y + 6 * h.module_px) + 1);
    col.resize(y1 - y0);
    const uint8_t* src = binary.ptr<uint8_t>(y0) + x;
    for (int y = y0; y < y1; ++y, src += binary.step) col[y - y0] = *src;
    vhits.clear();
    scanLine(col.data(), y1 - y0, x, true, p, edges, vhits);
    for (FinderHit& v : vhits) {
      v.y += static_cast<float>(y0);
      if (std::abs(v.y - h.y) <= 1.5f * h.module_px + 1) hits.push_back(v);
    }
  }
}

// A cluster's sums, and its centre and module size as of its last hit (kept apart from the sums,
// four to a cache line, in float, as the hits are, so testing a hit against it divides nothing).
struct ClusterSums {
  double sx = 0, sy = 0, sm = 0;
  int n = 0, nh = 0, nv = 0;
};
struct ClusterNear {
  float cx = 0, cy = 0, m = 0;  // sx / n, sy / n, sm / n
  int next = -1;                // the next cluster of its grid cell
};

// Cluster: a hit joins the nearest candidate whose running centre is within the radius and
// whose module size is alike. Candidates are filed in a coarse grid by their first hit, so each
// hit looks only at nearby cells and the pass stays near linear in the number of hits. A cell's
// candidates are a list threaded through `next`, in the order they were made.
void clusterHits(const std::vector<FinderHit>& hits, int cols, int rows, const FinderScanParams& p,
                 std::vector<ClusterSums>& acc, std::vector<ClusterNear>& near) {
  constexpr int kCell = 16;
  const int gw = cols / kCell + 1, gh = rows / kCell + 1;
  std::vector<int> head(static_cast<size_t>(gw) * gh, -1), tail(head.size(), -1);
  const float radius = static_cast<float>(p.cluster_radius_modules);
  for (const FinderHit& h : hits) {
    const int cx = static_cast<int>(h.x) / kCell, cy = static_cast<int>(h.y) / kCell;
    const int reach = static_cast<int>(p.cluster_radius_modules * h.module_px * 1.8f / kCell) + 1;
    int best = -1;
    float best_d = 1e30f;
    for (int gy = std::max(0, cy - reach); gy <= std::min(gh - 1, cy + reach); ++gy)
      for (int gx = std::max(0, cx - reach); gx <= std::min(gw - 1, cx + reach); ++gx)
        for (int k = head[static_cast<size_t>(gy) * gw + gx]; k >= 0; k = near[k].next) {
          const ClusterNear& a = near[k];
          const float r = radius * std::max(a.m, h.module_px);
          const float dx = a.cx - h.x, dy = a.cy - h.y;
          const float d2 = dx * dx + dy * dy;
          if (d2 > r * r || d2 >= best_d) continue;
          const float ratio = a.m > h.module_px ? a.m / h.module_px : h.module_px / a.m;
          if (ratio > 1.8f) continue;
          best = k;
          best_d = d2;
        }
    if (best < 0) {
      acc.emplace_back();
      near.emplace_back();
      best = static_cast<int>(acc.size()) - 1;
      const size_t cell = static_cast<size_t>(std::min(cy, gh - 1)) * gw + std::min(cx, gw - 1);
      (tail[cell] < 0 ? head[cell] : near[tail[cell]].next) = best;
      tail[cell] = best;
    }
    ClusterSums& a = acc[best];
    a.sx += h.x;
    a.sy += h.y;
    a.sm += h.module_px;
    ++a.n;
    ClusterNear& c = near[best];
    c.cx = static_cast<float>(a.sx / a.n);
    c.cy = static_cast<float>(a.sy / a.n);
    c.m = static_cast<float>(a.sm / a.n);
    (h.vertical ? a.nv : a.nh)++;
  }
}

}  // namespace

FinderScanOutput scanFinders(const cv::Mat& binary, const FinderScanParams& p) {
  FinderScanOutput out;
  if (binary.empty()) return out;
  const int step = std::max(1, p.line_step);
  std::vector<int> edges;
  for (int y = 0; y < binary.rows; y += step)
    scanLine(binary.ptr<uint8_t>(y), binary.cols, y, false, p, edges, out.hits);
  scanColumns(binary, p, edges, out.hits);
  std::vector<ClusterSums> acc;
  std::vector<ClusterNear> near;
  clusterHits(out.hits, binary.cols, binary.rows, p, acc, near);
  for (size_t k = 0; k < acc.size(); ++k) {
    const ClusterSums& a = acc[k];
    if (a.nh < p.min_hits_per_direction || a.nv < p.min_hits_per_direction) continue;
    // A finder's 3-module core crosses about 3·module rows; a speck of noise one or two.
    if (a.nh < std::ceil(p.min_row_hits_per_module * near[k].m)) continue;
    FinderCandidate c;
    c.centre = {near[k].cx, near[k].cy};
    c.module_px = near[k].m;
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
