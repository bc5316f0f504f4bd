#define ZX_USE_UTF8 1  // text() and ecLevel() as UTF-8 std::string (zxing-cpp 1.4)
#include <ZXing/ReadBarcode.h>
#include <ZXing/ZXVersion.h>

#include <cmath>

#include "decoders/backends.h"

namespace waymark::dev {

std::string zxingVersion() {
  return std::to_string(ZXING_VERSION_MAJOR) + "." + std::to_string(ZXING_VERSION_MINOR) + "." +
         std::to_string(ZXING_VERSION_PATCH);
}

namespace {

class ZxingDecoder : public vision::Decoder {
 public:
  std::string name() const override { return "zxing"; }

  vision::DecodeResult decode(const cv::Mat& gray) override {
    vision::DecodeResult r;
    if (gray.empty() || gray.type() != CV_8UC1) {
      r.status = {StatusCode::kInvalidArgument, "input is not an 8-bit gray image", "zxing"};
      return r;
    }
    ZXing::ImageView view(gray.data, gray.cols, gray.rows, ZXing::ImageFormat::Lum,
                          static_cast<int>(gray.step));
    ZXing::DecodeHints hints;
    hints.setFormats(ZXing::BarcodeFormat::QRCode);
    for (const ZXing::Result& res : ZXing::ReadBarcodes(view, hints)) {
      if (!res.isValid()) continue;
      vision::DecodedSymbol d;
      d.text = res.text();
      const auto& pos = res.position();
      const ZXing::PointI pts[4] = {pos.topLeft(), pos.topRight(), pos.bottomRight(),
                                    pos.bottomLeft()};
      for (int k = 0; k < 4; ++k)
        d.corners[k] = cv::Point2f(static_cast<float>(pts[k].x), static_cast<float>(pts[k].y));
      const cv::Point2f rd = d.corners[1] - d.corners[0];
      d.orientation_deg = std::atan2(rd.y, rd.x) * 180.0 / M_PI;
      d.ec_level = res.ecLevel();
      d.mirrored = res.isMirrored();
      if (res.isPartOfSequence()) {
        d.structured_append.index = res.sequenceIndex();
        d.structured_append.count = res.sequenceSize();
      }
      r.codes.push_back(std::move(d));
    }
    if (r.codes.empty()) r.status = {StatusCode::kNotFound, "no code decoded", "zxing"};
    return r;
  }
};

}  // namespace

std::unique_ptr<vision::Decoder> makeZxingDecoder() {
  return std::make_unique<ZxingDecoder>();
}

}  // namespace waymark::dev
