// The pipeline on synthetic images: every distortion named in the vision-core issue, measured
// with the defaults and with the paper's settings. The defaults must read every image; the paper's
// settings are only reported (the comparison table comes from the same images).
#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <set>

#include <opencv2/core.hpp>

#include "testkit/qr_render.h"
#include "vision/qr_pipeline.h"
#include "vision/symbol_render.h"

namespace waymark::vision {
namespace {

struct Case {
  const char* name;
  Distortion d;
  int module_px;
  int version;
};

std::vector<Case> cases() {
  std::vector<Case> c;
  for (int r = 0; r < 360; r += 15) {
    Distortion d;
    d.rotation_deg = r + 3;
    c.push_back({"rotation", d, 5, 2});
  }
  for (int t : {15, 30, 45}) {
    for (int axis : {0, 60, 135}) {
      Distortion d;
      d.tilt_deg = t;
      d.tilt_axis_deg = axis;
      d.rotation_deg = 10;
      c.push_back({"tilt", d, 6, 3});
    }
  }
  for (double s : {0.6, 1.0, 1.4}) {
    Distortion d;
    d.blur_sigma_px = s;
    c.push_back({"blur", d, 5, 4});
  }
  for (double n : {8.0, 16.0, 24.0}) {
    Distortion d;
    d.noise_sigma = n;
    d.seed = static_cast<uint64_t>(n);
    c.push_back({"noise", d, 5, 2});
  }
  for (double g : {0.4, 0.6, 0.75}) {
    Distortion d;
    d.light_gradient = g;
    c.push_back({"uneven light", d, 5, 3});
  }
  for (int v : {1, 2, 5}) {
    Distortion d;
    c.push_back({"2 px/module", d, 2, v});
  }
  {
    Distortion d;
    d.rotation_deg = 20;
    d.blur_sigma_px = 0.5;
    c.push_back({"2 px/module rotated", d, 3, 2});
  }
  return c;
}

TEST(SyntheticSet, DefaultsReadEveryImageAndThePaperIsMeasuredBeside) {
  std::map<std::string, std::pair<int, int>> ours, paper;  // name → (ok, total)
  const QrPipelineParams defaults, paper_params = paperParams();
  int failures = 0;
  for (const Case& c : cases()) {
    const std::string text = "WAYMARK SYNTHETIC " + std::string(c.name);
    const qr::BitMatrix m = testkit::encode(text, c.version, qr::EcLevel::kM);
    const cv::Mat clean = renderSymbol(m, c.module_px, 4);
    const cv::Mat img = distort(clean, c.d);
    const auto a = runQrPipeline(img, defaults);
    const auto b = runQrPipeline(img, paper_params);
    const bool ok_a = a.decoded.size() == 1 && a.decoded[0].text == text;
    const bool ok_b = b.decoded.size() == 1 && b.decoded[0].text == text;
    ours[c.name].first += ok_a;
    ours[c.name].second++;
    paper[c.name].first += ok_b;
    paper[c.name].second++;
    if (!ok_a) {
      ++failures;
      ADD_FAILURE() << c.name << " rot " << c.d.rotation_deg << " tilt " << c.d.tilt_deg << " blur "
                    << c.d.blur_sigma_px << " noise " << c.d.noise_sigma << ": " << a.failure;
    }
  }
  std::printf("%-22s %10s %10s\n", "distortion", "defaults", "paper");
  for (const auto& [name, r] : ours)
    std::printf("%-22s %5d/%-4d %5d/%-4d\n", name.c_str(), r.first, r.second, paper[name].first,
                paper[name].second);
  EXPECT_EQ(failures, 0);
}

TEST(SyntheticSet, SeveralCodesInOneImage) {
  // A ceiling view holds 2–4 codes.
  cv::Mat canvas(480, 640, CV_8UC1, cv::Scalar(255));
  const char* texts[4] = {"WM:1:0:0", "WM:2:140:0", "WM:3:0:140", "WM:4:140:140"};
  for (int i = 0; i < 4; ++i) {
    const cv::Mat sym = renderSymbol(testkit::encode(texts[i], 1, qr::EcLevel::kM), 4, 2);
    Distortion d;
    d.rotation_deg = 30 + 40 * i;
    const cv::Mat r = distort(sym, d);
    const int x = 40 + (i % 2) * 320, y = 20 + (i / 2) * 240;
    cv::Mat roi = canvas(cv::Rect(x, y, r.cols, r.rows));
    cv::min(roi, r, roi);
  }
  const auto t = runQrPipeline(canvas, QrPipelineParams{});
  std::set<std::string> got;
  for (const auto& s : t.decoded) got.insert(s.text);
  for (const char* want : texts) EXPECT_TRUE(got.count(want)) << want;
  EXPECT_EQ(t.decoded.size(), 4u);
}

TEST(SyntheticSet, InvertedCodeIsFound) {
  const qr::BitMatrix m = testkit::encode("LIGHT ON DARK", 2, qr::EcLevel::kM);
  const cv::Mat img = renderSymbol(m, 5, 4, 255, 0);
  const auto t = runQrPipeline(img, QrPipelineParams{});
  ASSERT_EQ(t.decoded.size(), 1u) << t.failure;
  EXPECT_EQ(t.decoded[0].text, "LIGHT ON DARK");
}

TEST(SyntheticSet, ASymbolWithOneFinderBrokenIsReadFromTheOtherTwo) {
  // The top-right finder's light ring painted dark (a logo, a photo texture): no line through it
  // runs 1:1:3:1:1, so only two finders are found. The third is inferred from them.
  const std::string text = "TWO FINDERS AND A BLOT";
  qr::BitMatrix m = testkit::encode(text, 3, qr::EcLevel::kM);
  const int dim = m.dim();
  for (int y = 1; y <= 5; ++y)
    for (int x = dim - 6; x <= dim - 2; ++x) m.set(x, y, true);
  const cv::Mat img = renderSymbol(m, 5, 4);
  const auto t = runQrPipeline(img, QrPipelineParams{});
  ASSERT_EQ(t.decoded.size(), 1u) << t.failure;
  EXPECT_EQ(t.decoded[0].text, text);
  // The finder really is gone: no candidate with hits of its own is there.
  int found_near_tr = 0;
  const cv::Point2f tr((4 + dim - 3.5f) * 5, (4 + 3.5f) * 5);
  for (const auto& c : t.passes[0].finders.candidates)
    found_near_tr += c.hits_h > 0 && cv::norm(c.centre - tr) < 10;
  EXPECT_EQ(found_near_tr, 0);
}

TEST(SyntheticSet, OrientationFollowsTheRotation) {
  const qr::BitMatrix m = testkit::encode("ORIENTATION", 2, qr::EcLevel::kM);
  for (int r : {0, 30, 90, 135, 200, 300}) {
    Distortion d;
    d.rotation_deg = r;
    const auto t = runQrPipeline(distort(renderSymbol(m, 5, 4), d), QrPipelineParams{});
    ASSERT_EQ(t.decoded.size(), 1u) << r;
    double diff = t.decoded[0].orientation_deg - r;
    while (diff > 180) diff -= 360;
    while (diff < -180) diff += 360;
    EXPECT_NEAR(diff, 0, 1.0) << r;
  }
}

// Issue 29's rotation sweep: a ceiling code turned in 1° steps through 360° in frames of the
// three camera sizes (the modules grow with the frame behind the same lens). A finder's module,
// measured along the image's rows, is about 1.3× too long on a code turned 45°, and a posture
// that kept it looked for the timing pattern a module off its row: a band of about 20° around
// every diagonal failed (before the fix 62, 71 and 59 of these 720 cases at the three sizes).
TEST(SyntheticSet, ACodeIsReadAtEveryAngleInOneDegreeStepsAtEveryFrameSize) {
  // Version 1 (the landmarks' size) and 4.
  const qr::BitMatrix v1 = testkit::encode("WM:7:160:150:0:12", 1, qr::EcLevel::kM);
  const qr::BitMatrix v4 = testkit::encode("WM:7:160:150:0:12", 4, qr::EcLevel::kM);
  struct Size {
    int w, h, module_px;
  };
  for (const Size sz : {Size{640, 480, 3}, Size{1280, 960, 5}, Size{1920, 1080, 8}}) {
    std::vector<int> failed;
    for (int i = 0; i < 720; ++i) {
      const int r = i % 360;
      const qr::BitMatrix& m = i < 360 ? v1 : v4;
      Distortion d;
      d.rotation_deg = r;
      d.blur_sigma_px = 0.6;
      const cv::Mat code = distort(renderSymbol(m, sz.module_px, 4, 40, 200), d);
      cv::Mat frame(sz.h, sz.w, CV_8U, cv::Scalar(120));
      code.copyTo(frame(cv::Rect(sz.w / 3, sz.h / 4, code.cols, code.rows)));
      if (runQrPipeline(frame, QrPipelineParams{}).decoded.empty()) failed.push_back(i);
    }
    std::string which;
    for (int i : failed) which += (i < 360 ? "v1 " : "v4 ") + std::to_string(i % 360) + "° ";
    EXPECT_TRUE(failed.empty()) << sz.w << "x" << sz.h << ": " << failed.size()
                                << " angles not read: " << which;
  }
}

TEST(SyntheticSet, LargeVersionsWithVersionInformation) {
  for (int v : {7, 15, 25, 40}) {
    const qr::BitMatrix m = testkit::encode(std::string(10 * v, 'x'), v, qr::EcLevel::kL);
    const cv::Mat img = renderSymbol(m, 3, 4);
    const auto t = runQrPipeline(img, QrPipelineParams{});
    ASSERT_EQ(t.decoded.size(), 1u) << "v" << v << ": " << t.failure;
    EXPECT_EQ(t.decoded[0].version, v);
  }
}

}  // namespace
}  // namespace waymark::vision

namespace waymark::vision {
namespace {

TEST(CleanRenders, EveryVersionAndLevelWithEveryMaskDecodesFromTheImage) {
  // 40 versions × 4 levels; the mask cycles so that every level meets all 8 masks.
  int ok = 0, total = 0;
  for (int v = 1; v <= 40; ++v)
    for (int l = 0; l < 4; ++l) {
      const int mask = (v + l) % 8;
      const std::string text = "V" + std::to_string(v) + "-" + std::to_string(l);  // fits 1-H
      const qr::BitMatrix m =
          testkit::encode(text, v, static_cast<qr::EcLevel>(l), mask, dev::QrInputMode::kByte);
      const auto t = runQrPipeline(renderSymbol(m, v < 20 ? 3 : 2, 4), QrPipelineParams{});
      ++total;
      const bool good = t.decoded.size() == 1 && t.decoded[0].text == text &&
                        t.decoded[0].version == v && t.decoded[0].mask == mask;
      ok += good;
      EXPECT_TRUE(good) << "v" << v << " level " << l << " mask " << mask << ": " << t.failure;
    }
  EXPECT_EQ(ok, total);
}

TEST(CleanRenders, MirroredImageIsReadAndFlagged) {
  const qr::BitMatrix m = testkit::encode("SEEN FROM BEHIND", 2, qr::EcLevel::kM);
  cv::Mat img = renderSymbol(m, 4, 4), flipped;
  cv::flip(img, flipped, 1);
  const auto t = runQrPipeline(flipped, QrPipelineParams{});
  ASSERT_EQ(t.decoded.size(), 1u) << t.failure;
  EXPECT_EQ(t.decoded[0].text, "SEEN FROM BEHIND");
  EXPECT_TRUE(t.decoded[0].mirrored);
}

}  // namespace
}  // namespace waymark::vision

namespace waymark::vision {
namespace {

// A v2 symbol with `module_px` modules pasted into a 640x480 frame (more pixels than the
// half-size threshold), or a larger one.
cv::Mat largeFrame(const std::string& text, int module_px, cv::Size size = {640, 480}) {
  cv::Mat canvas(size, CV_8UC1, cv::Scalar(235));
  const cv::Mat sym = renderSymbol(testkit::encode(text, 2, qr::EcLevel::kM), module_px, 4);
  Distortion d;
  d.rotation_deg = 17;
  d.blur_sigma_px = 0.6;
  const cv::Mat r = distort(sym, d);
  cv::Mat roi = canvas(cv::Rect(131, 57, r.cols, r.rows));
  cv::min(roi, r, roi);
  return canvas;
}

// Reads `img` with the defaults, which must take it from the copy `scale` times smaller, and
// with the pose's settings, which read the image itself; the copy's corners come back in the
// image's pixels, within `corner_px` of the full-size reading's.
PipelineTrace readFromCopy(const cv::Mat& img, const std::string& text, double scale,
                           double corner_px) {
  const PipelineTrace copy = runQrPipeline(img, QrPipelineParams{});
  const PipelineTrace full = runQrPipeline(img, forPose(QrPipelineParams{}));
  EXPECT_EQ(full.pass_scale, 1);  // the pose's settings read the image itself
  if (copy.decoded.size() != 1u || full.decoded.size() != 1u) {
    ADD_FAILURE() << copy.failure << " / " << full.failure;
    return copy;
  }
  EXPECT_EQ(copy.decoded[0].text, text);
  EXPECT_EQ(copy.pass_scale, scale);
  EXPECT_EQ(copy.passes.front().binarize.binary.cols, static_cast<int>(img.cols / scale));
  EXPECT_EQ(full.passes.front().binarize.binary.cols, img.cols);
  for (int k = 0; k < 4; ++k)
    EXPECT_LT(cv::norm(copy.decoded[0].corners[k] - full.decoded[0].corners[k]), corner_px) << k;
  for (int k = 0; k < 3; ++k)
    EXPECT_LT(cv::norm(copy.decoded[0].finder_centres[k] - full.decoded[0].finder_centres[k]),
              corner_px)
        << k;
  return copy;
}

TEST(HalfSize, ALargeImageIsReadFromTheHalfSizeCopyWithItsGeometryInImagePixels) {
  const cv::Mat img = largeFrame("READ AT HALF SIZE", 8);
  ASSERT_GT(img.total(), static_cast<size_t>(QrPipelineParams{}.retry.downscale_above_px));
  readFromCopy(img, "READ AT HALF SIZE", 2, 2.5);
  // The paper's method reads the image as it is.
  EXPECT_EQ(runQrPipeline(img, paperParams()).pass_scale, 1);
}

TEST(HalfSize, A1280x960ImageIsReadFromItsQuarterSizeCopyWhenItsModulesAreLargeEnough) {
  readFromCopy(largeFrame("READ AT QUARTER SIZE", 16, {1280, 960}), "READ AT QUARTER SIZE", 4, 5.0);
  // Modules of 5 px are 1.25 px in the quarter-size copy, which reads nothing: the half-size
  // one reads them.
  readFromCopy(largeFrame("READ AT HALF SIZE", 5, {1280, 960}), "READ AT HALF SIZE", 2, 2.5);
}

TEST(HalfSize, ModulesTooSmallForTheCopyAreReadFromTheImage) {
  const cv::Mat img = largeFrame("TWO PIXEL MODULES", 2);
  const PipelineTrace t = runQrPipeline(img, QrPipelineParams{});
  ASSERT_EQ(t.decoded.size(), 1u) << t.failure;
  EXPECT_EQ(t.decoded[0].text, "TWO PIXEL MODULES");
  EXPECT_EQ(t.pass_scale, 1);
  EXPECT_GT(t.half_size_ms, 0);  // the copy was tried first, and read nothing
  EXPECT_GE(t.total_ms, t.half_size_ms);
}

}  // namespace
}  // namespace waymark::vision
