// Stage 3: group finder candidates into triples and fix each code's posture. The top-left finder
// is the vertex with the largest angle; top-right and bottom-left follow from the rotation
// (cross-product) test. Several codes per image: every plausible triple is listed, best first.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "common/params.h"
#include "vision/finder_scan.h"

namespace waymark::vision {

/// Up to this many candidates findPostures forms every triple; beyond, neighbours' only.
constexpr int kExhaustiveCandidates = 24;

struct PostureParams {
  /// The largest angle of the triangle must lie within 90° ± this, deg. Perspective bends it;
  /// typical 35.
  double max_angle_deviation_deg = 35;
  /// The two legs from the top-left finder may differ by at most this factor. Typical 1.7.
  double max_leg_ratio = 1.7;
  /// Finder module sizes within a triple may differ by at most this factor (a strongly tilted
  /// symbol's near finder measures twice its far one). Typical 2.2.
  double max_module_ratio = 2.2;
  /// Candidates considered (most concentrated first). Up to 24 every triple is formed (n³);
  /// beyond, each candidate's with its nearest neighbours of a similar size (n log n), so a
  /// picture of hundreds of codes is grouped. Typical 1500.
  int max_candidates = 1500;
  /// Codes decoded per image at most; 0 reads every one (the budgets in RetryParams bound the
  /// work). Typical 0.
  int max_codes = 0;
};

const ParamGroup<PostureParams>& postureParamGroup();

struct CodePosture {
  int tl = -1, tr = -1, bl = -1;  // indices into the finder candidates
  cv::Point2f tl_c, tr_c, bl_c;   // finder centres, px
  float module_px = 0;            // mean finder module estimate
  double angle_deg = 0;           // the largest angle (at top-left)
  /// Direction of the code's reading direction (top-left → top-right) in the image, degrees,
  /// measured from the image +x axis towards +y (clockwise on screen), in (−180, 180].
  double orientation_deg = 0;
  int estimated_dim = 0;  // modules per side from finder spacing, snapped to 17 + 4v
  double score = 0;       // lower is better
};

struct PostureOutput {
  std::vector<CodePosture> codes;  // plausible triples, best first; they may share finders
};

PostureOutput findPostures(const std::vector<FinderCandidate>& candidates,
                           const PostureParams& params);

/// Snaps a module count to the nearest valid symbol size 21, 25, … 177 (0 when far outside).
int snapDimension(double modules);

}  // namespace waymark::vision
