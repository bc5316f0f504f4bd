#include "vision/pass_order.h"

#include <sstream>

#include "vision/qr_pipeline.h"

namespace waymark::vision {

const PassOrder& defaultPassOrder() {
  static const PassOrder order{
      {{ThresholdPass::kAsSet, false},
       {ThresholdPass::kOtherThreshold, false},
       {ThresholdPass::kInverted, true}},
      {TripleRound::kMostHitCandidates, TripleRound::kAllCandidates, TripleRound::kInferredFinder}};
  return order;
}

namespace {

bool passEnabled(ThresholdPass t, const QrPipelineParams& p) {
  switch (t) {
    case ThresholdPass::kAsSet:
      return true;
    case ThresholdPass::kOtherThreshold:
      return p.retry.try_other_threshold && p.binarize.manual_threshold < 0;
    case ThresholdPass::kInverted:
      return p.retry.try_inverted;
  }
  return false;
}

const char* methodName(ThresholdMethod m) {
  switch (m) {
    case ThresholdMethod::kMean:
      return "mean";
    case ThresholdMethod::kOtsu:
      return "otsu";
    case ThresholdMethod::kAdaptive:
      return "adaptive";
  }
  return "?";
}

}  // namespace

std::vector<PassDescriptor> enabledPasses(const PassOrder& order, const QrPipelineParams& p) {
  std::vector<PassDescriptor> out;
  for (const PassDescriptor& d : order.passes)
    if (passEnabled(d.threshold, p)) out.push_back(d);
  return out;
}

bool roundEnabled(TripleRound r, const QrPipelineParams& p) {
  return r != TripleRound::kInferredFinder || p.retry.try_inferred_finder;
}

const char* thresholdPassName(ThresholdPass t) {
  switch (t) {
    case ThresholdPass::kAsSet:
      return "as_set";
    case ThresholdPass::kOtherThreshold:
      return "other_threshold";
    case ThresholdPass::kInverted:
      return "inverted";
  }
  return "?";
}

const char* tripleRoundName(TripleRound r) {
  switch (r) {
    case TripleRound::kMostHitCandidates:
      return "most_hit_candidates";
    case TripleRound::kAllCandidates:
      return "all_candidates";
    case TripleRound::kInferredFinder:
      return "inferred_finder";
  }
  return "?";
}

std::string passOrderText(const PassOrder& order, const QrPipelineParams& p) {
  std::ostringstream o;
  int n = 0;
  for (const PassDescriptor& d : order.passes) {
    const bool on = passEnabled(d.threshold, p);
    const ThresholdMethod m = d.threshold != ThresholdPass::kOtherThreshold ? p.binarize.method
                              : p.binarize.method == ThresholdMethod::kAdaptive
                                  ? ThresholdMethod::kOtsu
                                  : ThresholdMethod::kAdaptive;
    o << "pass " << (on ? std::to_string(++n) : std::string("-")) << ": "
      << thresholdPassName(d.threshold) << " ("
      << (p.binarize.manual_threshold >= 0 ? "manual" : methodName(m)) << ")";
    if (d.first_when_no_triple) o << ", first when pass 1 finds no triple";
    if (!on) o << ", off";
    o << "\n";
  }
  n = 0;
  for (TripleRound r : order.rounds) {
    const bool on = roundEnabled(r, p);
    o << "  round " << (on ? std::to_string(++n) : std::string("-")) << ": " << tripleRoundName(r);
    if (r == TripleRound::kInferredFinder) o << ", when nothing has decoded";
    if (!on) o << ", off";
    o << "\n";
  }
  if (p.retry.downscale_above_px > 0)
    o << "reduced copies first: each half the last while above " << p.retry.downscale_above_px
      << " px, the smallest first; as_set only, most-hit and all candidates\n";
  return o.str();
}

}  // namespace waymark::vision
