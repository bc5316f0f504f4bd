// Every code in the picture (issue 29): pages of many codes from the sheet generator (libqrencode's
// symbols, photographed), read whole; and the corpus manifest's multi-code forms and scoring.
#include <cstdio>
#include <fstream>
#include <set>

#include <gtest/gtest.h>

#include <sys/stat.h>

#include "camera/corpus_manifest.h"
#include "decoders/code_sheet.h"
#include "vision/qr_pipeline.h"
#include "vision/triple_reading.h"

#include <opencv2/imgproc.hpp>

namespace waymark {
namespace {

// Codes are counted, so nothing may depend on the machine's speed: no time budget.
vision::QrPipelineParams untimed() {
  vision::QrPipelineParams p;
  p.retry.time_budget_ms = 0;
  return p;
}

struct Reading {
  int found = 0, misreads = 0;
};

Reading readSheet(const dev::Sheet& sheet, const vision::QrPipelineParams& p) {
  std::set<std::string> want;
  for (const auto& c : sheet.codes) want.insert(c.text);
  Reading r;
  std::set<std::string> seen;
  for (const auto& s : vision::runQrPipeline(sheet.image, p).decoded) {
    if (!want.count(s.text))
      ++r.misreads;
    else if (seen.insert(s.text).second)
      ++r.found;
  }
  return r;
}

dev::SheetOptions sheetOptions(int codes, int version_min, int version_max, double module_px,
                               bool photograph, uint64_t seed = 1) {
  dev::SheetOptions o;
  o.codes = codes;
  o.version_min = version_min;
  o.version_max = version_max;
  o.module_px = module_px;
  o.photograph = photograph;
  o.seed = seed;
  return o;
}

dev::Sheet page(const dev::SheetOptions& o, int index) {
  dev::Sheet sheet;
  const Status st = dev::makeSheet(o, index, sheet);
  EXPECT_TRUE(st) << st.text();
  return sheet;
}

TEST(ManyCodes, APhotographedPageOfFortyCodesIsReadWhole) {
  // Versions 1–6 at 3–4.5 px per module, turned, in perspective, bent, blurred, unevenly lit,
  // with glare, noise and JPEG. Before neighbour grouping and the uncapped budgets the pipeline
  // read at most 8 codes of a picture.
  const dev::SheetOptions o = sheetOptions(40, 1, 6, 3, true, 11);
  for (int index = 0; index < 2; ++index) {
    const dev::Sheet sheet = page(o, index);
    const Reading r = readSheet(sheet, untimed());
    std::printf("page %d (%s): %d/40\n", index, sheet.effects.c_str(), r.found);
    EXPECT_GE(r.found, 39) << sheet.effects;
    EXPECT_EQ(r.misreads, 0);
  }
}

TEST(ManyCodes, TwoHundredCodesOnAFlatPageAreAllRead) {
  const dev::Sheet sheet = page(sheetOptions(200, 1, 3, 3, false), 0);
  const Reading r = readSheet(sheet, untimed());
  EXPECT_EQ(r.found, 200);
  EXPECT_EQ(r.misreads, 0);
  // A cap, when set, is kept.
  vision::QrPipelineParams capped = untimed();
  capped.posture.max_codes = 5;
  EXPECT_EQ(vision::runQrPipeline(sheet.image, capped).decoded.size(), 5u);
}

TEST(ManyCodes, ASpentTimeBudgetStopsThePageAndSaysSo) {
  const dev::Sheet sheet = page(sheetOptions(200, 1, 3, 3, false), 0);
  vision::QrPipelineParams p;
  p.retry.time_budget_ms = 1e-3;  // spent before the first pass
  const vision::PipelineTrace t = vision::runQrPipeline(sheet.image, p);
  EXPECT_TRUE(t.decoded.empty());
  EXPECT_TRUE(t.triples_left);
  EXPECT_EQ(t.failure, "time budget spent");
}

TEST(ManyCodes, TheSheetsCornersAreWhereTheDecoderFindsTheCodes) {
  const dev::Sheet sheet = page(sheetOptions(12, 1, 4, 4, true), 3);
  ASSERT_EQ(sheet.codes.size(), 12u);
  int matched = 0;
  for (const auto& s : vision::runQrPipeline(sheet.image, untimed()).decoded)
    for (const auto& c : sheet.codes)
      if (c.text == s.text) {
        ++matched;
        for (int k = 0; k < 4; ++k)
          EXPECT_LT(cv::norm(c.corners[k] - s.corners[k]), 4.0) << c.text << " corner " << k;
      }
  EXPECT_EQ(matched, 12);
}

std::string tempDir(const char* name) {
  const std::string d = std::string(::testing::TempDir()) + name;
  ::mkdir(d.c_str(), 0755);
  return d;
}

TEST(CorpusManifest, AnExpectedFileOfSeveralLinesHoldsOneCodePerLine) {
  const std::string d = tempDir("wm_manifest_lines");
  std::ofstream(d + "/manifest.tsv") << "image\texpected\tn_codes\tmatch\n"
                                     << "a.png\ta.txt\t3\texact\n"
                                     << "b.png\tb.txt\t1\texact\n";
  std::ofstream(d + "/a.txt") << "one\ntwo\nthree\n";
  std::ofstream(d + "/b.txt") << "just one\n";
  std::vector<dev::CorpusItem> items;
  ASSERT_TRUE(dev::readCorpusManifest(d, items));
  ASSERT_EQ(items.size(), 2u);
  EXPECT_EQ(items[0].texts, (std::vector<std::string>{"one", "two", "three"}));
  EXPECT_EQ(items[1].texts, (std::vector<std::string>{"just one"}));
  // Found twice is an extra; a text of no code (positions unknown) is a misread.
  const dev::CodeScore s = dev::scoreCodes(items[0], {"two", "one", "two", "four"}, {});
  EXPECT_EQ(s.found, 2);
  EXPECT_EQ(s.extras, 1);
  EXPECT_EQ(s.misreads, 1);
  EXPECT_EQ(s.missed, (std::vector<size_t>{2}));
}

TEST(CorpusManifest, RowsThatContradictThemselvesAreRefusedWithTheirLine) {
  const std::string d = tempDir("wm_manifest_bad");
  std::ofstream(d + "/a.txt") << "one\ntwo\nthree\n";
  auto refused = [&](const std::string& row, const std::string& why) {
    std::ofstream(d + "/manifest.tsv") << "image\texpected\tn_codes\tmatch\n" << row << "\n";
    std::vector<dev::CorpusItem> items;
    const Status st = dev::readCorpusManifest(d, items);
    EXPECT_FALSE(st) << row;
    EXPECT_NE(st.text().find(why), std::string::npos) << st.text();
    EXPECT_NE(st.text().find("manifest.tsv:2"), std::string::npos) << st.text();
  };
  refused("a.png\ta.txt\t5\texact", "n_codes says 5 but the expected file has 3 lines");
  refused("a.png\ta.txt\t2\tlines", "n_codes says 2");
  refused("a.png\ta.txt\tx\texact", "n_codes must be a whole number");
  refused("a.png\ta.txt\t0\texact", "n_codes must be a whole number");
  refused("a.png\ta.txt\t3\tfuzzy", "match must be exact, substring or lines");
}

TEST(CorpusManifest, JsonRowsGiveTextsAndCornersAndAnUnlabelledCodeIsAnExtra) {
  const std::string d = tempDir("wm_manifest_json");
  std::ofstream(d + "/manifest.jsonl")
      << "{\"image\": \"p.jpg\", \"codes\": [{\"text\": \"A\", \"corners\": [[0, 0], [10, 0], "
         "[10, 10], [0, 10]]}, {\"text\": \"B\", \"corners\": [[20, 0], [30, 0], [30, 10], [20, "
         "10]]}]}\n";
  std::vector<dev::CorpusItem> items;
  ASSERT_TRUE(dev::readCorpusManifest(d, items));
  ASSERT_EQ(items.size(), 1u);
  EXPECT_EQ(items[0].n_codes, 2);
  ASSERT_EQ(items[0].corners.size(), 2u);
  const std::array<cv::Point2f, 4> on_b = {cv::Point2f(21, 1), {29, 1}, {29, 9}, {21, 9}};
  const std::array<cv::Point2f, 4> elsewhere = {cv::Point2f(50, 50), {60, 50}, {60, 60}, {50, 60}};
  const std::array<cv::Point2f, 4> on_a = {cv::Point2f(1, 1), {9, 1}, {9, 9}, {1, 9}};
  // "C" where B is labelled is a misread; "D" where nothing is, an extra.
  const dev::CodeScore s = dev::scoreCodes(items[0], {"A", "C", "D"}, {on_a, on_b, elsewhere});
  EXPECT_EQ(s.found, 1);
  EXPECT_EQ(s.misreads, 1);
  EXPECT_EQ(s.extras, 1);
  // A row that is not one is refused with its line.
  std::ofstream(d + "/manifest.jsonl") << "{\"image\": \"p.jpg\", \"codes\": [{\"txt\": 1}]}\n";
  const Status st = dev::readCorpusManifest(d, items);
  EXPECT_FALSE(st);
  EXPECT_NE(st.text().find("manifest.jsonl:1"), std::string::npos) << st.text();
}

// Versions 10–40 at 3–4.5 px per module, photographed on a page that bows by up to 3 %: the
// version information read beside the finders gives the size, and the largest symbols read
// through their alignment lattice.
TEST(HighVersions, PhotographedPagesOfLargeSymbolsAtThreePixelsAModuleAreRead) {
  const dev::SheetOptions o = sheetOptions(2, 10, 40, 3, true, 21);
  int found = 0, misreads = 0, lattice = 0;
  for (int index = 0; index < 8; ++index) {
    const dev::Sheet sheet = page(o, index);
    const Reading r = readSheet(sheet, untimed());
    found += r.found;
    misreads += r.misreads;
    const vision::PipelineTrace t = vision::runQrPipeline(sheet.image, untimed());
    for (const auto& ref : t.decoded_from)
      lattice += t.passes[ref.pass].codes[ref.code].read_by.rfind("alignment-lattice", 0) == 0;
  }
  std::printf("high versions: %d/16, %d through the lattice\n", found, lattice);
  EXPECT_GE(found, 15);
  EXPECT_EQ(misreads, 0);
  EXPECT_GE(lattice, 1);
}

// The version beside the finders, when the finder spacing puts the size two versions off.
TEST(HighVersions, TheVersionInformationBesideTheFindersGivesTheSize) {
  const dev::Sheet sheet = page(sheetOptions(1, 32, 32, 3, false), 0);
  ASSERT_EQ(sheet.codes.size(), 1u);
  const auto& q = sheet.codes[0].corners;  // the symbol's own TL, TR, BR, BL
  const float dim = 17 + 4 * 32;
  auto at = [&](float u, float v) {
    return q[0] + (q[1] - q[0]) * (u / dim) + (q[3] - q[0]) * (v / dim);
  };
  vision::CodePosture cp;
  cp.tl_c = at(3.5f, 3.5f);
  cp.tr_c = at(dim - 3.5f, 3.5f);
  cp.bl_c = at(3.5f, dim - 3.5f);
  cp.estimated_dim = 17 + 4 * 30;
  cv::Mat bin;
  cv::threshold(sheet.image, bin, 128, 255, cv::THRESH_BINARY_INV);
  EXPECT_EQ(vision::versionNearFinders(bin, cp, 3, 3), 32);
  // A module size 6 % off is still read; a blank page has no version.
  EXPECT_EQ(vision::versionNearFinders(bin, cp, 3.18, 3.18), 32);
  EXPECT_EQ(vision::versionNearFinders(cv::Mat::zeros(bin.size(), CV_8UC1), cp, 3, 3), 0);
}

}  // namespace
}  // namespace waymark
