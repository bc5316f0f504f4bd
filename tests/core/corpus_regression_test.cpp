// Regression floor on the real photographs of shared/corpus/qr-real: the seed backend must keep
// its rate and must never misread. Skipped, with a message, when the corpus is not there.
#include <gtest/gtest.h>

#include "camera/corpus_manifest.h"
#include "camera/image_file.h"
#include "testkit/corpus.h"
#include "vision/decoder.h"

namespace waymark {
namespace {

// Measured 113/119 (95.0 %) when committed; decoding does not depend on time, so the floor is
// the measurement (issue 15 asks for 95 %).
constexpr int kSeedFloor = 113;

TEST(RealCorpus, SeedKeepsItsRateWithNoMisreads) {
  const std::string dir = testkit::realCorpusDir();
  if (dir.empty()) GTEST_SKIP() << "shared/corpus/qr-real not found beside the source tree";
  std::vector<dev::CorpusItem> items;
  ASSERT_TRUE(dev::readCorpusManifest(dir, items));
  vision::SeedDecoder seed;
  int exact = 0, misreads = 0;
  for (const auto& it : items) {
    cv::Mat g;
    ASSERT_TRUE(dev::loadGrayImage(it.image_path, g)) << it.image_name;
    int good = 0;
    for (const auto& c : seed.decode(g).codes) {
      if (dev::corpusMatch(it, c.text)) ++good;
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

}  // namespace
}  // namespace waymark
