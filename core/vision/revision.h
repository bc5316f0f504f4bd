// Stage 6: linear revision. After the geometric correction the grid still drifts (zoom error,
// uniform distortion), worst towards the bottom-right. The timing patterns (the paper's
// proofreading positions) give the true module boundaries along row 6 and column 6; a least-squares
// fit true = K·measured + B per axis resamples the grid (the paper's eq. 4–5).
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "common/params.h"
#include "vision/correction.h"

namespace waymark::vision {

struct RevisionParams {
  bool enabled = true;
  /// Sampling step along the timing pattern, modules. Typical 0.1.
  double scan_step_modules = 0.1;
  /// Fits needing |K − 1| above this are distrusted and not applied. Typical 0.08.
  double max_scale_error = 0.08;
  /// Fits with fewer timing transitions than this share of the expected are not applied.
  double min_transition_share = 0.6;
};

const ParamGroup<RevisionParams>& revisionParamGroup();

/// One axis: module coordinate as mapped → module coordinate as the timing pattern says.
struct AxisRevision {
  double k = 1, b = 0;
  int transitions = 0, expected = 0;
  double rms_modules = 0;
  bool applied = false;
  std::vector<float> measured, ideal;  // transition positions, modules, for the GUI
  /// Mapped coordinate that lands on true coordinate t (inverse of the fit).
  double toMapped(double t) const { return applied ? (t - b) / k : t; }
};

struct RevisionOutput {
  AxisRevision x, y;
};

RevisionOutput reviseGrid(const cv::Mat& binary, const CorrectionOutput& correction,
                          const RevisionParams& params);

}  // namespace waymark::vision
