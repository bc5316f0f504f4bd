// Regression floor on the real photographs of shared/corpus/qr-real: the seed backend must keep
// its rate and must never misread. Skipped, with a message, when the corpus is not there.
#include <gtest/gtest.h>

#include "camera/corpus_manifest.h"
#include "camera/image_file.h"
#include "testkit/corpus.h"
#include "vision/decoder.h"
#include "vision/qr_pipeline.h"

namespace waymark {
namespace {

// Measured 114/119 (95.8 %) when last changed; decoding does not depend on time, so the floor is
// the measurement (issue 15 asks for 95 %, issue 29 for 114).
constexpr int kSeedFloor = 114;

TEST(RealCorpus, SeedKeepsItsRateWithNoMisreads) {
  const std::string dir = testkit::realCorpusDir();
  if (dir.empty()) GTEST_SKIP() << "shared/corpus/qr-real not found beside the source tree";
  std::vector<dev::CorpusItem> items;
  ASSERT_TRUE(dev::readCorpusManifest(dir, items));
  // Codes are counted: no time budget, so a busy machine reads what an idle one does.
  vision::QrPipelineParams untimed;
  untimed.retry.time_budget_ms = 0;
  vision::SeedDecoder seed(untimed);
  int exact = 0, misreads = 0;
  for (const auto& it : items) {
    cv::Mat g;
    ASSERT_TRUE(dev::loadGrayImage(it.image_path, g)) << it.image_name;
    int good = 0;
    for (const auto& c : seed.decode(g).codes) {
      if (dev::corpusMatch(it, c.text))
        ++good;
      else {
        ++misreads;
        ADD_FAILURE() << "misread " << it.image_name << ": " << c.text;
      }
    }
    exact += std::min(good, it.n_codes);
  }
  std::printf("seed on qr-real: %d/%zu exact, %d misreads\n", exact, items.size(), misreads);
  EXPECT_GE(exact, kSeedFloor);
  EXPECT_EQ(misreads, 0);
}

// The seed pipeline's trace of one photo of the corpus with the defaults; false when the corpus
// is not there (the photo failing to load is a test failure).
bool readPhoto(const std::string& name, vision::PipelineTrace& t) {
  const std::string dir = testkit::realCorpusDir();
  if (dir.empty()) return false;
  cv::Mat g;
  EXPECT_TRUE(dev::loadGrayImage(dir + "/" + name, g)) << name;
  t = vision::runQrPipeline(g, vision::QrPipelineParams{});
  return true;
}

// In this photo the posture order puts a chance triple (two finders and a dark blob) before the
// symbol. It gets its plain binary reading and nothing more; the symbol then reads at once, and
// the chance triple's retries (five readings before) are never needed.
TEST(RealCorpus, AChanceTripleTriedBeforeTheSymbolGetsOnlyItsPlainReading) {
  vision::PipelineTrace t;
  if (!readPhoto("zxing-qrcode-3/21.png", t))
    GTEST_SKIP() << "shared/corpus/qr-real not found beside the source tree";
  ASSERT_EQ(t.decoded.size(), 1u);
  ASSERT_FALSE(t.passes.empty());
  const auto& codes = t.passes[0].codes;
  ASSERT_GE(codes.size(), 2u);
  EXPECT_FALSE(codes[0].decode.status);
  EXPECT_EQ(codes[0].readings, 1);
  EXPECT_TRUE(codes[1].decode.status);
  EXPECT_EQ(codes[1].read_by, "edge grid of 45 modules, binary");
}

// #940 is a QR Model 1 symbol (1 px a module). Its first reading says so, and nothing else in
// the photo is tried: its other finder triples lie inside it. It cost 60 readings before.
TEST(RealCorpus, AModel1SymbolIsNamedAtItsFirstReading) {
  vision::PipelineTrace t;
  if (!readPhoto("zxing-cpp-qrcode-2/#940.png", t))
    GTEST_SKIP() << "shared/corpus/qr-real not found beside the source tree";
  EXPECT_TRUE(t.decoded.empty());
  EXPECT_NE(t.failure.find("QR Model 1"), std::string::npos) << t.failure;
  int tried = 0;
  for (const auto& pass : t.passes) tried += static_cast<int>(pass.codes.size());
  ASSERT_EQ(tried, 1);
  EXPECT_EQ(t.passes[0].codes[0].decode.status.code(), StatusCode::kUnsupported);
  EXPECT_EQ(t.passes[0].codes[0].readings, 1);
}

}  // namespace
}  // namespace waymark
