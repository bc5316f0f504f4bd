// Pages of many QR codes with known texts, and photographs of them: the test bed for reading every
// code in a picture (issue 29). The symbols come from libqrencode (qr_writer.h), independent of
// Waymark's decoder; the photograph is a perspective view of a page that bends, blurred, lit
// unevenly, with a glare spot, sensor noise and JPEG compression, each effect drawn at random per
// image from the ranges below.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "common/status.h"
#include "qr/version.h"

namespace waymark::dev {

struct SheetOptions {
  int codes = 60;                         // codes per page
  int version_min = 1, version_max = 10;  // each code's version drawn uniformly from these
  qr::EcLevel level = qr::EcLevel::kM;
  /// Pixels per module in the photograph, at the page's centre (perspective makes it vary over
  /// the page): the lower bound, the upper drawn per image up to 1.5× this.
  double module_px = 4;
  bool photograph = true;  // false: the flat page, as printed
  int jpeg_quality = 0;    // 0: drawn per image from 60–95; otherwise this quality
  /// The page bows by up to this share of its height across its width (drawn per image, either
  /// way): 0 photographs a page that lies flat.
  double max_bend = 0.03;
  uint64_t seed = 1;
};

struct SheetCode {
  std::string text;
  int version = 0;
  std::array<cv::Point2f, 4> corners{};  // in the image: TL, TR, BR, BL of the symbol
};

struct Sheet {
  cv::Mat image;               // 8-bit gray, as decoded from `encoded`
  std::vector<uchar> encoded;  // the file's bytes (JPEG when photographed, else PNG)
  std::string extension;       // "jpg" or "png"
  std::vector<SheetCode> codes;
  std::string effects;  // what was done to the page, for the report
};

/// Page `index` of a set: the same options, seed and index give the same page.
Status makeSheet(const SheetOptions& options, int index, Sheet& out);

}  // namespace waymark::dev
