#include "vision/pass_runner.h"

#include <algorithm>
#include <cmath>

#include "vision/geometry.h"
#include "vision/triple_reading.h"

namespace waymark::vision {

namespace {

bool insideQuad(const std::array<cv::Point2f, 4>& q, cv::Point2f p) {
  int sign = 0;
  for (int i = 0; i < 4; ++i) {
    const cv::Point2f a = q[i], b = q[(i + 1) % 4];
    const float c = (b - a).cross(p - a);
    const int s = c > 0 ? 1 : c < 0 ? -1 : 0;
    if (s == 0) continue;
    if (sign == 0)
      sign = s;
    else if (s != sign)
      return false;
  }
  return true;
}

// A triple that gets its retries at first try, before any other triple's plain readings: one
// that scores as this square and even (the real photos' and ceiling frames' real symbols needing
// retries score 0.27–0.75; the chance triples tried before a real one, 1.19–5.3, and those made
// of two finders of a blurred ceiling code and a third point, 1.3–1.9), or one whose plain
// reading got this share of the fixed modules right (real: 86–100 %; chance triples: 47–67 %,
// and up to 86 % for the ceiling ones, whose two real finders are most of a small code's fixed
// modules).
constexpr double kClearScore = 1.0;
// Candidates (most hits first) whose triples are tried before the rest's.
constexpr int kFirstCandidates = 12;
constexpr double kRealSymbolAgreement = 0.9;

double agreement(const CodeTrace& ct) {
  return ct.sampling.bits.dim() >= 21 ? qr::functionPatternAgreement(ct.sampling.bits) : 0.0;
}

BinarizeParams passBinarize(const QrPipelineParams& p, const PassDescriptor& d) {
  BinarizeParams b = p.binarize;
  if (d.threshold == ThresholdPass::kOtherThreshold)
    b.method = p.binarize.method == ThresholdMethod::kAdaptive ? ThresholdMethod::kOtsu
                                                               : ThresholdMethod::kAdaptive;
  return b;
}

PostureParams firstPostureParams(const QrPipelineParams& p) {
  PostureParams first = p.posture;
  first.max_candidates = std::min(p.posture.max_candidates, kFirstCandidates);
  return first;
}

}  // namespace

// ---- A pass's binary image, finders and first postures ------------------------------------------

PassTrace startPass(const cv::Mat& gray, const QrPipelineParams& p, const PassDescriptor& d,
                    PipelineTrace& trace, bool want_images) {
  const BinarizeParams b = passBinarize(p, d);
  PassTrace pass;
  pass.method = b.method;
  pass.inverted = d.threshold == ThresholdPass::kInverted;
  auto t0 = Clock::now();
  if (pass.inverted && b.method == ThresholdMethod::kAdaptive && b.manual_threshold < 0 &&
      !trace.passes.empty() && !trace.passes[0].inverted &&
      trace.passes[0].method == ThresholdMethod::kAdaptive) {
    // The adaptive threshold compares every pixel with its block's threshold, so the inverse
    // with the same settings is the first pass's image, dark and light swapped.
    pass.binarize = trace.passes[0].binarize;
    pass.binarize.binary = cv::Mat();
    cv::bitwise_not(trace.passes[0].binarize.binary, pass.binarize.binary);
  } else {
    pass.binarize = binarize(gray, b, pass.inverted, want_images);
  }
  pass.times.binarize_ms = msSince(t0);
  t0 = Clock::now();
  pass.finders = scanFinders(pass.binarize.binary, p.finder);
  pass.times.finder_ms = msSince(t0);
  // Postures first among the candidates with the most hits (TripleRound::kMostHitCandidates);
  // the rest join only when some of them are left outside the codes read.
  const auto& cands = pass.finders.candidates;
  t0 = Clock::now();
  pass.postures = findPostures(cands, firstPostureParams(p));
  pass.times.posture_ms = msSince(t0);
  if (cands.size() < 3 && trace.failure.empty())
    trace.failure =
        cands.empty() ? "no finder patterns found" : "fewer than three finder patterns found";
  return pass;
}

// ---- The rounds ---------------------------------------------------------------------------------

PassRunner::PassRunner(const cv::Mat& gray, const QrPipelineParams& p, const ReadLimits& limits,
                       size_t pass_index, PassTrace& pass, PipelineTrace& trace, ImageState& image)
    : gray_(gray),
      p_(p),
      limits_(limits),
      pass_index_(pass_index),
      pass_(pass),
      trace_(trace),
      image_(image),
      first_posture_(firstPostureParams(p)),
      plain_(p),
      n_all_(std::min(static_cast<int>(pass.finders.candidates.size()), p.posture.max_candidates)),
      used_(pass.finders.candidates.size(), false) {
  plain_.retry.try_gray_sampling = false;
  plain_.retry.try_finder_affine = false;
  plain_.retry.try_neighbour_versions = false;
}

bool PassRunner::run(TripleRound r) {
  switch (r) {
    case TripleRound::kMostHitCandidates:
      return tryPostures(0, false);
    case TripleRound::kAllCandidates:
      return allCandidates();
    case TripleRound::kInferredFinder:
      inferredFinder();
      return true;
  }
  return true;
}

// Whether a triple's timing patterns are there (computed once, when first asked). The
// neighbours' triples of a picture of many codes (allCandidates beyond kExhaustiveCandidates)
// need timing patterns along both legs: its codes stand in rows and columns, so finders of three
// codes make square, even triangles too, but with quiet zones where a symbol's timing pattern would
// run.
bool PassRunner::timingOk(size_t k) {
  if (timing_[k] < 0)
    timing_[k] =
        timingShare(pass_.binarize.binary, pass_.postures.codes[k], k >= neighbours_from_) >= 0.5;
  return timing_[k] == 1;
}

bool PassRunner::insideFound(cv::Point2f c) const {
  for (const auto& q : image_.found_quads)
    if (insideQuad(q, c)) return true;
  return false;
}

bool PassRunner::ruledOut(const CodePosture& cp) const {
  return used_[cp.tl] || used_[cp.tr] || used_[cp.bl] || insideFound(cp.tl_c) ||
         insideFound(cp.tr_c) || insideFound(cp.bl_c);
}

bool PassRunner::budgetLeft() const {
  return tried_ < passBudget() && image_.total_tried < imageBudget() && !image_.outOfTime();
}

// The triples that may read nothing: a picture that has given codes is searched further, two
// more for each (a page of many codes has as many chance triples among its neighbours).
int PassRunner::passBudget() const {
  return p_.retry.max_triples + 2 * static_cast<int>(trace_.decoded.size());
}

int PassRunner::imageBudget() const {
  return p_.retry.max_total_triples + 2 * static_cast<int>(trace_.decoded.size());
}

bool PassRunner::enoughCodes() const {
  return p_.posture.max_codes > 0 &&
         static_cast<int>(trace_.decoded.size()) >= p_.posture.max_codes;
}

// A triple's last attempt: its code, or why it failed. A symbol of a model we do not decode
// retires its finders and its area as a code does: nothing inside it is a code.
void PassRunner::settle(CodeTrace& ct, size_t index) {
  if (ct.decode.status && p_.correction.fit_decoded_grid) fitDecodedGrid(gray_, ct);
  if (ct.decode.status || unsupported(ct)) {
    used_[ct.posture.tl] = used_[ct.posture.tr] = used_[ct.posture.bl] = true;
    image_.found_quads.push_back(gridCorners(ct.correction));
  }
  if (ct.decode.status) {
    // A triple that reads a code is not what the budgets bound (see RetryParams).
    --tried_;
    --image_.total_tried;
    trace_.decoded.push_back(toSymbol(ct));
    trace_.decoded_from.push_back({pass_index_, index});
  } else {
    image_.unfinished = image_.unfinished || ct.decode.status.code() == StatusCode::kCorrupt;
    if (trace_.failure.empty() || trace_.failure.rfind("no finder triple", 0) == 0)
      trace_.failure = ct.decode.status.text();
  }
}

void PassRunner::retryNow(size_t i, const QrPipelineParams& with) {
  CodeTrace& ct = pass_.codes[i];
  const int plain_readings = ct.readings;
  ct = tryTriple(pass_.binarize.binary, gray_, ct.posture, with, pass_.times);
  ct.readings += plain_readings;
}

// Retries a plain reading at once (false) or puts it off (true).
bool PassRunner::retryLater(size_t i) {
  if (agreement(pass_.codes[i]) >= kRealSymbolAgreement) {
    retryNow(i, p_);
    return false;
  }
  retry_.push_back(i);
  return true;
}

// A triple that is clearly a symbol (kClearScore) is read with every retry at once. Any other
// first gets only the plain readings of its binary image (a few tens of µs); the retries (gray
// levels, shifted and refitted grids, the finder-centre grid, neighbouring sizes: up to twenty
// readings) then go at once to a grid that read as a real symbol (kRealSymbolAgreement), and
// to the rest only when every triple has had its plain readings, and then not to a grid whose
// fixed modules read mostly wrong (under min_pattern_agreement): a triple that is neither
// square and even nor on a symbol's modules is a chance one. A chance triple tried before the
// real one then costs one reading, not twenty. (Over the real photos, the ceiling frames at
// every size and the test suite, the retries of such grids read nothing: every code read came
// from a grid whose plain reading got 86 % of the fixed modules right, or from a clear triple.)
//
// Tries postures[from …] best first, then the retries put off; false when a reduced copy's
// reading has become unusable.
bool PassRunner::tryPostures(size_t from, bool plain_only) {
  const auto& postures = pass_.postures.codes;
  const bool plain_first = p_.retry.try_gray_sampling;
  timing_.resize(postures.size(), -1);
  retry_.clear();
  for (size_t k = from; k < postures.size(); ++k) {
    const CodePosture& cp = postures[k];
    if (enoughCodes() || tried_ >= passBudget()) break;
    if (image_.outOfTime()) {
      trace_.failure = trace_.failure.empty() ? "time budget spent" : trace_.failure;
      trace_.triples_left = true;
      break;
    }
    if (ruledOut(cp) || !timingOk(k)) continue;
    if (cp.score > limits_.max_score) {
      trace_.triples_left = true;
      if (limits_.all_or_nothing) break;
      continue;
    }
    if (image_.total_tried >= imageBudget()) {
      trace_.failure = trace_.failure.empty() ? "triple budget spent" : trace_.failure;
      trace_.triples_left = true;
      break;
    }
    ++tried_;
    ++image_.total_tried;
    const bool at_once = !plain_only && (!plain_first || cp.score <= kClearScore);
    pass_.codes.push_back(
        tryTriple(pass_.binarize.binary, gray_, cp, at_once ? p_ : plain_, pass_.times));
    const size_t i = pass_.codes.size() - 1;
    if (at_once || plain_only || pass_.codes[i].decode.status || unsupported(pass_.codes[i]) ||
        !retryLater(i))
      settle(pass_.codes[i], i);
    if (limits_.all_or_nothing && (image_.unfinished || trace_.triples_left)) return false;
  }
  retryPutOff();
  return true;
}

void PassRunner::retryPutOff() {
  for (size_t i : retry_) {
    if (enoughCodes() || image_.outOfTime()) break;
    if (ruledOut(pass_.codes[i].posture)) continue;
    if (agreement(pass_.codes[i]) >= p_.retry.min_pattern_agreement) retryNow(i, p_);
    settle(pass_.codes[i], i);
  }
}

// The triples of the candidates beyond the most-hit ones, when at least three candidates are left
// outside the codes read and one of them is beyond the most-hit ones.
bool PassRunner::allCandidates() {
  if (n_all_ <= first_posture_.max_candidates || enoughCodes() || !budgetLeft()) return true;
  const auto& cands = pass_.finders.candidates;
  int free = 0;
  bool beyond = false;
  for (int c = 0; c < n_all_; ++c)
    if (!used_[c] && !insideFound(cands[c].centre)) {
      ++free;
      beyond = beyond || c >= first_posture_.max_candidates;
    }
  if (free < 3 || !beyond) return true;
  const auto t0 = Clock::now();
  const PostureOutput all = findPostures(cands, p_.posture);
  const size_t from = pass_.postures.codes.size();
  if (n_all_ > kExhaustiveCandidates) neighbours_from_ = from;
  for (const CodePosture& cp : all.codes)
    if (std::max({cp.tl, cp.tr, cp.bl}) >= first_posture_.max_candidates)
      pass_.postures.codes.push_back(cp);
  pass_.times.posture_ms += msSince(t0);
  return tryPostures(from, false);
}

// A symbol whose texture or logo breaks one finder (no 1:1:3:1:1 runs cross it) still shows
// two. When nothing has decoded, each pair of well-formed finders of one size (their cores
// crossed by two rows per module of their size at least) stands for the third where a square
// symbol would put it, unless a candidate is there already: at a right angle from either
// end, the pair a leg, or across the pair, the pair a diagonal. Such a triple needs timing
// patterns along both legs (one leg's could be the pair's own), and gets the plain readings
// only: a broken finder's symbol is sharp elsewhere, and an unreadable symbol's own finders,
// paired, would otherwise buy every retry again; nor is a pair that made a convincing
// triple tried so again. The reduced copies leave this to the full image.
void PassRunner::inferredFinder() {
  if (!p_.retry.try_inferred_finder || !trace_.decoded.empty() || limits_.all_or_nothing ||
      !budgetLeft())
    return;
  const auto& cands = pass_.finders.candidates;
  std::vector<int> strong;
  for (int c = 0; c < n_all_; ++c)
    if (!used_[c] && !insideFound(cands[c].centre) && cands[c].hits_h >= 2 * cands[c].module_px)
      strong.push_back(c);
  const cv::Rect2f inside(0, 0, static_cast<float>(gray_.cols), static_cast<float>(gray_.rows));
  const size_t from = pass_.postures.codes.size();
  for (size_t i = 0; i < strong.size(); ++i)
    for (size_t j = i + 1; j < strong.size(); ++j)
      if (!triedTogether(strong[i], strong[j])) inferThirds(strong[i], strong[j], inside);
  std::stable_sort(pass_.postures.codes.begin() + static_cast<long>(from),
                   pass_.postures.codes.end(),
                   [](const CodePosture& x, const CodePosture& y) { return x.score < y.score; });
  if (pass_.postures.codes.size() > from) tryPostures(from, true);
}

// A pair that made a convincing triple with a third it has was tried as a symbol already.
bool PassRunner::triedTogether(int x, int y) const {
  for (const CodeTrace& ct : pass_.codes) {
    const CodePosture& cp = ct.posture;
    const int n =
        (cp.tl == x || cp.tr == x || cp.bl == x) + (cp.tl == y || cp.tr == y || cp.bl == y);
    if (n == 2 && cp.score <= kConvincingScore) return true;
  }
  return false;
}

// The triples a pair of candidates makes with each place a square symbol could put its third
// finder; kept (with the third as a new candidate) when their timing patterns are there.
void PassRunner::inferThirds(int ia, int ib, const cv::Rect2f& inside) {
  auto& cands = pass_.finders.candidates;
  const FinderCandidate a = cands[ia], b = cands[ib];
  if (std::max(a.module_px, b.module_px) > 1.25f * std::min(a.module_px, b.module_px)) return;
  const cv::Point2f d = b.centre - a.centre, perp(-d.y, d.x), mid = (a.centre + b.centre) * 0.5f;
  for (const cv::Point2f third : {a.centre + perp, a.centre - perp, b.centre + perp,
                                  b.centre - perp, mid + perp * 0.5f, mid - perp * 0.5f}) {
    if (!inside.contains(third)) continue;
    const float near2 =
        std::pow(static_cast<float>(p_.finder.cluster_radius_modules) * a.module_px, 2.0f);
    bool taken = false;
    for (const FinderCandidate& c : cands) {
      const cv::Point2f e = c.centre - third;
      taken = taken || e.dot(e) <= near2;
    }
    if (taken) continue;
    FinderCandidate v;
    v.centre = third;
    v.module_px = (a.module_px + b.module_px) / 2;
    const std::vector<FinderCandidate> three = {a, b, v};
    const int index[3] = {ia, ib, static_cast<int>(cands.size())};
    bool kept = false;
    for (CodePosture cp : findPostures(three, p_.posture).codes) {
      if (timingShare(pass_.binarize.binary, cp, true) < 0.5) continue;
      cp.tl = index[cp.tl];
      cp.tr = index[cp.tr];
      cp.bl = index[cp.bl];
      pass_.postures.codes.push_back(cp);
      kept = true;
    }
    if (kept) {  // the candidate a kept triple refers to
      cands.push_back(v);
      used_.push_back(false);
    }
  }
}

}  // namespace waymark::vision
