// Stage 5: geometric correction — a mapping from module coordinates of the symbol to image
// pixels. The paper's 8-parameter bilinear mapping from the four corners
// (X = aX' + bX'Y' + cY' + d, Y = eX' + fX'Y' + gY' + h), or a projective homography fitted to
// the corners and finder centres and refined with the alignment patterns (version ≥ 2).
// Module coordinates: (0,0) is the outer top-left corner of the symbol, (dim, dim) the outer
// bottom-right; module (col c, row r) covers [c, c+1) × [r, r+1).
#pragma once

#include <array>
#include <cmath>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "common/params.h"
#include "common/status.h"
#include "qr/bit_matrix.h"
#include "vision/edges.h"
#include "vision/posture.h"

namespace waymark::vision {

enum class CorrectionMethod { kBilinear = 0, kHomography = 1 };

struct CorrectionParams {
  CorrectionMethod method = CorrectionMethod::kHomography;
  /// Homography: look for the alignment patterns and refit with their centres (version ≥ 2).
  bool use_alignment = true;
  /// How far from its predicted place an alignment pattern is searched, modules. Typical 3.
  double alignment_search_modules = 3.0;
  /// Side of one module in the rectified image handed to the GUI, px. Typical 6.
  int rectified_module_px = 6;
  /// Once a small symbol (modules under 8 px) is decoded, fit its grid to the module edges of the
  /// symbol as written, so its corners are measured rather than extrapolated. It halves the pose
  /// error from ceiling codes and costs 0.1–0.3 ms a code; reading a code needs none of it.
  /// `forPose` turns it on.
  bool fit_decoded_grid = false;
};

const ParamGroup<CorrectionParams>& correctionParamGroup();

/// Module coordinates → image pixels.
class ModuleMapping {
 public:
  ModuleMapping() = default;
  static ModuleMapping bilinear(const std::array<cv::Point2f, 4>& corners, int dim);
  static ModuleMapping homography(const cv::Matx33d& h);
  /// The affine grid whose finder-centre modules — (3.5, 3.5), (dim − 3.5, 3.5) and
  /// (3.5, dim − 3.5) — land on the three given image points.
  static ModuleMapping throughFinderCentres(cv::Point2f tl, cv::Point2f tr, cv::Point2f bl,
                                            int dim);
  /// A piecewise mapping through a lattice of image points: node (i, j) is where module
  /// (coords[i], coords[j]) lies, and each cell between four nodes is bilinear (the cells at the
  /// edge extend beyond the lattice). It follows a symbol that is curved or printed on a page
  /// that bends, which no single homography does. `h` is kept as the whole symbol's homography.
  static ModuleMapping lattice(std::vector<double> coords, std::vector<cv::Point2f> nodes,
                               const cv::Matx33d& h);

  cv::Point2f map(double mx, double my) const;
  bool isBilinear() const { return bilinear_; }
  bool isLattice() const { return !coords_.empty(); }
  /// One homography maps the whole symbol (matrix() is the mapping).
  bool isProjective() const { return !bilinear_ && coords_.empty(); }
  /// A projective mapping without perspective terms (a bilinear one is not affine).
  bool isAffine() const {
    return isProjective() && std::abs(h_(2, 0)) <= 1e-12 && std::abs(h_(2, 1)) <= 1e-12;
  }
  const cv::Matx33d& matrix() const { return h_; }
  /// The eight bilinear parameters a…h (meaningful when isBilinear()).
  const std::array<double, 8>& bilinearParams() const { return b_; }

 private:
  bool bilinear_ = false;
  std::array<double, 8> b_{};
  cv::Matx33d h_ = cv::Matx33d::eye();
  std::vector<double> coords_;      // the lattice's module coordinates, both axes
  std::vector<cv::Point2f> nodes_;  // row-major: nodes_[j · n + i] at (coords[i], coords[j])
};

struct CorrectionOutput {
  Status status;
  int dim = 0;
  ModuleMapping mapping;
  /// A symbol of version 7 and up whose alignment lattice was found: the other of the lattice's
  /// mapping and the homography, the reading to try when `mapping`'s fails. Empty otherwise.
  std::optional<ModuleMapping> alternative_mapping;
  std::vector<cv::Point2f> alignment_predicted, alignment_found;  // image px
  double fit_rms_px = 0;            // residual of the homography fit over all correspondences
  bool from_finders_only = false;   // the affine grid of affineFromFinders()
  bool refined_from_edges = false;  // …then fitted to the decoded symbol's module edges
  cv::Mat rectified;  // CV_8U gray, dim·rectified_module_px square (empty if not asked)
};

/// Builds the mapping for a symbol of `dim` modules from its corners and finder centres. `gray`
/// is only read to render the rectified image when `want_rectified`.
CorrectionOutput correctGeometry(const cv::Mat& binary, const cv::Mat& gray,
                                 const CodePosture& posture, const EdgesOutput& edges, int dim,
                                 const CorrectionParams& params, bool want_rectified);

/// The affine mapping through the three finder centres alone (modules (3.5, 3.5), (dim − 3.5,
/// 3.5), (3.5, dim − 3.5)): exact for a view square to the code, independent of the edges.
CorrectionOutput affineFromFinders(const CodePosture& posture, int dim, const cv::Mat& gray,
                                   const CorrectionParams& params, bool want_rectified);

/// Refines an affine module grid (affineFromFinders) from the symbol's own module edges: every
/// dark/light boundary between neighbouring modules of `bits` (and against the quiet zone) is
/// located to sub-pixel precision in `gray` across the edge, and the six affine parameters are
/// fitted to those point-to-line constraints by reweighted least squares. A small symbol seen
/// square gives a few hundred constraints instead of three finder centres. Returns false (and
/// leaves `c` alone) with too few edges, a poor fit, or a grid that moved implausibly far.
bool refineAffineFromEdges(const cv::Mat& gray, const qr::BitMatrix& bits, CorrectionOutput& c);

/// Renders out.rectified (dim + 2 modules square, one module of margin) from `gray` through
/// out.mapping, for display.
void renderRectified(const cv::Mat& gray, const CorrectionParams& p, CorrectionOutput& out);

}  // namespace waymark::vision
