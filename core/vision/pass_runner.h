// One threshold pass over an image: its binary image, finder scan and postures, then the rounds of
// triples a PassOrder lists, each triple read by tryTriple (triple_reading.h). The state the passes
// over one image share (the codes found, the triple budget) is an ImageState. Internal to the
// vision library; qr_pipeline.cpp chains the passes.
#pragma once

#include <array>
#include <chrono>
#include <vector>

#include <opencv2/core.hpp>

#include "vision/pass_order.h"
#include "vision/qr_pipeline.h"

namespace waymark::vision {

/// How far a reading goes. `max_score` skips triples whose posture scores worse (a reduced copy
/// tries only convincing ones). `all_or_nothing` (a reduced copy, whose reading is taken only
/// when it leaves nothing unread) stops at the first triple left untried or unread that reached
/// the decoder: the rest could not be used.
struct ReadLimits {
  double max_score = 0;
  bool all_or_nothing = false;
};

/// What the passes over one image share.
struct ImageState {
  std::vector<std::array<cv::Point2f, 4>> found_quads;  // the codes read (and unsupported ones)
  bool unfinished = true;  // the last pass left a code-like triple undecoded
  int total_tried = 0;     // triples tried over all passes that read no code
  /// When the image's time is up (RetryParams::time_budget_ms from its start); max() never.
  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();
  bool outOfTime() const { return std::chrono::steady_clock::now() >= deadline; }
};

/// A posture score (posture.cpp: squareness, equal legs and modules, support) that real symbols
/// meet and clutter's chance triples mostly do not.
constexpr double kConvincingScore = 1.5;

/// A pass's binary image, finder candidates and first postures (those of the most-hit
/// candidates); sets the trace's failure when fewer than three candidates are found.
PassTrace startPass(const cv::Mat& gray, const QrPipelineParams& p, const PassDescriptor& d,
                    PipelineTrace& trace, bool want_images);

/// The rounds of one pass: reads triples into `pass.codes`, decoded ones into `trace`.
class PassRunner {
 public:
  PassRunner(const cv::Mat& gray, const QrPipelineParams& p, const ReadLimits& limits,
             size_t pass_index, PassTrace& pass, PipelineTrace& trace, ImageState& image);
  /// Runs a round; false when a reduced copy's reading has become unusable (no later round may
  /// run).
  bool run(TripleRound r);

 private:
  bool timingOk(size_t k);
  bool insideFound(cv::Point2f c) const;
  bool ruledOut(const CodePosture& cp) const;
  void settle(CodeTrace& ct, size_t index);
  void retryNow(size_t i, const QrPipelineParams& with);
  bool retryLater(size_t i);
  bool budgetLeft() const;
  bool tryPostures(size_t from, bool plain_only);
  void retryPutOff();
  bool allCandidates();
  void inferredFinder();
  void inferThirds(int ia, int ib, const cv::Rect2f& inside);
  bool triedTogether(int x, int y) const;

  const cv::Mat& gray_;
  const QrPipelineParams& p_;
  const ReadLimits limits_;
  const size_t pass_index_;
  PassTrace& pass_;
  PipelineTrace& trace_;
  ImageState& image_;
  PostureParams first_posture_;        // the most-hit candidates' postures
  QrPipelineParams plain_;             // p_ without the retries of a triple's reading
  int n_all_ = 0;                      // candidates the postures may take
  std::vector<bool> used_;             // candidates of a code read
  std::vector<signed char> timing_;    // per posture: timing patterns there (-1: not yet asked)
  std::vector<size_t> retry_;          // pass.codes indices the second round retries
  size_t neighbours_from_ = SIZE_MAX;  // postures from here on are neighbours' (many codes)
  bool enoughCodes() const;
  int passBudget() const;
  int imageBudget() const;
  int tried_ = 0;  // triples tried in this pass that read no code
};

}  // namespace waymark::vision
