// Stage 4: edge points and corners. From each finder centre, scan from the blank area towards the
// finder along the code's rightward and downward vectors to its outer edge; fit the four outer
// edge lines by least squares (the right and bottom edges are followed along the code until the
// edge is lost for half a finder width); corners are the lines' intersections, including the
// bottom-right corner that has no finder.
#pragma once

#include <array>
#include <vector>

#include <opencv2/core.hpp>

#include "common/params.h"
#include "common/status.h"
#include "vision/geometry.h"
#include "vision/posture.h"

namespace waymark::vision {

struct EdgeParams {
  /// Scan lines across each finder's outer side, per finder. More average out noise. Typical 7.
  int lines_per_finder = 7;
  /// Where the blank-to-dark scans start, modules outside the expected edge. Typical 1.5.
  double scan_margin_modules = 1.5;
  /// Along the right/bottom edges: spacing of the scan lines, modules. Typical 0.5.
  double march_step_modules = 0.5;
  /// The edge is lost when no dark is found for this fraction of a finder width (the paper:
  /// half). Typical 0.5.
  double lost_finder_fraction = 0.5;
  /// Edge points deeper inside than this are not on the outer edge (a light edge module), modules.
  /// Typical 0.6.
  double inlier_modules = 0.6;
};

const ParamGroup<EdgeParams>& edgeParamGroup();

struct EdgeFit {
  Line2 line;
  std::vector<cv::Point2f> points;  // all scanned edge points
  std::vector<bool> inlier;         // used in the final fit
  double rms_px = 0;
};

struct EdgesOutput {
  Status status;
  EdgeFit top, left, right, bottom;
  /// Outer corners of the symbol: top-left, top-right, bottom-right, bottom-left.
  std::array<cv::Point2f, 4> corners;
  /// Module size along the rightward and downward vectors, measured across the finders, px.
  double module_u_px = 0, module_v_px = 0;
  int estimated_dim = 0;  // from the finder spacing and measured module size
};

EdgesOutput findEdges(const cv::Mat& binary, const CodePosture& posture, const EdgeParams& params);

}  // namespace waymark::vision
