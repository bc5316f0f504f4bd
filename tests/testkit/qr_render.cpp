#include "testkit/qr_render.h"

#include <gtest/gtest.h>

#include "vision/symbol_render.h"

namespace waymark::testkit {

qr::BitMatrix encode(const std::string& text, int version, qr::EcLevel level, int mask,
                     dev::QrInputMode mode) {
  dev::QrWriteRequest r;
  r.data = text;
  r.version = version;
  r.level = level;
  r.mask = mask;
  r.mode = mode;
  qr::BitMatrix m;
  const Status st = dev::writeQr(r, m);
  if (!st) ADD_FAILURE() << "encoder refused: " << st.text();
  return m;
}

cv::Mat cleanImage(const std::string& text, int module_px, int version, qr::EcLevel level) {
  return vision::renderSymbol(encode(text, version, level), module_px, 4);
}

}  // namespace waymark::testkit
