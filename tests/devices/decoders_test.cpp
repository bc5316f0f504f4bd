// Every backend behind the one interface reads the same clean symbol; the factory knows the names.
#include <algorithm>

#include <gtest/gtest.h>

#include "decoders/backends.h"
#include "decoders/code_sheet.h"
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

// Every backend reads an image as it would alone, whatever it read before: the benchmark's
// rounds and image order must not change its score. (ZBar's scanner, kept from image to image,
// read 19 codes of a page after one picture and none of another after a third.)
TEST(Backends, AnImageReadsTheSameWhateverWasReadBefore) {
  SheetOptions o;
  o.codes = 2;
  o.version_min = 10;
  o.version_max = 40;
  o.module_px = 3;
  Sheet a, b;
  ASSERT_TRUE(makeSheet(o, 1, a));
  o.codes = 20;
  o.version_min = 1;
  o.version_max = 10;
  o.module_px = 4;
  ASSERT_TRUE(makeSheet(o, 0, b));
  auto texts = [](const Sheet& s, vision::Decoder& d) {
    std::vector<std::string> t;
    for (const auto& c : d.decode(s.image).codes) t.push_back(c.text);
    std::sort(t.begin(), t.end());
    return t;
  };
  for (const char* name : {"seed", "zbar", "zxing"}) {
    auto fresh = makeDecoder(name, {});
    const std::vector<std::string> alone = texts(a, *fresh);
    auto used = makeDecoder(name, {});
    texts(b, *used);
    EXPECT_EQ(texts(a, *used), alone) << name;
  }
}

}  // namespace
}  // namespace waymark::dev
