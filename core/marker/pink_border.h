// The wall target's pink border: colour segmentation (the paper's channel combination — red plus
// blue against green, which it found best — or an HSV window), morphological opening and closing,
// the largest connected component, and the inner region where the QR code is searched (the hole
// of the frame, so the QR pipeline runs on a small region).
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "common/params.h"

namespace waymark::marker {

enum class MarkerMethod {
  kRedBlueGreen = 0,  // the paper: (R + B)/2 − G above a threshold, R and B each above G
  kHsv = 1,           // hue window around magenta-pink, with minimum saturation and value
};

struct MarkerParams {
  MarkerMethod method = MarkerMethod::kRedBlueGreen;
  /// R+B vs G: pink when (R + B)/2 − G ≥ this (0–255). Lower finds pink in dim light, higher
  /// refuses skin and orange. Typical 45.
  int min_score = 45;
  /// R+B vs G: R and B must each exceed G by this much (rejects red and orange, whose B is low,
  /// and violet, whose R is). Typical 40.
  int channel_margin = 40;
  /// HSV: hue window in OpenCV units (0–180; pink ≈ 145–175), minimum saturation and value.
  int hue_min = 140, hue_max = 178, sat_min = 70, val_min = 60;
  /// Opening (removes specks) and closing (bridges gaps) kernel sides, px of the work image;
  /// 0 turns the step off. Typical 3 and 5.
  int open_px = 3, close_px = 5;
  /// Components smaller than this (px of the full image) are not the border. Typical 120.
  int min_area_px = 120;
  /// The work image is the input shrunk by this factor (speed; the border is large). Typical 2.
  int downscale = 2;
  /// Without a closed hole (an occluded border), the inner region is the box shrunk by this
  /// share of its side on each edge. Typical 0.12.
  double inner_margin = 0.12;
};

const ParamGroup<MarkerParams>& markerParamGroup();

struct MarkerResult {
  bool found = false;
  double area_px = 0;              // pixels of the border component (full-image scale)
  cv::Rect box;                    // its bounding box, full image px
  cv::Point2d centroid;            // of the component
  cv::Rect inner;                  // where to search the code
  bool inner_from_hole = false;    // the hole of a closed frame (else the shrunk box)
  std::vector<cv::Point> contour;  // outer contour, full image px
  cv::Mat mask;                    // CV_8U work-scale mask after morphology (for display)
  int components = 0;              // pink components above the minimum area
};

/// Finds the largest pink component in a BGR image.
MarkerResult findPinkBorder(const cv::Mat& bgr, const MarkerParams& p);

/// The pink mask alone (work scale), before morphology: for the tuning view and the tests.
cv::Mat pinkMask(const cv::Mat& bgr, const MarkerParams& p);

}  // namespace waymark::marker
