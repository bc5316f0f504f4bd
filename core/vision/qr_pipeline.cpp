#include "vision/qr_pipeline.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "vision/geometry.h"
#include "vision/pass_runner.h"
#include "vision/triple_reading.h"

namespace waymark::vision {

const ParamGroup<RetryParams>& retryParamGroup() {
  using P = RetryParams;
  static const ParamGroup<P> g{
      "retry",
      "Retries",
      {paramField(&P::try_other_threshold, {"try_other_threshold", "Try other threshold", "bool", 0,
                                            1, 1, "Second pass with Otsu/adaptive if none found."}),
       paramField(&P::try_inverted, {"try_inverted", "Try inverted", "bool", 0, 1, 1,
                                     "Pass with dark and light swapped (light-on-dark codes)."}),
       paramField(&P::try_neighbour_versions, {"try_neighbour_versions", "Try +/-1 version", "bool",
                                               0, 1, 1, "Retry one version up and down (v<7)."}),
       paramField(&P::try_gray_sampling,
                  {"try_gray_sampling", "Try gray sampling", "bool", 0, 1, 1,
                   "When the binary grid fails, read module centres from the gray image."}),
       paramField(
           &P::try_finder_affine,
           {"try_finder_affine", "Try finder-centre grid", "bool", 0, 1, 1,
            "If the edge-based grid fails (v < 7), try the affine grid of the finder centres."}),
       paramField(&P::try_inferred_finder,
                  {"try_inferred_finder", "Try a broken finder", "bool", 0, 1, 1,
                   "When nothing decodes, read a symbol from two finders, the third inferred."}),
       paramField(
           &P::min_pattern_agreement,
           {"min_pattern_agreement", "Min pattern agreement", "", 0, 1, 0.01,
            "Grids whose finders and timing read worse than this get no retries. Typical 0.7."}),
       paramField(&P::downscale_above_px,
                  {"downscale_above_px", "Half size above", "px", 0, 1e8, 10000,
                   "Larger images are read from a half-size copy first; 0 never. Typical 160000."}),
       paramField(
           &P::max_total_triples,
           {"max_total_triples", "Max triples per image", "", 1, 1000, 1,
            "Triples that read nothing, over all passes, at most (bounds the work per frame). "
            "Typical 64."}),
       paramField(&P::max_triples, {"max_triples", "Max triples", "", 1, 200, 1,
                                    "Finder triples that read nothing, per pass. Typical 48."}),
       paramField(&P::time_budget_ms,
                  {"time_budget_ms", "Time per image", "ms", 0, 60000, 10,
                   "An image's reading stops after this long; 0: no limit. Typical 1000."})}};
  return g;
}

QrPipelineParams paperParams() {
  QrPipelineParams p;
  p.binarize.method = ThresholdMethod::kMean;
  p.correction.method = CorrectionMethod::kBilinear;
  p.correction.use_alignment = false;
  p.revision.enabled = true;
  p.sampling.points_per_side = 3;
  p.retry.try_other_threshold = false;
  p.retry.try_inverted = false;
  p.retry.try_neighbour_versions = false;
  p.retry.try_gray_sampling = false;
  p.retry.downscale_above_px = 0;
  return p;
}

QrPipelineParams forPose(QrPipelineParams p) {
  p.retry.downscale_above_px = 0;
  p.retry.try_inferred_finder =
      false;  // a pose from a guessed finder is a guess (bench-loc: max 1.15 → 1.44 cm)
  p.correction.fit_decoded_grid = true;
  p.sampling.points_per_side = 3;
  return p;
}

namespace {

// Each pixel the mean of a 2×2 block (rounded), so pixel i of the copy covers exactly [2i, 2i + 2)
// of the image; an odd last row or column is left out. One pass, no threads: OpenCV's resize
// hands even a small image to its thread pool.
cv::Mat halfSize(const cv::Mat& gray) {
  cv::Mat half(gray.rows / 2, gray.cols / 2, CV_8UC1);
  const int w = half.cols;
  for (int y = 0; y < half.rows; ++y) {
    const uint8_t* __restrict a = gray.ptr<uint8_t>(2 * y);
    const uint8_t* __restrict b = gray.ptr<uint8_t>(2 * y + 1);
    uint8_t* __restrict o = half.ptr<uint8_t>(y);
    for (int x = 0; x < w; ++x)
      o[x] = static_cast<uint8_t>((a[2 * x] + a[2 * x + 1] + b[2 * x] + b[2 * x + 1] + 2) >> 2);
  }
  return half;
}

// Every pass over one image (gray is 8-bit, non-empty), in `order`: a pass reads a binary image
// (startPass) and runs the order's rounds of triples on it (PassRunner).
PipelineTrace readImage(const cv::Mat& gray, const QrPipelineParams& p, const PassOrder& order,
                        bool want_images, const ReadLimits& limits, Clock::time_point image_start) {
  PipelineTrace trace;
  const auto t_start = Clock::now();
  std::vector<PassDescriptor> passes = enabledPasses(order, p);
  ImageState image;
  if (p.retry.time_budget_ms > 0)
    image.deadline = image_start +
                     std::chrono::microseconds(static_cast<int64_t>(p.retry.time_budget_ms * 1000));
  for (size_t pi = 0; pi < passes.size(); ++pi) {
    // Later passes are fallbacks: for an empty result, or for a code whose finders and edges
    // were found but whose modules did not decode (another threshold may read it).
    if (!trace.decoded.empty() && !image.unfinished) break;
    if (image.total_tried >= p.retry.max_total_triples) break;
    if (image.outOfTime()) {
      trace.failure = trace.failure.empty() ? "time budget spent" : trace.failure;
      trace.triples_left = true;
      break;
    }
    image.unfinished = false;
    PassTrace pass = startPass(gray, p, passes[pi], trace, want_images);
    PassRunner runner(gray, p, limits, pi, pass, trace, image);
    for (TripleRound r : order.rounds)
      if (!runner.run(r)) break;
    if (pass.finders.candidates.size() >= 3 && pass.postures.codes.empty() && trace.failure.empty())
      trace.failure = "no finder triple forms a plausible code";
    // The other threshold reads symbols whose triples the first pass found but could not read
    // (over the real photos, each of them had one); when the first pass found no triple at all,
    // the symbol is more likely light on dark, and the inverted pass goes first.
    if (pi == 0 && pass.postures.codes.empty())
      std::stable_partition(passes.begin() + 1, passes.end(),
                            [](const PassDescriptor& d) { return d.first_when_no_triple; });
    trace.passes.push_back(std::move(pass));
  }
  if (!trace.decoded.empty()) trace.failure.clear();
  trace.total_ms = msSince(t_start);
  return trace;
}

// Rectified views (display only) for the decoded codes, or the first attempt when none decoded —
// not for every attempt: a frame of clutter tries dozens of triples. `image` is the one the
// passes read.
void renderViews(const cv::Mat& image, const QrPipelineParams& p, PipelineTrace& trace) {
  auto rectify = [&](CodeTrace& ct) {
    if (ct.correction.status && ct.correction.dim > 0)
      renderRectified(image, p.correction, ct.correction);
  };
  for (const CodeRef& r : trace.decoded_from) rectify(trace.passes[r.pass].codes[r.code]);
  if (trace.decoded.empty())
    for (auto& pass : trace.passes)
      if (!pass.codes.empty()) {
        rectify(pass.codes.front());
        break;
      }
}

}  // namespace

PipelineTrace runQrPipeline(const cv::Mat& gray, const QrPipelineParams& p, bool want_images) {
  return runQrPipeline(gray, p, defaultPassOrder(), want_images);
}

PipelineTrace runQrPipeline(const cv::Mat& gray, const QrPipelineParams& p, const PassOrder& order,
                            bool want_images) {
  const auto t_start = Clock::now();
  if (gray.empty() || gray.type() != CV_8UC1) {
    PipelineTrace trace;
    trace.failure = "input is not an 8-bit gray image";
    return trace;
  }
  // Reduced copies, each half the last, while the last is still above downscale_above_px: an
  // image of 1280×960 gets a half- and a quarter-size copy. The smallest is read first.
  std::vector<cv::Mat> copies;
  if (p.retry.downscale_above_px > 0)
    while (true) {
      const cv::Mat& last = copies.empty() ? gray : copies.back();
      if (last.total() <= static_cast<size_t>(p.retry.downscale_above_px) || last.cols < 84 ||
          last.rows < 84)
        break;
      copies.push_back(halfSize(last));
    }
  // A copy gets the binary readings only (the edge grid and the finder-centre one), of four
  // convincing triples at most: what it cannot read so, a larger one (the full image with every
  // retry) reads better.
  QrPipelineParams hp = p;
  hp.retry.try_gray_sampling = false;
  hp.retry.try_other_threshold = false;
  hp.retry.try_inverted = false;
  hp.retry.try_neighbour_versions = false;
  hp.retry.max_total_triples = std::min(hp.retry.max_total_triples, 4);
  for (size_t level = copies.size(); level >= 1; --level) {
    PipelineTrace small =
        readImage(copies[level - 1], hp, order, want_images, {kConvincingScore, true}, t_start);
    // Taken when it read a code and left no plausible triple untried, nor one unread that
    // reached the decoder (another code, or one a sharper view might read).
    bool unread = small.triples_left;
    for (const PassTrace& pass : small.passes)
      for (const CodeTrace& ct : pass.codes)
        unread = unread || (!ct.decode.status && ct.decode.status.code() == StatusCode::kCorrupt);
    if (!small.decoded.empty() && !unread) {
      const float scale = static_cast<float>(1 << level);
      for (DecodedSymbol& d : small.decoded) {
        for (cv::Point2f& c : d.corners) c *= scale;
        for (cv::Point2f& c : d.finder_centres) c *= scale;
      }
      small.pass_scale = scale;
      small.total_ms = msSince(t_start);
      if (want_images) renderViews(copies[level - 1], p, small);
      return small;
    }
  }
  const double half_ms = copies.empty() ? 0 : msSince(t_start);
  PipelineTrace trace = readImage(gray, p, order, want_images,
                                  {std::numeric_limits<double>::infinity(), false}, t_start);
  trace.half_size_ms = half_ms;
  trace.total_ms = msSince(t_start);
  if (want_images) renderViews(gray, p, trace);
  return trace;
}

}  // namespace waymark::vision
