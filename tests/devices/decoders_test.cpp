// Every backend behind the one interface reads the same clean symbol; the factory knows the names.
#include <gtest/gtest.h>

#include "decoders/backends.h"
#include "testkit/qr_render.h"
#include "vision/symbol_render.h"

namespace waymark::dev {
namespace {

TEST(Backends, AllReadACleanSymbolWithCornersInOrder) {
  const cv::Mat img = testkit::cleanImage("BACKENDS AGREE", 4, 2);
  for (const std::string& name : decoderNames()) {
    auto d = makeDecoder(name);
    ASSERT_TRUE(d) << name;
    const vision::DecodeResult r = d->decode(img);
    ASSERT_EQ(r.codes.size(), 1u) << name << ": " << r.status.text();
    EXPECT_EQ(r.codes[0].text, "BACKENDS AGREE") << name;
    // Top-left corner near (16,16), bottom-right near (116,116) (zbar reports finder-based
    // outlines, so allow a module).
    EXPECT_LT(cv::norm(r.codes[0].corners[0] - cv::Point2f(16, 16)), 5) << name;
    EXPECT_LT(cv::norm(r.codes[0].corners[2] - cv::Point2f(116, 116)), 5) << name;
  }
  EXPECT_EQ(makeDecoder("nonsense"), nullptr);
}

TEST(Backends, EmptyInputIsAnErrorNotACrash) {
  for (const std::string& name : decoderNames()) {
    auto d = makeDecoder(name);
    const vision::DecodeResult r = d->decode(cv::Mat());
    EXPECT_TRUE(r.codes.empty());
    EXPECT_FALSE(r.status) << name;
  }
}

TEST(Backends, ReMaskedSymbolsAreReadByZxingToo) {
  // Our encoder path with a forced mask is checked by an independent decoder as well.
  auto z = makeZxingDecoder();
  for (int mask = 0; mask < 8; ++mask) {
    const qr::BitMatrix m = testkit::encode("MASK CHECK", 2, qr::EcLevel::kQ, mask);
    const vision::DecodeResult r = z->decode(vision::renderSymbol(m, 4, 4));
    ASSERT_EQ(r.codes.size(), 1u) << mask;
    EXPECT_EQ(r.codes[0].text, "MASK CHECK");
  }
}

}  // namespace
}  // namespace waymark::dev
