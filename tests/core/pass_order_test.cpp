// The pipeline's retry order as a value: the default order as text, and a changed order obeyed.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "testkit/qr_render.h"
#include "vision/pass_order.h"
#include "vision/qr_pipeline.h"
#include "vision/symbol_render.h"

namespace waymark::vision {
namespace {

TEST(PassOrder, TheDefaultOrderIsAsSetOtherThresholdInvertedWithThreeRounds) {
  const PassOrder& o = defaultPassOrder();
  ASSERT_EQ(o.passes.size(), 3u);
  EXPECT_EQ(o.passes[0].threshold, ThresholdPass::kAsSet);
  EXPECT_EQ(o.passes[1].threshold, ThresholdPass::kOtherThreshold);
  EXPECT_EQ(o.passes[2].threshold, ThresholdPass::kInverted);
  EXPECT_TRUE(o.passes[2].first_when_no_triple);
  EXPECT_FALSE(o.passes[0].first_when_no_triple || o.passes[1].first_when_no_triple);
  EXPECT_EQ(o.rounds,
            (std::vector<TripleRound>{TripleRound::kMostHitCandidates, TripleRound::kAllCandidates,
                                      TripleRound::kInferredFinder}));
  EXPECT_EQ(
      passOrderText(o, QrPipelineParams{}),
      "pass 1: as_set (adaptive)\n"
      "pass 2: other_threshold (otsu)\n"
      "pass 3: inverted (adaptive), first when pass 1 finds no triple\n"
      "  round 1: most_hit_candidates\n"
      "  round 2: all_candidates\n"
      "  round 3: inferred_finder, when nothing has decoded\n"
      "reduced copies first: each half the last while above 160000 px, the smallest first; as_set "
      "only, most-hit and all candidates\n");
  // The paper's settings switch the retries off: one pass, and the order says so.
  EXPECT_EQ(enabledPasses(o, paperParams()).size(), 1u);
  EXPECT_NE(passOrderText(o, paperParams())
                .find("pass -: inverted (mean), first when pass 1 finds no triple, off"),
            std::string::npos)
      << passOrderText(o, paperParams());
}

TEST(PassOrder, AChangedPassOrderIsObeyed) {
  const std::string text = "ORDER";
  const cv::Mat img = renderSymbol(testkit::encode(text, 2, qr::EcLevel::kM), 5, 4);
  const PipelineTrace plain = runQrPipeline(img, QrPipelineParams{});
  ASSERT_EQ(plain.decoded.size(), 1u) << plain.failure;
  ASSERT_EQ(plain.passes.size(), 1u);
  EXPECT_FALSE(plain.passes[0].inverted);
  // Inverted first: it reads nothing of a dark-on-light symbol, and the pass as set then does.
  PassOrder inverted_first = defaultPassOrder();
  std::swap(inverted_first.passes[0], inverted_first.passes[2]);
  const PipelineTrace t = runQrPipeline(img, QrPipelineParams{}, inverted_first);
  ASSERT_EQ(t.decoded.size(), 1u) << t.failure;
  EXPECT_EQ(t.decoded[0].text, text);
  ASSERT_GE(t.passes.size(), 2u);
  EXPECT_TRUE(t.passes[0].inverted);
  EXPECT_FALSE(t.passes.back().inverted);
  EXPECT_EQ(t.decoded_from[0].pass, t.passes.size() - 1);
  // No rounds: the passes run, no triple is tried, nothing decodes.
  PassOrder no_rounds = defaultPassOrder();
  no_rounds.rounds.clear();
  const PipelineTrace none = runQrPipeline(img, QrPipelineParams{}, no_rounds);
  EXPECT_TRUE(none.decoded.empty());
  ASSERT_FALSE(none.passes.empty());
  for (const PassTrace& p : none.passes) EXPECT_TRUE(p.codes.empty());
}

TEST(PassOrder, TheInvertedPassGoesFirstWhenThePassAsSetFindsNoTriple) {
  const cv::Mat img =
      renderSymbol(testkit::encode("LIGHT ON DARK", 2, qr::EcLevel::kM), 5, 4, 255, 0);
  const PipelineTrace t = runQrPipeline(img, QrPipelineParams{});
  ASSERT_EQ(t.decoded.size(), 1u) << t.failure;
  ASSERT_GE(t.passes.size(), 2u);
  EXPECT_TRUE(t.passes[0].postures.codes.empty());
  EXPECT_TRUE(t.passes[1].inverted);
  // Not so marked, the inverted pass keeps its place after the other threshold.
  PassOrder kept = defaultPassOrder();
  kept.passes[2].first_when_no_triple = false;
  const PipelineTrace k = runQrPipeline(img, QrPipelineParams{}, kept);
  ASSERT_EQ(k.decoded.size(), 1u) << k.failure;
  ASSERT_EQ(k.passes.size(), 3u);
  EXPECT_FALSE(k.passes[1].inverted);
  EXPECT_TRUE(k.passes[2].inverted);
}

}  // namespace
}  // namespace waymark::vision
