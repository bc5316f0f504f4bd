// Stage 2: scan rows and columns of the binary image for dark–light–dark–light–dark runs in the
// ratio 1:1:3:1:1, record the centre of every hit, and cluster the hits into finder candidates
// (the paper keeps "the most concentrated points"). Works for any number of codes in view.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "common/params.h"

namespace waymark::vision {

struct FinderScanParams {
  /// Allowed deviation of each run from its ideal length, as a fraction of that length.
  /// 0.5 accepts blur and perspective; lower it to reject clutter. Typical 0.5.
  double ratio_tolerance = 0.5;
  /// Scan every n-th row and column. 1 finds the smallest codes; 2 halves the time on large
  /// frames. Typical 1.
  int line_step = 1;
  /// Smallest module accepted, px (shorter runs are noise). Typical 1.
  double min_module_px = 1.0;
  /// Hits closer than this many module sizes join one candidate. Typical 1.5.
  double cluster_radius_modules = 1.5;
  /// Hits a candidate needs in each direction (row and column) to count. Typical 1.
  int min_hits_per_direction = 1;
  /// Row hits a candidate needs per pixel of module size (its core spans 3 modules of rows).
  /// Rejects noise specks in flat, noisy frames. Typical 0.75.
  double min_row_hits_per_module = 0.75;
  /// Candidates kept, most concentrated first: a page of 200 codes has 600 finders, and as many
  /// again finder-like specks in its data. Typical 1500.
  int max_candidates = 1500;
};

const ParamGroup<FinderScanParams>& finderScanParamGroup();

struct FinderHit {
  float x = 0, y = 0;     // centre of the 3-module run, px
  float module_px = 0;    // run total / 7
  bool vertical = false;  // found scanning a column
};

struct FinderCandidate {
  cv::Point2f centre;
  float module_px = 0;
  int hits_h = 0, hits_v = 0;
  int hits() const { return hits_h + hits_v; }
};

struct FinderScanOutput {
  std::vector<FinderHit> hits;
  std::vector<FinderCandidate> candidates;  // most hits first
};

/// Scans `binary` (CV_8U, 255 = dark as binarize writes it; any pixel of 128 or more is dark).
FinderScanOutput scanFinders(const cv::Mat& binary, const FinderScanParams& params);

}  // namespace waymark::vision
