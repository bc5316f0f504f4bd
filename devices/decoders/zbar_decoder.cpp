#include <zbar.h>

#include <cmath>

#include "decoders/backends.h"

namespace waymark::dev {
namespace {

class ZbarDecoder : public vision::Decoder {
 public:
  std::string name() const override { return "zbar"; }

  vision::DecodeResult decode(const cv::Mat& gray) override {
    vision::DecodeResult r;
    if (gray.empty() || gray.type() != CV_8UC1) {
      r.status = {StatusCode::kInvalidArgument, "input is not an 8-bit gray image", "zbar"};
      return r;
    }
    cv::Mat g = gray.isContinuous() ? gray : gray.clone();
    zbar::Image img(g.cols, g.rows, "Y800", g.data, g.total());
    // A scanner of its own for each image: one kept from image to image carries state over
    // (the same file read 19 codes after one picture and none after another).
    zbar::ImageScanner scanner;
    scanner.set_config(zbar::ZBAR_NONE, zbar::ZBAR_CFG_ENABLE, 0);
    scanner.set_config(zbar::ZBAR_QRCODE, zbar::ZBAR_CFG_ENABLE, 1);
    scanner.scan(img);
    for (auto s = img.symbol_begin(); s != img.symbol_end(); ++s) {
      if (s->get_type() != zbar::ZBAR_QRCODE) continue;
      vision::DecodedSymbol d;
      d.text = s->get_data();
      // ZBar reports the finder-based outline: points 0..3 = TL, BL, BR, TR of the symbol.
      if (s->get_location_size() == 4) {
        const int order[4] = {0, 3, 2, 1};
        for (int k = 0; k < 4; ++k)
          d.corners[k] = cv::Point2f(static_cast<float>(s->get_location_x(order[k])),
                                     static_cast<float>(s->get_location_y(order[k])));
        const cv::Point2f rd = d.corners[1] - d.corners[0];
        d.orientation_deg = std::atan2(rd.y, rd.x) * 180.0 / M_PI;
      }
      r.codes.push_back(std::move(d));
    }
    img.set_data(nullptr, 0);
    if (r.codes.empty()) r.status = {StatusCode::kNotFound, "no code decoded", "zbar"};
    return r;
  }
};

}  // namespace

std::unique_ptr<vision::Decoder> makeZbarDecoder() {
  return std::make_unique<ZbarDecoder>();
}

}  // namespace waymark::dev
