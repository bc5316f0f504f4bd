// Each stage of the wall-target method on small synthetic inputs with known answers.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "testkit/qr_render.h"
#include "vision/binarize.h"
#include "vision/correction.h"
#include "vision/finder_scan.h"
#include "vision/posture.h"
#include "vision/qr_pipeline.h"
#include "vision/symbol_render.h"

namespace waymark::vision {
namespace {

TEST(Binarize, MeanOtsuAndHistogram) {
  cv::Mat g(10, 10, CV_8UC1, cv::Scalar(200));
  g(cv::Rect(0, 0, 10, 3)).setTo(20);  // 30 dark pixels
  BinarizeParams p;
  p.method = ThresholdMethod::kMean;
  BinarizeOutput o = binarize(g, p);
  EXPECT_EQ(o.histogram[20], 30u);
  EXPECT_EQ(o.histogram[200], 70u);
  EXPECT_EQ(o.threshold, (30 * 20 + 70 * 200) / 100);
  EXPECT_EQ(cv::countNonZero(o.binary), 30);
  p.method = ThresholdMethod::kOtsu;
  o = binarize(g, p);
  EXPECT_GE(o.threshold, 20);
  EXPECT_LT(o.threshold, 200);
  EXPECT_EQ(cv::countNonZero(o.binary), 30);
  o = binarize(g, p, /*invert=*/true);
  EXPECT_EQ(cv::countNonZero(o.binary), 70);
  p.manual_threshold = 10;
  EXPECT_EQ(cv::countNonZero(binarize(g, p).binary), 0);
}

TEST(Binarize, AdaptiveSurvivesAStrongShadow) {
  // A checkerboard of 8 px cells under a gradient from bright to very dark: a global threshold
  // loses one side, the adaptive one keeps every cell.
  cv::Mat g(64, 256, CV_8UC1);
  for (int y = 0; y < g.rows; ++y)
    for (int x = 0; x < g.cols; ++x) {
      const bool dark = ((x / 8) + (y / 8)) % 2 == 0;
      const double light = 250 - 200.0 * x / g.cols;
      g.at<uint8_t>(y, x) = static_cast<uint8_t>(dark ? light * 0.35 : light);
    }
  BinarizeParams p;
  p.method = ThresholdMethod::kAdaptive;
  const BinarizeOutput o = binarize(g, p);
  int wrong = 0;
  for (int y = 0; y < g.rows; ++y)
    for (int x = 0; x < g.cols; ++x)
      wrong += (o.binary.at<uint8_t>(y, x) != 0) != (((x / 8) + (y / 8)) % 2 == 0);
  EXPECT_LT(wrong, g.total() / 100);
  p.method = ThresholdMethod::kMean;
  int wrong_mean = 0;
  const BinarizeOutput m = binarize(g, p);
  for (int y = 0; y < g.rows; ++y)
    for (int x = 0; x < g.cols; ++x)
      wrong_mean += (m.binary.at<uint8_t>(y, x) != 0) != (((x / 8) + (y / 8)) % 2 == 0);
  EXPECT_GT(wrong_mean, 10 * wrong + 100);
}

TEST(FinderScan, FindsThreeFindersAtTheirCentres) {
  const cv::Mat img = testkit::cleanImage("FINDERS", 5, 1);  // 21 modules + 4 quiet, 5 px
  BinarizeParams bp;
  const FinderScanOutput f = scanFinders(binarize(img, bp).binary, FinderScanParams{});
  ASSERT_GE(f.candidates.size(), 3u);
  // Centres at modules 3.5 and 17.5 (+4 quiet) × 5 px.
  const float a = (4 + 3.5f) * 5, b = (4 + 17.5f) * 5;
  const cv::Point2f want[3] = {{a, a}, {b, a}, {a, b}};
  for (const auto& w : want) {
    bool hit = false;
    for (int k = 0; k < 3; ++k)
      hit = hit || cv::norm(f.candidates[k].centre - w) < 1.0;
    EXPECT_TRUE(hit) << w;
  }
  EXPECT_NEAR(f.candidates[0].module_px, 5.0, 0.3);
}

TEST(Posture, LargestAngleIsTopLeftAndCrossProductOrdersTheOthers) {
  std::vector<FinderCandidate> c(3);
  // A code rotated by 90° clockwise on screen: TL at top-right of the image.
  c[0].centre = {92, 20};    // TL
  c[1].centre = {92, 92};    // TR (reading direction points down)
  c[2].centre = {20, 20};    // BL
  for (auto& x : c) {
    x.module_px = 4;
    x.hits_h = x.hits_v = 5;
  }
  const PostureOutput p = findPostures(c, PostureParams{});
  ASSERT_FALSE(p.codes.empty());
  EXPECT_EQ(p.codes[0].tl, 0);
  EXPECT_EQ(p.codes[0].tr, 1);
  EXPECT_EQ(p.codes[0].bl, 2);
  EXPECT_NEAR(p.codes[0].angle_deg, 90, 1e-6);
  EXPECT_NEAR(p.codes[0].orientation_deg, 90, 1e-4);
  EXPECT_EQ(p.codes[0].estimated_dim, 25);  // 72 px / 4 px + 7 = 25
}

TEST(Correction, BilinearMappingHitsTheFourCorners) {
  const std::array<cv::Point2f, 4> c = {cv::Point2f(10, 12), cv::Point2f(110, 8),
                                        cv::Point2f(120, 115), cv::Point2f(5, 100)};
  const ModuleMapping m = ModuleMapping::bilinear(c, 21);
  EXPECT_LT(cv::norm(m.map(0, 0) - c[0]), 1e-3);
  EXPECT_LT(cv::norm(m.map(21, 0) - c[1]), 1e-3);
  EXPECT_LT(cv::norm(m.map(21, 21) - c[2]), 1e-3);
  EXPECT_LT(cv::norm(m.map(0, 21) - c[3]), 1e-3);
}

TEST(Pipeline, TraceHoldsEveryStage) {
  const cv::Mat img = testkit::cleanImage("TRACE ME", 4, 2);
  const PipelineTrace t = runQrPipeline(img, QrPipelineParams{}, true);
  ASSERT_EQ(t.decoded.size(), 1u);
  EXPECT_EQ(t.decoded[0].text, "TRACE ME");
  ASSERT_FALSE(t.passes.empty());
  const PassTrace& p = t.passes[0];
  EXPECT_FALSE(p.binarize.binary.empty());
  EXPECT_GE(p.finders.hits.size(), 6u);
  ASSERT_FALSE(p.codes.empty());
  const CodeTrace& c = p.codes[0];
  EXPECT_TRUE(c.edges.status);
  EXPECT_FALSE(c.edges.top.points.empty());
  EXPECT_FALSE(c.correction.rectified.empty());
  EXPECT_EQ(c.correction.alignment_found.size(), 1u);
  EXPECT_TRUE(c.revision.x.applied);
  EXPECT_EQ(c.sampling.bits.dim(), 25);
  // Corners at the symbol's outer corners: quiet zone 4 modules × 4 px, side 25 × 4 px.
  const float a = 16, b = 16 + 100;
  EXPECT_LT(cv::norm(t.decoded[0].corners[0] - cv::Point2f(a, a)), 1.5);
  EXPECT_LT(cv::norm(t.decoded[0].corners[2] - cv::Point2f(b, b)), 1.5);
  EXPECT_NEAR(t.decoded[0].orientation_deg, 0, 1.0);
}

TEST(Pipeline, EmptyAndWrongTypeInputsFailWithAReason) {
  EXPECT_FALSE(runQrPipeline(cv::Mat(), QrPipelineParams{}).failure.empty());
  EXPECT_FALSE(runQrPipeline(cv::Mat(8, 8, CV_32F), QrPipelineParams{}).failure.empty());
  const cv::Mat blank(120, 160, CV_8UC1, cv::Scalar(128));
  const PipelineTrace t = runQrPipeline(blank, QrPipelineParams{});
  EXPECT_TRUE(t.decoded.empty());
  EXPECT_EQ(t.failure, "no finder patterns found");
}

}  // namespace
}  // namespace waymark::vision
