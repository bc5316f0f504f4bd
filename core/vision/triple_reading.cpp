#include "vision/triple_reading.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "vision/geometry.h"

namespace waymark::vision {

// A real symbol has its timing patterns between the finders: along row 6 and column 6 the
// modules alternate. Triples made of finders of different codes (or of clutter) fail this cheap
// test before the costly stages run. Returns the share of the expected transitions seen along
// the better axis, or along the worse one with `both_axes`.
double timingShare(const cv::Mat& bin, const CodePosture& cp, bool both_axes) {
  const int dim = cp.estimated_dim;
  const int expected = dim - 16;
  if (expected <= 0) return 0;
  double best = 0;
  for (int axis = 0; axis < 2; ++axis) {
    const cv::Point2f a = cp.tl_c, b = axis == 0 ? cp.tr_c : cp.bl_c;
    const cv::Point2f across = unit(axis == 0 ? cp.bl_c - cp.tl_c : cp.tr_c - cp.tl_c);
    // Finder centres sit on row/column 3.5; the timing pattern on 6.5: three modules across.
    const cv::Point2f shift = across * (3.0f * cp.module_px);
    const cv::Point2f from = a + shift, to = b + shift;
    const double len = cv::norm(to - from);
    const int steps = std::max(8, static_cast<int>(len / std::max(1.0f, cp.module_px) * 4));
    int transitions = 0;
    bool prev = darkAt(bin, from + (to - from) * (3.5f / (dim - 7)));
    for (int i = 1; i <= steps; ++i) {
      const float t = (3.5f + (dim - 14.0f) * i / steps) / (dim - 7.0f);
      const bool d = darkAt(bin, from + (to - from) * t);
      transitions += d != prev;
      prev = d;
    }
    const double share = std::min(transitions, 2 * expected) / static_cast<double>(expected);
    if (axis == 0)
      best = share;
    else
      best = both_axes ? std::min(best, share) : std::max(best, share);
  }
  return best;
}

namespace {

// One copy of the version information read beside a finder centre `c`: module (dx, dy) of the
// block is at c + ex·dx + ey·dy. Each of a few module scales and sub-module shifts is read (the
// finders' module estimate is a few per cent off on a tilted symbol), and the reading nearest a
// valid version word kept: its version (0 if none within 3 bits) and distance.
int versionCopyNear(const cv::Mat& bin, cv::Point2f c, cv::Point2f ex, cv::Point2f ey,
                    bool transposed, int& distance) {
  int best_v = 0;
  distance = 99;
  for (float s : {1.0f, 0.96f, 1.04f, 0.92f, 1.08f})
    for (float sx : {0.0f, -0.3f, 0.3f})
      for (float sy : {0.0f, -0.3f, 0.3f}) {
        // Copy 1 (beside the top-right finder): columns dim − 11 … dim − 9, rows 0 … 5, read
        // from the last bit (row 5, column dim − 9) down, as readVersionCopies does; copy 2 is
        // its transpose beside the bottom-left finder.
        int word = 0;
        for (int y = 2; y >= -3; --y)
          for (int x = -5; x >= -7; --x) {
            const float u = static_cast<float>(transposed ? y : x) + sx,
                        v = static_cast<float>(transposed ? x : y) + sy;
            word = (word << 1) | (darkAt(bin, c + (ex * u + ey * v) * s) ? 1 : 0);
          }
        int d = 99;
        const int v = qr::decodeVersionBits(word, word, &d);
        if (v != 0 && d < distance) {
          distance = d;
          best_v = v;
          if (d == 0) return v;
        }
      }
  return best_v;
}

}  // namespace

int versionNearFinders(const cv::Mat& bin, const CodePosture& cp, double module_u_px,
                       double module_v_px) {
  const cv::Point2f ex = unit(cp.tr_c - cp.tl_c) * static_cast<float>(module_u_px),
                    ey = unit(cp.bl_c - cp.tl_c) * static_cast<float>(module_v_px);
  int d1 = 99, d2 = 99;
  const int v1 = versionCopyNear(bin, cp.tr_c, ex, ey, false, d1);
  const int v2 = versionCopyNear(bin, cp.bl_c, ex, ey, true, d2);
  // Both copies agreeing, or one read exactly: a chance pattern rarely does either.
  if (v1 != 0 && v1 == v2) return v1;
  if (v1 != 0 && d1 == 0 && (v2 == 0 || d2 > 0)) return v1;
  if (v2 != 0 && d2 == 0 && v1 == 0) return v2;
  return 0;
}

namespace {

// One triple's readings once its edges are found: for each likely symbol size the edge grid and
// the finder-centre grid, each read from the binary image and, when that fails, from the gray
// levels with the retries that pay off there. Writes into `ct`, adds stage times to `t`.
class TripleReader {
 public:
  TripleReader(const cv::Mat& bin, const cv::Mat& gray, const CodePosture& cp,
               const QrPipelineParams& p, StageTimes& t, CodeTrace& ct);
  void read();

 private:
  bool readSizes();
  int readWith(size_t i);
  int grayReadings(int dim);
  bool refinedReadings(int dim, qr::BitMatrix reading);
  bool readRefined(CorrectionOutput& refined, qr::BitMatrix& reading, int dim, const char* how);
  bool attempt(SamplingOutput gs, const char* how, double share, int dim);
  std::string gridName(int dim) const {
    return std::string(ct_.correction.from_finders_only     ? "finder-centre grid"
                       : ct_.correction.mapping.isLattice() ? "alignment-lattice grid"
                                                            : "edge grid") +
           " of " + std::to_string(dim) + " modules";
  }

  static constexpr double kShares[] = {0.5, 0.6, 0.4};
  const cv::Mat& bin_;
  const cv::Mat& gray_;
  const CodePosture& cp_;
  const QrPipelineParams& p_;
  StageTimes& t_;
  CodeTrace& ct_;
  std::vector<int> dims_;
  bool version_hint_used_ = false;
  bool large_ = false;
  bool binary_only_ = false;
};

TripleReader::TripleReader(const cv::Mat& bin, const cv::Mat& gray, const CodePosture& cp,
                           const QrPipelineParams& p, StageTimes& t, CodeTrace& ct)
    : bin_(bin), gray_(gray), cp_(cp), p_(p), t_(t), ct_(ct) {
  dims_ = {ct.edges.estimated_dim};
  if (cp.estimated_dim != ct.edges.estimated_dim) dims_.push_back(cp.estimated_dim);
  // A large symbol's size is estimated a version or two off at 3–5 px per module; its version
  // information, read beside the finders (both copies), says it exactly and goes first.
  if (ct.edges.estimated_dim >= 41) {
    const int v = versionNearFinders(bin, cp, ct.edges.module_u_px, ct.edges.module_v_px);
    if (v >= 7) {
      const int d = qr::dimensionForVersion(v);
      dims_.erase(std::remove(dims_.begin(), dims_.end(), d), dims_.end());
      dims_.insert(dims_.begin(), d);
    }
  }
  if (p.retry.try_neighbour_versions && ct.edges.estimated_dim < 45) {
    for (int d : {ct.edges.estimated_dim + 4, ct.edges.estimated_dim - 4})
      if (d >= 21 && std::find(dims_.begin(), dims_.end(), d) == dims_.end()) dims_.push_back(d);
  }
  // Large modules (8 px and more): a gray reading is no better than the binary one, and what is
  // left to try is the finder-centre grid's binary reading (a few tens of µs) and moving a small
  // symbol's grid to its clearest contrast (a few hundred). A first round reads both grids'
  // binary images only, the second everything.
  large_ = std::min(ct.edges.module_u_px, ct.edges.module_v_px) >= 8.0;
  binary_only_ = large_ && ct.edges.estimated_dim <= 41 && p.retry.try_gray_sampling;
}

void TripleReader::read() {
  if (binary_only_ && readSizes()) return;
  binary_only_ = false;
  readSizes();
}

// Every size in dims (which a version word may extend) with the edge grid and then the
// finder-centre one; true when the triple is settled.
bool TripleReader::readSizes() {
  for (size_t i = 0; i < dims_.size(); ++i) {
    const int dim = dims_[i];
    if (std::find(ct_.dims_tried.begin(), ct_.dims_tried.end(), dim) == ct_.dims_tried.end())
      ct_.dims_tried.push_back(dim);
    auto t0 = Clock::now();
    ct_.correction = correctGeometry(bin_, gray_, cp_, ct_.edges, dim, p_.correction, false);
    t_.correction_ms += msSince(t0);
    if (ct_.correction.status) {
      int r = readWith(i);
      if (r == 1) return true;
      if (r == -1) continue;
      if (ct_.correction.alternative_mapping) {
        // A large symbol's other mapping (its alignment lattice, or the homography): a curved
        // symbol reads through the one, a flat one through the other.
        std::swap(ct_.correction.mapping, *ct_.correction.alternative_mapping);
        ct_.correction.alternative_mapping.reset();
        r = readWith(i);
        if (r == 1) return true;
        if (r == -1) continue;
      }
    } else {
      ct_.decode.status = ct_.correction.status;
    }
    if (p_.retry.try_finder_affine && dim < 45) {
      // The edges of small symbols are the least certain part: try the affine grid through the
      // three finder centres alone (exact for a view square to the code, as a ceiling camera's).
      t0 = Clock::now();
      ct_.correction = affineFromFinders(cp_, dim, gray_, p_.correction, false);
      t_.correction_ms += msSince(t0);
      if (readWith(i) == 1) return true;
    }
  }
  return false;
}

// Reads the grid under one mapping: revision, centre-ninth sampling of the binary image, and
// for small modules the gray-level readings. Returns 1 settled (decoded, or a symbol of a model
// no reading decodes), 0 failed, −1 when the version information asks for another size
// (inserted into dims).
int TripleReader::readWith(size_t i) {
  const int dim = dims_[i];
  auto t0 = Clock::now();
  ct_.revision = reviseGrid(bin_, ct_.correction, p_.revision);
  t_.revision_ms += msSince(t0);
  t0 = Clock::now();
  ct_.sampling = sampleGrid(bin_, ct_.correction, ct_.revision, p_.sampling);
  t_.sampling_ms += msSince(t0);
  t0 = Clock::now();
  if (dim >= 45 && !version_hint_used_) {
    // §7.10: version information overrides the size estimated from the finder spacing.
    const int v = qr::readVersionInfo(ct_.sampling.bits);
    if (v != 0 && qr::dimensionForVersion(v) != dim) {
      version_hint_used_ = true;
      dims_.insert(dims_.begin() + static_cast<long>(i) + 1, qr::dimensionForVersion(v));
      t_.decode_ms += msSince(t0);
      return -1;
    }
  }
  ct_.decode = qr::decodeBitMatrix(ct_.sampling.bits);
  ++ct_.readings;
  t_.decode_ms += msSince(t0);
  if (ct_.decode.status) {
    ct_.read_by = gridName(dim) + ", binary";
    return 1;
  }
  if (unsupported(ct_)) return 1;
  if (binary_only_ || !p_.retry.try_gray_sampling || gray_.type() != CV_8UC1) return 0;
  // Large modules: the binary reading was as good as a gray one; only the grid refinement
  // below can help (a strongly tilted symbol's grid), and only on small symbols.
  if (large_ && dim > 41) return 0;
  t0 = Clock::now();
  const int r = grayReadings(dim);
  t_.sampling_ms += msSince(t0);
  return r;
}

// Read the gray levels instead of the binary image (small modules only) — at the halfway
// threshold, then lower and higher ones (blur lightens lone dark modules and darkens lone
// light ones), then with the grid nudged by a sixth of a module each way. The retries pay
// off on small symbols; a large one gets the plain reading only. A grid whose fixed modules
// read wrong in both the binary and the gray reading is on the wrong modules: no retries.
int TripleReader::grayReadings(int dim) {
  static const cv::Point2d kShifts[] = {{0, 0}, {0.17, 0}, {-0.17, 0}, {0, 0.17}, {0, -0.17}};
  const int tries = large_ ? 0 : dim <= 57 ? 5 : 1;
  const std::vector<float> level0 = grayModuleLevels(gray_, ct_.correction, ct_.revision);
  const SamplingOutput first = thresholdGrayLevels(level0, dim, 0.5);
  if (std::max(qr::functionPatternAgreement(ct_.sampling.bits),
               qr::functionPatternAgreement(first.bits)) < p_.retry.min_pattern_agreement)
    return 0;
  for (int si = 0; si < tries; ++si) {
    const std::vector<float> levels =
        si == 0 ? level0 : grayModuleLevels(gray_, ct_.correction, ct_.revision, kShifts[si]);
    for (double share : kShares) {
      if (tries == 1 && share != 0.5) continue;
      if (attempt(si == 0 && share == 0.5 ? first : thresholdGrayLevels(levels, dim, share),
                  si == 0 ? "gray" : "gray, grid shifted", share, dim))
        return 1;
    }
  }
  return refinedReadings(dim, first.bits) ? 1 : 0;
}

// The grid of a small, blurred symbol places the far modules a fraction of a module off:
// move it to where the module centres read most clearly. A finder-centre grid is then refitted
// to the module edges of its own reading (misread modules' edges drop out of the fit), twice.
bool TripleReader::refinedReadings(int dim, qr::BitMatrix reading) {
  CorrectionOutput refined = ct_.correction;
  if (dim <= 41 && refineGridByContrast(gray_, refined) &&
      readRefined(refined, reading, dim, "gray, grid moved to the clearest contrast"))
    return true;
  if (ct_.correction.from_finders_only)
    for (int round = 0; round < 2 && refineAffineFromEdges(gray_, reading, refined); ++round) {
      if (readRefined(
              refined, reading, dim,
              round == 0 ? "gray, grid refitted to its module edges" : "gray, grid refitted twice"))
        return true;
      refined.from_finders_only = true;  // refit again, from the new reading
      refined.refined_from_edges = false;
    }
  return false;
}

// The gray levels under a refined grid at each share; `reading` becomes the halfway one.
bool TripleReader::readRefined(CorrectionOutput& refined, qr::BitMatrix& reading, int dim,
                               const char* how) {
  const RevisionOutput none;
  const std::vector<float> levels = grayModuleLevels(gray_, refined, none);
  for (double share : kShares) {
    SamplingOutput gs = thresholdGrayLevels(levels, dim, share);
    if (share == 0.5) reading = gs.bits;
    if (attempt(std::move(gs), how, share, dim)) {
      ct_.correction = refined;
      ct_.revision = none;
      return true;
    }
  }
  return false;
}

// A gray reading decoded: it becomes the triple's sampling and decode.
bool TripleReader::attempt(SamplingOutput gs, const char* how, double share, int dim) {
  qr::QrDecodeResult gd = qr::decodeBitMatrix(gs.bits);
  ++ct_.readings;
  if (!gd.status) return false;
  ct_.read_by =
      gridName(dim) + ", " + how + " at " + std::to_string(static_cast<int>(share * 100)) + " %";
  ct_.sampling = std::move(gs);
  ct_.decode = std::move(gd);
  return true;
}

}  // namespace

// Tries one finder triple: edges, then correction/revision/sampling/decode for the estimated
// symbol size and its likely alternatives.
CodeTrace tryTriple(const cv::Mat& bin, const cv::Mat& gray, const CodePosture& cp,
                    const QrPipelineParams& p, StageTimes& t) {
  CodeTrace ct;
  ct.posture = cp;
  auto t0 = Clock::now();
  ct.edges = findEdges(bin, cp, p.edges);
  t.edges_ms += msSince(t0);
  if (!ct.edges.status) {
    ct.decode.status = ct.edges.status;
    return ct;
  }
  TripleReader(bin, gray, cp, p, t, ct).read();
  return ct;
}

// A code read through the affine finder grid: its grid is fitted to the module edges of the
// symbol as written (the corrected matrix), so its corners are measured rather than extrapolated
// from three points. A small symbol (modules under 8 px) read through the edge grid with
// Reed-Solomon at its limit (a grid a fraction of a module off) is offered the same fit, from the
// affine approximation through its finder centres. (Fitting every small symbol so halves the
// localization error, but costs about 0.14 ms a code.) The fit keeps it only when the edges
// agree tightly, so a symbol in strong perspective keeps its homography.
void fitDecodedGrid(const cv::Mat& gray, CodeTrace& ct) {
  CorrectionOutput& c = ct.correction;
  if (!c.mapping.isProjective()) return;
  if (c.from_finders_only || c.refined_from_edges) {
    refineAffineFromEdges(gray, ct.decode.repaired, c);
    return;
  }
  if (ct.decode.min_margin > 0 || std::min(ct.edges.module_u_px, ct.edges.module_v_px) >= 8.0)
    return;
  const float far = c.dim - 3.5f;
  // The finder centres (modules 3.5 and dim - 3.5) through the grid as read.
  const cv::Point2f tl = moduleCentre(c, ct.revision, 3.5, 3.5),
                    tr = moduleCentre(c, ct.revision, far, 3.5),
                    bl = moduleCentre(c, ct.revision, 3.5, far);
  CorrectionOutput affine = c;
  affine.mapping = ModuleMapping::throughFinderCentres(tl, tr, bl, c.dim);
  if (refineAffineFromEdges(gray, ct.decode.repaired, affine)) {
    c = std::move(affine);
    ct.revision = RevisionOutput{};
  }
}

std::array<cv::Point2f, 4> gridCorners(const CorrectionOutput& c) {
  const double d = c.dim;
  return {c.mapping.map(0, 0), c.mapping.map(d, 0), c.mapping.map(d, d), c.mapping.map(0, d)};
}

DecodedSymbol toSymbol(const CodeTrace& ct) {
  DecodedSymbol s;
  const auto& d = ct.decode;
  s.text = d.content.text;
  s.version = d.version;
  s.ec_level = qr::ecLevelName(d.ec_level);
  s.mask = d.mask;
  s.corrected = d.corrected;
  s.structured_append = d.content.structured_append;
  s.mirrored = d.mirrored;
  const double dim = ct.correction.dim;
  const ModuleMapping& m = ct.correction.mapping;
  s.corners = gridCorners(ct.correction);
  s.corners_extrapolated = ct.correction.from_finders_only;
  s.finder_centres = {ct.posture.tl_c, ct.posture.tr_c, ct.posture.bl_c};
  if (ct.correction
          .refined_from_edges)  // the fitted grid places the finders better than their scans
    s.finder_centres = {m.map(3.5, 3.5), m.map(dim - 3.5, 3.5), m.map(3.5, dim - 3.5)};
  cv::Point2f reading = ct.posture.tr_c - ct.posture.tl_c;
  if (d.mirrored) {  // the symbol's own top-right is where we assumed bottom-left
    std::swap(s.corners[1], s.corners[3]);
    std::swap(s.finder_centres[1], s.finder_centres[2]);
    reading = ct.posture.bl_c - ct.posture.tl_c;
  }
  s.orientation_deg = std::atan2(reading.y, reading.x) * 180.0 / M_PI;
  return s;
}

}  // namespace waymark::vision
