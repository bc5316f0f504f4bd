// Each stage of the wall-target method on small synthetic inputs with known answers.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "testkit/qr_render.h"
#include "vision/binarize.h"
#include "vision/correction.h"
#include "vision/finder_scan.h"
#include "vision/posture.h"
#include "vision/qr_pipeline.h"
#include "vision/sampling.h"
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
    for (int k = 0; k < 3; ++k) hit = hit || cv::norm(f.candidates[k].centre - w) < 1.0;
    EXPECT_TRUE(hit) << w;
  }
  EXPECT_NEAR(f.candidates[0].module_px, 5.0, 0.3);
}

TEST(Posture, LargestAngleIsTopLeftAndCrossProductOrdersTheOthers) {
  std::vector<FinderCandidate> c(3);
  // A code rotated by 90° clockwise on screen: TL at top-right of the image.
  c[0].centre = {92, 20};  // TL
  c[1].centre = {92, 92};  // TR (reading direction points down)
  c[2].centre = {20, 20};  // BL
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

// A small symbol rotated by `ang` with `mod` px modules, module (0, 0) at `o`, rendered by
// area-averaging a fine raster into a 140 px square; `truth` maps module coordinates to pixels.
struct SmallSymbol {
  cv::Mat gray;
  double mod, ang;
  cv::Point2d o;
  cv::Point2f truth(double mx, double my) const {
    return cv::Point2f(static_cast<float>(o.x + mod * (std::cos(ang) * mx - std::sin(ang) * my)),
                       static_cast<float>(o.y + mod * (std::sin(ang) * mx + std::cos(ang) * my)));
  }
};

SmallSymbol renderSmall(const qr::BitMatrix& m, double mod, double ang_deg, cv::Point2d o) {
  SmallSymbol s{{}, mod, ang_deg * M_PI / 180, o};
  const int S = 8;
  cv::Mat fine(140 * S, 140 * S, CV_8UC1, cv::Scalar(230));
  for (int y = 0; y < fine.rows; ++y)
    for (int x = 0; x < fine.cols; ++x) {
      const double px = (x + 0.5) / S - o.x, py = (y + 0.5) / S - o.y;
      const double mx = (std::cos(s.ang) * px + std::sin(s.ang) * py) / mod,
                   my = (-std::sin(s.ang) * px + std::cos(s.ang) * py) / mod;
      const int ix = static_cast<int>(std::floor(mx)), iy = static_cast<int>(std::floor(my));
      if (ix >= 0 && iy >= 0 && ix < m.dim() && iy < m.dim() && m.get(ix, iy))
        fine.at<uint8_t>(y, x) = 25;
    }
  cv::resize(fine, s.gray, cv::Size(140, 140), 0, 0, cv::INTER_AREA);
  return s;
}

TEST(Posture, StrongPerspectiveAlsoTriesTheSecondVertexAsTopLeft) {
  // A symbol tilted steeply (the near finder's modules twice the far one's): the top-left
  // finder's angle is no longer the largest, so the vertex facing the second-longest side is
  // offered too (the geometry of a real photo the largest-angle rule misread).
  std::vector<FinderCandidate> c(3);
  c[0].centre = {192.8f, 168};
  c[0].module_px = 10.65f;
  c[1].centre = {49.3f, 114.7f};
  c[1].module_px = 8.41f;
  c[2].centre = {123.8f, 32.5f};
  c[2].module_px = 5.37f;
  for (auto& x : c) x.hits_h = x.hits_v = 8;
  const PostureOutput p = findPostures(c, PostureParams{});
  bool left_is_top_left = false;
  for (const CodePosture& cp : p.codes) left_is_top_left = left_is_top_left || cp.tl == 1;
  EXPECT_TRUE(left_is_top_left);
  ASSERT_FALSE(p.codes.empty());
  EXPECT_EQ(p.codes[0].tl, 2);  // the largest angle still comes first
}

TEST(Correction, AffineGridRefinedFromModuleEdgesLandsOnTheSymbol) {
  // A small symbol (2.5 px modules), rotated 20°, rendered by area-averaging a fine raster.
  const qr::BitMatrix m = testkit::encode("WM:12:-140:50", 1, qr::EcLevel::kQ);
  ASSERT_EQ(m.dim(), 21);
  const SmallSymbol sym = renderSmall(m, 2.5, 20, {60, 40});
  const cv::Mat& gray = sym.gray;
  auto truth = [&](double mx, double my) { return sym.truth(mx, my); };
  // The first grid is off: 1 % too large and shifted by 0.15 module, as three finder centres
  // measured a fraction of a pixel apart would leave it.
  CorrectionOutput c;
  c.dim = 21;
  const cv::Point2f t0 = truth(0, 0), ex = (truth(1, 0) - t0) * 1.01f,
                    ey = (truth(0, 1) - t0) * 1.01f;
  const cv::Point2f start = t0 + (ex + ey) * 0.15f;
  c.mapping =
      ModuleMapping::homography(cv::Matx33d(ex.x, ey.x, start.x, ex.y, ey.y, start.y, 0, 0, 1));
  c.from_finders_only = true;
  c.status = Status::ok();
  ASSERT_TRUE(refineAffineFromEdges(gray, m, c));
  EXPECT_TRUE(c.refined_from_edges);
  EXPECT_FALSE(c.from_finders_only);
  for (auto [mx, my] : {std::pair{0.0, 0.0}, {21.0, 0.0}, {21.0, 21.0}, {0.0, 21.0}, {3.5, 3.5}}) {
    const cv::Point2f a = c.mapping.map(mx, my), b = truth(mx, my);
    EXPECT_LT(std::hypot(a.x - b.x, a.y - b.y), 0.12) << mx << "," << my;
  }
  // Far off (4 % and half a module: the far corner 1.4 modules away) it converges or refuses,
  // never returns a wrong grid.
  CorrectionOutput far = c;
  const cv::Point2f fx = (truth(1, 0) - t0) * 1.04f, fy = (truth(0, 1) - t0) * 1.04f,
                    fs = t0 + (fx + fy) * 0.5f;
  far.mapping = ModuleMapping::homography(cv::Matx33d(fx.x, fy.x, fs.x, fx.y, fy.y, fs.y, 0, 0, 1));
  far.from_finders_only = true;
  if (refineAffineFromEdges(gray, m, far)) {
    const cv::Point2f a = far.mapping.map(21, 21), b = truth(21, 21);
    EXPECT_LT(std::hypot(a.x - b.x, a.y - b.y), 0.15);
  } else {
    EXPECT_TRUE(far.from_finders_only);
  }
  // A flat image has no edges: refused, the grid left alone.
  CorrectionOutput flat = c;
  EXPECT_FALSE(refineAffineFromEdges(cv::Mat(140, 140, CV_8UC1, cv::Scalar(128)), m, flat));
  EXPECT_EQ(flat.mapping.matrix(), c.mapping.matrix());
}

TEST(Sampling, GridMovedByContrastLandsOnASmallBlurredSymbol) {
  // 2 px modules under a blur of about a module, the grid through three finder centres measured
  // 0.4 px off each (the far modules then a fifth of a module off): the centres are moved to
  // where the module centres read clearest, without knowing the symbol.
  const qr::BitMatrix m = testkit::encode("WM:16:20:430", 1, qr::EcLevel::kQ);
  SmallSymbol sym = renderSmall(m, 2.0, -25, {50, 70});
  cv::GaussianBlur(sym.gray, sym.gray, cv::Size(0, 0), 0.9);
  auto grid = [&](cv::Point2f tl, cv::Point2f tr, cv::Point2f bl) {
    CorrectionOutput c;
    c.dim = 21;
    const cv::Point2f ex = (tr - tl) / 14.f, ey = (bl - tl) / 14.f, o = tl - 3.5f * (ex + ey);
    c.mapping = ModuleMapping::homography(cv::Matx33d(ex.x, ey.x, o.x, ex.y, ey.y, o.y, 0, 0, 1));
    c.from_finders_only = true;
    c.status = Status::ok();
    return c;
  };
  CorrectionOutput c = grid(sym.truth(3.5, 3.5) + cv::Point2f(0.4f, -0.3f),
                            sym.truth(17.5, 3.5) + cv::Point2f(-0.4f, 0.4f),
                            sym.truth(3.5, 17.5) + cv::Point2f(0.3f, 0.4f));
  auto worst = [&](const CorrectionOutput& g) {
    double w = 0;
    for (int y = 0; y < 21; ++y)
      for (int x = 0; x < 21; ++x) {
        const cv::Point2f a = g.mapping.map(x + 0.5, y + 0.5), b = sym.truth(x + 0.5, y + 0.5);
        w = std::max(w, static_cast<double>(std::hypot(a.x - b.x, a.y - b.y)));
      }
    return w;
  };
  const double before = worst(c);
  ASSERT_GT(before, 0.5);
  auto reads = [&](const CorrectionOutput& g) {
    const SamplingOutput s =
        thresholdGrayLevels(grayModuleLevels(sym.gray, g, RevisionOutput{}), 21, 0.5);
    return qr::decodeBitMatrix(s.bits);
  };
  EXPECT_FALSE(reads(c).status);  // as measured, the grid does not read the symbol
  ASSERT_TRUE(refineGridByContrast(sym.gray, c));
  EXPECT_LT(worst(c), 0.3) << "before " << before;
  const cv::Matx33d h = c.mapping.matrix();
  EXPECT_EQ(h(2, 0), 0.0);  // an affine grid stays affine
  EXPECT_EQ(h(2, 1), 0.0);
  // The grid moved reads the symbol: the gray levels at its module centres decode.
  const qr::QrDecodeResult d = reads(c);
  ASSERT_TRUE(d.status) << d.status.text();
  EXPECT_EQ(d.content.text, "WM:16:20:430");
  // A flat image gives nothing to climb: refused.
  CorrectionOutput flat = c;
  EXPECT_FALSE(refineGridByContrast(cv::Mat(140, 140, CV_8UC1, cv::Scalar(128)), flat));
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
