// Rendering symbols to images: clean renders for tests and printable sheets, and the synthetic
// distortions (rotation, perspective tilt, blur, noise, uneven light) the pipeline is measured on.
// The simulator's cameras render through the same functions.
#pragma once

#include <cstdint>

#include <opencv2/core.hpp>

#include "qr/bit_matrix.h"

namespace waymark::vision {

/// 8-bit gray image of the symbol: `module_px` per module, `quiet_modules` of light margin.
/// Dark = `dark`, light = `light`.
cv::Mat renderSymbol(const qr::BitMatrix& m, int module_px, int quiet_modules = 4, uint8_t dark = 0,
                     uint8_t light = 255);

struct Distortion {
  double rotation_deg = 0;    // in-plane rotation about the image centre
  double tilt_deg = 0;        // out-of-plane tilt (perspective) about a horizontal axis
  double tilt_axis_deg = 0;   // direction of the tilt axis in the image
  double scale = 1.0;         // symbol size relative to the source render
  double blur_sigma_px = 0;   // Gaussian blur
  double noise_sigma = 0;     // additive Gaussian noise, gray levels
  double light_gradient = 0;  // 0–1: a linear shading from full to (1−g) across the image
  int canvas_px = 0;          // output size (square); 0 = fit
  uint64_t seed = 1;          // noise seed
};

/// Warps a clean render with `d`. Also returns, if asked, where the source's four symbol corners
/// landed (TL, TR, BR, BL) given the source margin.
cv::Mat distort(const cv::Mat& clean, const Distortion& d, int quiet_px = 0,
                cv::Point2f* corners_out = nullptr);

}  // namespace waymark::vision
