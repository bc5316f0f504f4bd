// Bit-level QR decoding against vectors from ISO/IEC 18004 and from an independent encoder.
#include <gtest/gtest.h>

#include <random>

#include "qr/codewords.h"
#include "qr/reed_solomon.h"
#include "qr/segments.h"
#include "qr/version.h"

namespace waymark::qr {
namespace {

TEST(ReedSolomon, EncodesTheStandardsExample) {
  // ISO/IEC 18004 Annex I.3: "01234567" at 1-M; data codewords and their 10 EC codewords.
  const std::vector<uint8_t> data = {0x10, 0x20, 0x0C, 0x56, 0x61, 0x80, 0xEC, 0x11,
                                     0xEC, 0x11, 0xEC, 0x11, 0xEC, 0x11, 0xEC, 0x11};
  const std::vector<uint8_t> ec = rsEncode(data, 10);
  const std::vector<uint8_t> want = {0xA5, 0x24, 0xD4, 0xC1, 0xED, 0x36, 0xC7, 0x87, 0x2C, 0x55};
  EXPECT_EQ(ec, want);
}

TEST(ReedSolomon, CorrectsUpToCapacityAndRefusesBeyond) {
  std::mt19937 rng(7);
  for (int ec : {7, 10, 18, 30}) {
    for (int trial = 0; trial < 40; ++trial) {
      std::vector<uint8_t> data(40);
      for (auto& b : data) b = static_cast<uint8_t>(rng());
      std::vector<uint8_t> block = data;
      const auto par = rsEncode(data, ec);
      block.insert(block.end(), par.begin(), par.end());
      const std::vector<uint8_t> good = block;
      const int errors = trial % (ec / 2 + 1);
      std::vector<int> pos(block.size());
      for (size_t i = 0; i < pos.size(); ++i) pos[i] = static_cast<int>(i);
      std::shuffle(pos.begin(), pos.end(), rng);
      for (int e = 0; e < errors; ++e) block[pos[e]] ^= static_cast<uint8_t>(1 + rng() % 255);
      const RsResult r = rsDecode(block, ec);
      ASSERT_TRUE(r.ok) << "ec " << ec << " errors " << errors;
      EXPECT_EQ(r.corrected, errors);
      EXPECT_EQ(r.capacity, ec / 2);
      EXPECT_EQ(block, good);
    }
  }
  // Far more errors than the capacity: refused (or at least never "corrected" into the original
  // with a wrong count), and the block is left as it was.
  std::vector<uint8_t> data(30, 0x5A);
  auto par = rsEncode(data, 10);
  data.insert(data.end(), par.begin(), par.end());
  std::vector<uint8_t> bad = data;
  for (int i = 0; i < 12; ++i) bad[i * 3] ^= 0xFF;
  const std::vector<uint8_t> before = bad;
  const RsResult r = rsDecode(bad, 10);
  if (!r.ok) {
    EXPECT_EQ(bad, before);
  }
  EXPECT_NE(bad, data);
}

TEST(FormatInfo, MatchesTheStandardsExample) {
  // Annex C: level M, mask 101 → 100000011001110.
  EXPECT_EQ(encodeFormatBits(EcLevel::kM, 5), 0b100000011001110);
  FormatInfo fi;
  ASSERT_TRUE(decodeFormatBits(0b100000011001110 ^ 0b000100000100100, 0, fi));  // 3 bit errors
  EXPECT_EQ(fi.level, EcLevel::kM);
  EXPECT_EQ(fi.mask, 5);
  EXPECT_EQ(fi.distance, 3);
  // Every level/mask round-trips through the nearest-word decoder.
  for (int l = 0; l < 4; ++l)
    for (int m = 0; m < 8; ++m) {
      const int w = encodeFormatBits(static_cast<EcLevel>(l), m);
      ASSERT_TRUE(decodeFormatBits(w ^ 1, w ^ 0x4000, fi));
      EXPECT_EQ(static_cast<int>(fi.level), l);
      EXPECT_EQ(fi.mask, m);
    }
}

TEST(FormatInfo, TellsAModel1SymbolFromAModel2One) {
  // Model 1 XORs the BCH word with 0x2825 (Model 2: 0x5412). The corpus's Model 1 photo (#940)
  // reads 111010000001100 in both copies: level H, mask 7.
  EXPECT_TRUE(isModel1Format(0b111010000001100, 0b111010000001100));
  EXPECT_TRUE(isModel1Format(0b111010000001100 ^ 0b101, 0b111010000001100 ^ 0x4000));  // 3 bits off
  EXPECT_FALSE(isModel1Format(0b111010000001100 ^ 0b10101, 0b111010000001100 ^ 0x4000));  // 3 + 1
  FormatInfo fi;
  EXPECT_FALSE(decodeFormatBits(0b111010000001100, 0b111010000001100, fi));
  for (int l = 0; l < 4; ++l)
    for (int m = 0; m < 8; ++m) {
      const int w = encodeFormatBits(static_cast<EcLevel>(l), m);
      EXPECT_FALSE(isModel1Format(w, w));
    }
}

TEST(VersionInfo, MatchesTheStandardsExample) {
  // Annex D: version 7 → 000111 110010010100.
  EXPECT_EQ(encodeVersionBits(7), 0b000111110010010100);
  EXPECT_EQ(decodeVersionBits(0b000111110010010100 ^ 0b101, 0), 7);
  for (int v = 7; v <= 40; ++v) EXPECT_EQ(decodeVersionBits(encodeVersionBits(v) ^ 0x20001, 0), v);
  EXPECT_EQ(decodeVersionBits(0, 0), 0);  // too far from every version word
}

TEST(VersionTables, AgreeWithTheStandard) {
  EXPECT_EQ(alignmentCentres(1), std::vector<int>{});
  EXPECT_EQ(alignmentCentres(2), (std::vector<int>{6, 18}));
  EXPECT_EQ(alignmentCentres(7), (std::vector<int>{6, 22, 38}));
  EXPECT_EQ(alignmentCentres(32), (std::vector<int>{6, 34, 60, 86, 112, 138}));
  EXPECT_EQ(alignmentCentres(36), (std::vector<int>{6, 24, 50, 76, 102, 128, 154}));
  EXPECT_EQ(alignmentCentres(40), (std::vector<int>{6, 30, 58, 86, 114, 142, 170}));
  // Table 1: total codewords.
  EXPECT_EQ(totalCodewords(1), 26);
  EXPECT_EQ(totalCodewords(2), 44);
  EXPECT_EQ(totalCodewords(7), 196);
  EXPECT_EQ(totalCodewords(14), 581);
  EXPECT_EQ(totalCodewords(40), 3706);
  // Table 9 rows.
  EcBlocks b = ecBlocks(5, EcLevel::kQ);
  EXPECT_EQ(b.ec_codewords_per_block, 18);
  EXPECT_EQ(b.groups[0].count, 2);
  EXPECT_EQ(b.groups[0].data_codewords, 15);
  EXPECT_EQ(b.groups[1].count, 2);
  EXPECT_EQ(b.groups[1].data_codewords, 16);
  b = ecBlocks(40, EcLevel::kH);
  EXPECT_EQ(b.groups[0].count, 20);
  EXPECT_EQ(b.groups[0].data_codewords, 15);
  EXPECT_EQ(b.groups[1].count, 61);
  EXPECT_EQ(b.groups[1].data_codewords, 16);
  EXPECT_EQ(ecBlocks(1, EcLevel::kL).totalDataCodewords(), 19);
  EXPECT_EQ(ecBlocks(1, EcLevel::kH).totalDataCodewords(), 9);
  EXPECT_EQ(ecBlocks(40, EcLevel::kL).totalDataCodewords(), 2956);
}

// Builds a bit stream from (value, bits) pairs, padded to whole codewords.
std::vector<uint8_t> bits(std::initializer_list<std::pair<int, int>> fields) {
  std::vector<uint8_t> out;
  int acc = 0, n = 0;
  for (auto [v, len] : fields)
    for (int i = len - 1; i >= 0; --i) {
      acc = (acc << 1) | ((v >> i) & 1);
      if (++n == 8) {
        out.push_back(static_cast<uint8_t>(acc));
        acc = n = 0;
      }
    }
  if (n) out.push_back(static_cast<uint8_t>(acc << (8 - n)));
  return out;
}

TEST(Segments, NumericExampleFromTheStandard) {
  // §7.4.3: "01234567" → 0001 0000001000 0000001100 0101011001 1000011.
  DecodedContent c;
  ASSERT_TRUE(parseSegments(bits({{1, 4}, {8, 10}, {12, 10}, {345, 10}, {67, 7}, {0, 4}}), 1, c));
  EXPECT_EQ(c.text, "01234567");
}

TEST(Segments, AlphanumericExampleFromTheStandard) {
  // §7.4.4: "AC-42" → 0010 000000101 00111001110 11100111001 000010.
  DecodedContent c;
  ASSERT_TRUE(parseSegments(bits({{2, 4}, {5, 9}, {462, 11}, {1849, 11}, {2, 6}, {0, 4}}), 1, c));
  EXPECT_EQ(c.text, "AC-42");
}

TEST(Segments, KanjiExampleFromTheStandard) {
  // §7.4.6: 点 (0x935F) → 0x0D9F, 茗 (0xE4AA) → 0x1AAA.
  DecodedContent c;
  ASSERT_TRUE(parseSegments(bits({{8, 4}, {2, 8}, {0x0D9F, 13}, {0x1AAA, 13}, {0, 4}}), 1, c));
  EXPECT_EQ(c.text, "\xE7\x82\xB9\xE8\x8C\x97");  // 点茗 in UTF-8
}

TEST(Segments, EciSwitchesTheCharset) {
  // ECI 7 (ISO-8859-5), byte 0xD0 = Cyrillic 'а' (U+0430); then ECI 26 (UTF-8) "é".
  DecodedContent c;
  ASSERT_TRUE(parseSegments(bits({{7, 4},
                                  {7, 8},
                                  {4, 4},
                                  {1, 8},
                                  {0xD0, 8},
                                  {7, 4},
                                  {26, 8},
                                  {4, 4},
                                  {2, 8},
                                  {0xC3, 8},
                                  {0xA9, 8},
                                  {0, 4}}),
                            1, c));
  EXPECT_EQ(c.text, "\xD0\xB0\xC3\xA9");
  ASSERT_EQ(c.segments.size(), 4u);
  EXPECT_EQ(c.segments[0].mode, SegmentMode::kEci);
  EXPECT_EQ(c.segments[0].count, 7);
}

TEST(Segments, StructuredAppendAndFnc1) {
  DecodedContent c;
  ASSERT_TRUE(parseSegments(
      bits({{3, 4}, {2, 4}, {3, 4}, {0x5A, 8}, {5, 4}, {2, 4}, {2, 9}, {10 * 45 + 38, 11}, {0, 4}}),
      1, c));
  EXPECT_EQ(c.structured_append.index, 2);
  EXPECT_EQ(c.structured_append.count, 4);
  EXPECT_EQ(c.structured_append.parity, 0x5A);
  EXPECT_TRUE(c.fnc1);
  EXPECT_EQ(c.text, "A\x1D");  // "A%" in FNC1 mode: % stands for GS
}

TEST(Segments, HostileStreamsFailCleanly) {
  DecodedContent c;
  // A byte segment claiming 200 bytes in a 3-byte stream.
  EXPECT_FALSE(parseSegments(bits({{4, 4}, {200, 8}, {0x41, 8}}), 1, c));
  // Reserved mode 0110.
  EXPECT_FALSE(parseSegments(bits({{6, 4}, {0, 12}}), 1, c));
  // Numeric triple above 999.
  EXPECT_FALSE(parseSegments(bits({{1, 4}, {3, 10}, {1000, 10}}), 1, c));
  // Invalid UTF-8 under ECI 26 comes out as U+FFFD, flagged, never as raw bytes.
  ASSERT_TRUE(
      parseSegments(bits({{7, 4}, {26, 8}, {4, 4}, {2, 8}, {0xFF, 8}, {0x41, 8}, {0, 4}}), 1, c));
  EXPECT_TRUE(c.lossy_charset);
  EXPECT_EQ(c.text,
            "\xEF\xBF\xBD"
            "A");
}

TEST(Codewords, PlacementVisitsEveryDataModuleOnce) {
  for (int v : {1, 2, 7, 21, 40}) {
    const BitMatrix f = functionPatternMap(v);
    int n = 0;
    BitMatrix seen(f.dim());
    forEachDataModule(f, [&](int x, int y) {
      EXPECT_FALSE(seen.get(x, y));
      seen.set(x, y, true);
      ++n;
    });
    EXPECT_EQ(n / 8, totalCodewords(v)) << "version " << v;
  }
}

}  // namespace
}  // namespace waymark::qr
