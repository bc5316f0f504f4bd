// The order in which the pipeline retries an image, as a value: which binary images it reads
// (threshold passes) and, within each, which rounds of finder triples it tries. The runner
// (qr_pipeline.cpp, pass_runner.cpp) follows it; RetryParams switch each step on or off, this says
// in which order the steps that are on come. Printed by `waymark-cli decode --passes`.
#pragma once

#include <string>
#include <vector>

namespace waymark::vision {

struct QrPipelineParams;

/// The binary image a pass reads its triples from.
enum class ThresholdPass {
  kAsSet,           // BinarizeParams as set
  kOtherThreshold,  // the other threshold family, adaptive ↔ Otsu (retry.try_other_threshold;
                    // never with a manual threshold)
  kInverted,        // as set, dark and light swapped: light-on-dark codes (retry.try_inverted)
};

/// A round of finder triples within a pass.
enum class TripleRound {
  /// The triples of the candidates with the most hits (finders cross many scan lines, the chance
  /// 1:1:3:1:1 runs of a symbol's data few): a sharp symbol of many modules has dozens of
  /// candidates, and all of them make 2,000 triples.
  kMostHitCandidates,
  /// The triples the other candidates make, when at least three are left outside the codes read
  /// and one of them is beyond the most-hit ones (another code's finders could be).
  kAllCandidates,
  /// Pairs of well-formed finders with the third placed where a square symbol puts it (a logo or
  /// a texture breaks one finder), plain readings only, when nothing has decoded
  /// (retry.try_inferred_finder; never on a reduced copy).
  kInferredFinder,
};

struct PassDescriptor {
  ThresholdPass threshold = ThresholdPass::kAsSet;
  /// When the first pass finds no finder triple at all, the later passes marked so go before the
  /// others (the symbol is then more likely light on dark: the inverted pass goes first).
  bool first_when_no_triple = false;
};

struct PassOrder {
  std::vector<PassDescriptor> passes;  // the first is read always; the later ones are fallbacks
  std::vector<TripleRound> rounds;     // in every pass, in this order
};

/// The order every reader uses unless told otherwise: as set, the other threshold, inverted (first
/// when the first pass finds no triple); in each pass the most-hit candidates, all candidates,
/// the inferred finder.
const PassOrder& defaultPassOrder();

/// The passes of `order` that `p` switches on, in order.
std::vector<PassDescriptor> enabledPasses(const PassOrder& order, const QrPipelineParams& p);
/// Whether `p` switches a round on (the inferred finder needs retry.try_inferred_finder).
bool roundEnabled(TripleRound r, const QrPipelineParams& p);

const char* thresholdPassName(ThresholdPass t);  // "as_set", "other_threshold", "inverted"
const char* tripleRoundName(TripleRound r);      // "most_hit_candidates", "all_candidates", …

/// The order as `p` runs it, one line per step, numbered, with the threshold each pass uses and
/// the setting that switches it (for `waymark-cli decode --passes` and for tuning).
std::string passOrderText(const PassOrder& order, const QrPipelineParams& p);

}  // namespace waymark::vision
