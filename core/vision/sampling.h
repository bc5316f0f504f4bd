// Stage 7: sampling. Each module's value is read from the central ninth of its cell (the middle
// third in each direction): dark when more than half of it is dark. Outputs the bit matrix and a
// per-module confidence.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "common/params.h"
#include "qr/bit_matrix.h"
#include "vision/correction.h"
#include "vision/revision.h"

namespace waymark::vision {

struct SamplingParams {
  /// Sample points per side inside the central ninth (n×n points). 3 follows the paper's
  /// "sum of the central square" (the paper's settings and `forPose` use it: the majority over
  /// the ninth steadies the motion-blurred ceiling frames a pose is taken from); 1 reads only the
  /// centre, as fast and as good for reading codes (real photos: the same reads). Typical 1.
  int points_per_side = 1;
};

const ParamGroup<SamplingParams>& samplingParamGroup();

struct SamplingOutput {
  qr::BitMatrix bits;
  std::vector<float> confidence;  // per module, row-major: |dark share − ½|·2 in [0, 1]
  double mean_confidence = 0;
};

SamplingOutput sampleGrid(const cv::Mat& binary, const CorrectionOutput& correction,
                          const RevisionOutput& revision, const SamplingParams& params);

/// Low-resolution alternative (below ~3 px per module, where a binary image has already lost the
/// modules): the gray level at each module centre, interpolated bilinearly, against the code's
/// own threshold — halfway between the mean gray of the finder patterns' known dark and light
/// modules. Confidence is the distance from that threshold relative to the dark/light contrast.
/// `threshold_share` places the threshold between the dark (0) and light (1) finder levels
/// (0.5 = halfway); `shift` moves every sample point by that many modules (grid jitter retries).
SamplingOutput sampleGridGray(const cv::Mat& gray, const CorrectionOutput& correction,
                              const RevisionOutput& revision, double threshold_share = 0.5,
                              cv::Point2d shift = {0, 0});

/// The first half of sampleGridGray: the gray level at every module centre (row-major), read
/// once so that several thresholds can be tried on one reading.
std::vector<float> grayModuleLevels(const cv::Mat& gray, const CorrectionOutput& correction,
                                    const RevisionOutput& revision, cv::Point2d shift = {0, 0});
/// The second half: the levels against the threshold placed between the finders' dark and light
/// levels.
SamplingOutput thresholdGrayLevels(const std::vector<float>& levels, int dim,
                                   double threshold_share);

/// Refines a module grid without a reading: its anchor points (the finder centres' modules, and
/// for a projective grid the fourth, bottom-right one) are moved by coordinate ascent, in steps of
/// a quarter, an eighth and a sixteenth of a module, to where the module centres' gray levels lie
/// farthest from the threshold between the finders' dark and light levels: the centre of a module
/// reads clearer than its blurred edges. An affine grid stays affine. For small or blurred
/// symbols whose finder centres or corners are a fraction of a module off. False when nothing
/// improved.
bool refineGridByContrast(const cv::Mat& gray, CorrectionOutput& c);

/// Mean gray level of the finders' dark modules (ring at Chebyshev distance 3 and the core) and
/// of their light ring, from module levels (row-major, dim × dim).
void finderLevels(const std::vector<float>& levels, int dim, double& dark, double& light);

/// Image position of the centre of module (col, row) after correction and revision.
cv::Point2f moduleCentre(const CorrectionOutput& c, const RevisionOutput& r, double col,
                         double row);

}  // namespace waymark::vision
