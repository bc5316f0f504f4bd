// One finder triple read into a code: edges, then for each likely symbol size the edge grid and
// the finder-centre grid, each read from the binary image and, when that fails, from the gray
// levels with the retries that pay off there. The pipeline runner (qr_pipeline.cpp) decides which
// triples to read, in which order and with which retries. Internal to the vision library.
#pragma once

#include <array>
#include <chrono>

#include <opencv2/core.hpp>

#include "vision/qr_pipeline.h"

namespace waymark::vision {

using Clock = std::chrono::steady_clock;

inline double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

/// Share of the transitions a timing pattern makes seen along row 6 and column 6 of the triple
/// (the better of the two, or the worse with `both_axes`): the cheap test before the costly
/// stages.
double timingShare(const cv::Mat& bin, const CodePosture& cp, bool both_axes = false);

/// The version (7–40) the version information beside a triple's top-right and bottom-left
/// finders gives, read from the binary image along the finders' axes at the modules' size
/// (px); 0 when neither copy reads, or they disagree and neither reads exactly. Independent of
/// the symbol size the finder spacing suggests, which is a version or two off for a large
/// symbol at a few pixels per module.
int versionNearFinders(const cv::Mat& bin, const CodePosture& cp, double module_u_px,
                       double module_v_px);

/// A grid read as a real symbol of a model the decoder does not read (QR Model 1).
inline bool unsupported(const CodeTrace& ct) {
  return ct.decode.status.code() == StatusCode::kUnsupported;
}

/// Reads one triple with `p`'s retries; stage times are added to `t`.
CodeTrace tryTriple(const cv::Mat& bin, const cv::Mat& gray, const CodePosture& cp,
                    const QrPipelineParams& p, StageTimes& t);

/// Fits a decoded code's grid to the module edges of the symbol as written (for the pose).
void fitDecodedGrid(const cv::Mat& gray, CodeTrace& ct);

/// The corners of a grid's symbol in the image: module corners (0, 0), (dim, 0), (dim, dim), (0,
/// dim).
std::array<cv::Point2f, 4> gridCorners(const CorrectionOutput& c);

/// The decoded symbol of a triple that decoded, in the pass's pixels.
DecodedSymbol toSymbol(const CodeTrace& ct);

}  // namespace waymark::vision
