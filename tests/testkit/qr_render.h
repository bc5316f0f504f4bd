// Test helpers: symbols from libqrencode (independent of Waymark's decoder) and clean renders.
#pragma once

#include <string>

#include <opencv2/core.hpp>

#include "decoders/qr_writer.h"
#include "qr/bit_matrix.h"

namespace waymark::testkit {

/// Encodes or fails the test (ADD_FAILURE) and returns an empty matrix.
qr::BitMatrix encode(const std::string& text, int version = 0, qr::EcLevel level = qr::EcLevel::kM,
                     int mask = -1, dev::QrInputMode mode = dev::QrInputMode::kAuto);

/// A clean gray render of `text` with `module_px` per module and a 4-module quiet zone.
cv::Mat cleanImage(const std::string& text, int module_px, int version = 0,
                   qr::EcLevel level = qr::EcLevel::kM);

}  // namespace waymark::testkit
