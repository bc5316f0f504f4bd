// Whole symbols from libqrencode (an independent encoder) decode exactly: every version 1–40 ×
// EC level × mask, every segment mode, ECI, structured append, mirrored symbols.
#include <gtest/gtest.h>

#include "decoders/qr_writer.h"
#include "qr/codewords.h"
#include "qr/qr_decoder.h"
#include "testkit/qr_render.h"

namespace waymark::qr {
namespace {

using testkit::encode;

// Text that fills a good part of the symbol's capacity, so every block carries data.
std::string payloadFor(int version, EcLevel level) {
  const int bytes = ecBlocks(version, level).totalDataCodewords() - 3 - (version >= 10 ? 1 : 0);
  std::string s;
  for (int i = 0; static_cast<int>(s.size()) < bytes; ++i)
    s += static_cast<char>('a' + (i * 7 + version) % 26);
  return s;
}

TEST(Symbols, EveryVersionLevelAndMaskDecodes) {
  int decoded = 0, total = 0;
  for (int v = 1; v <= 40; ++v)
    for (int l = 0; l < 4; ++l)
      for (int mask = 0; mask < 8; ++mask) {
        const EcLevel level = static_cast<EcLevel>(l);
        const std::string text = payloadFor(v, level);
        const BitMatrix m = encode(text, v, level, mask, dev::QrInputMode::kByte);
        ++total;
        if (m.dim() != dimensionForVersion(v)) {
          ADD_FAILURE() << "encoder gave another size for v" << v;
          continue;
        }
        const QrDecodeResult r = decodeBitMatrix(m);
        EXPECT_TRUE(r.status) << "v" << v << " " << ecLevelName(level) << " mask " << mask << ": "
                              << r.status.text();
        if (!r.status) continue;
        EXPECT_EQ(r.content.text, text);
        EXPECT_EQ(r.version, v);
        EXPECT_EQ(r.ec_level, level);
        EXPECT_EQ(r.mask, mask);
        EXPECT_EQ(r.corrected, 0);
        decoded += r.content.text == text;
      }
  EXPECT_EQ(decoded, total);
}

TEST(Symbols, CorrectsDamageUpToTheLevel) {
  // Flip whole codewords' worth of modules in the data region: H corrects ~30 %.
  const std::string text = "WAYMARK DAMAGE TEST 0123456789";
  BitMatrix m = encode(text, 3, EcLevel::kH, 2);
  // Blot a 5x5 square in the lower right data area (about 3-4 codewords).
  for (int y = 16; y < 21; ++y)
    for (int x = 16; x < 21; ++x) m.flip(x, y);
  const QrDecodeResult r = decodeBitMatrix(m);
  ASSERT_TRUE(r.status) << r.status.text();
  EXPECT_EQ(r.content.text, text);
  EXPECT_GT(r.corrected, 0);
  EXPECT_FALSE(r.corrected_positions.empty());
}

TEST(Symbols, EachSegmentMode) {
  struct Case {
    std::string data;
    dev::QrInputMode mode;
    std::string expect;
  };
  const Case cases[] = {
      {"31415926535897932384626", dev::QrInputMode::kNumeric, "31415926535897932384626"},
      {"HELLO WORLD $%*+-./:", dev::QrInputMode::kAlphanumeric, "HELLO WORLD $%*+-./:"},
      {"bytes \x01 and ~", dev::QrInputMode::kByte, "bytes \x01 and ~"},
      // 日本 in Shift_JIS: 93FA 967B.
      {"\x93\xFA\x96\x7B", dev::QrInputMode::kKanji, "\xE6\x97\xA5\xE6\x9C\xAC"},
  };
  for (const Case& c : cases) {
    const BitMatrix m = encode(c.data, 2, EcLevel::kM, -1, c.mode);
    const QrDecodeResult r = decodeBitMatrix(m);
    ASSERT_TRUE(r.status) << r.status.text();
    EXPECT_EQ(r.content.text, c.expect);
  }
}

TEST(Symbols, GuessesShiftJisAndUtf8InByteSegments) {
  // Byte mode without ECI: Shift_JIS bytes and UTF-8 bytes both come out as UTF-8 text.
  const BitMatrix a =
      encode("\x83\x65\x83\x58\x83\x67", 2, EcLevel::kM, -1, dev::QrInputMode::kByte);
  EXPECT_EQ(decodeBitMatrix(a).content.text, "\xE3\x83\x86\xE3\x82\xB9\xE3\x83\x88");  // テスト
  const BitMatrix b = encode("caf\xC3\xA9", 1, EcLevel::kM, -1, dev::QrInputMode::kByte);
  EXPECT_EQ(decodeBitMatrix(b).content.text, "caf\xC3\xA9");
  const BitMatrix c = encode("caf\xE9", 1, EcLevel::kM, -1, dev::QrInputMode::kByte);
  EXPECT_EQ(decodeBitMatrix(c).content.text, "caf\xC3\xA9");  // ISO-8859-1 é
}

TEST(Symbols, EciHeaderFromTheEncoder) {
  dev::QrWriteRequest req;
  req.data = "\xA4";  // ISO-8859-15 (ECI 17): €
  req.eci = 17;
  req.mode = dev::QrInputMode::kByte;
  req.version = 1;
  BitMatrix m;
  ASSERT_TRUE(dev::writeQr(req, m));
  const QrDecodeResult r = decodeBitMatrix(m);
  ASSERT_TRUE(r.status) << r.status.text();
  EXPECT_EQ(r.content.text, "\xE2\x82\xAC");
}

TEST(Symbols, StructuredAppendParts) {
  const std::string text =
      "Structured append splits one message over several symbols, "
      "each with index, count and parity.";
  std::vector<BitMatrix> parts;
  ASSERT_TRUE(dev::writeQrStructured(text, 2, EcLevel::kL, parts));
  ASSERT_GE(parts.size(), 2u);
  std::string joined;
  int parity = -1;
  for (size_t i = 0; i < parts.size(); ++i) {
    const QrDecodeResult r = decodeBitMatrix(parts[i]);
    ASSERT_TRUE(r.status) << r.status.text();
    EXPECT_EQ(r.content.structured_append.index, static_cast<int>(i));
    EXPECT_EQ(r.content.structured_append.count, static_cast<int>(parts.size()));
    if (parity < 0) parity = r.content.structured_append.parity;
    EXPECT_EQ(r.content.structured_append.parity, parity);
    joined += r.content.text;
  }
  EXPECT_EQ(joined, text);
  int x = 0;
  for (unsigned char ch : text) x ^= ch;
  EXPECT_EQ(parity, x);
}

TEST(Symbols, MirroredSymbolIsReadAndFlagged) {
  const BitMatrix m = encode("MIRROR", 1, EcLevel::kQ, 3);
  const QrDecodeResult r = decodeBitMatrix(m.transposed());
  ASSERT_TRUE(r.status) << r.status.text();
  EXPECT_TRUE(r.mirrored);
  EXPECT_EQ(r.content.text, "MIRROR");
}

TEST(Symbols, RepairedMatrixIsTheSymbolAsWritten) {
  // Damage within the level's capacity (data modules and a format bit): the decode reports the
  // matrix as libqrencode wrote it, in the orientation it was read, mirrored or not.
  const BitMatrix clean = encode("WM:12:-140:50", 2, EcLevel::kQ);
  ASSERT_EQ(clean.dim(), 25);
  BitMatrix damaged = clean;
  for (auto [x, y] : {std::pair{22, 22}, {12, 14}, {16, 10}, {10, 22}, {22, 12}, {2, 8}})
    damaged.flip(x, y);
  const QrDecodeResult r = decodeBitMatrix(damaged);
  ASSERT_TRUE(r.status) << r.status.text();
  EXPECT_GT(r.corrected, 0);
  EXPECT_TRUE(r.repaired == clean);
  const QrDecodeResult t = decodeBitMatrix(damaged.transposed());
  ASSERT_TRUE(t.status) << t.status.text();
  EXPECT_TRUE(t.mirrored);
  EXPECT_TRUE(t.repaired == clean.transposed());
}

TEST(Symbols, FunctionPatternAgreementTellsASymbolFromClutter) {
  const BitMatrix m = encode("WM:3:140:280", 3, EcLevel::kM);
  EXPECT_DOUBLE_EQ(functionPatternAgreement(m), 1.0);
  EXPECT_DOUBLE_EQ(functionPatternAgreement(m.transposed()), 1.0);
  // Random modules (a grid on the wrong place) agree about half the time.
  BitMatrix noise(m.dim());
  uint32_t state = 12345;
  for (int y = 0; y < noise.dim(); ++y)
    for (int x = 0; x < noise.dim(); ++x) {
      state = state * 1664525u + 1013904223u;
      noise.set(x, y, (state >> 16) & 1);
    }
  EXPECT_LT(functionPatternAgreement(noise), 0.65);
  // A grid slipped by one module reads the finders' rings wrong.
  BitMatrix slipped(m.dim());
  for (int y = 0; y < m.dim(); ++y)
    for (int x = 0; x + 1 < m.dim(); ++x) slipped.set(x, y, m.get(x + 1, y));
  EXPECT_LT(functionPatternAgreement(slipped), 0.7);
}

TEST(Symbols, AModel1SymbolIsNamedAndAMisplacedGridIsNot) {
  // libqrencode's symbol with its format words rewritten as Model 1's is named as one, not as
  // corrupt; the same words on a grid that misses the fixed modules are only an unreadable format.
  BitMatrix m1 = encode("WM:12:-140:50", 2, EcLevel::kQ);
  writeFormatBits(m1, 0b111010000001100);
  const QrDecodeResult r = decodeBitMatrix(m1);
  EXPECT_EQ(r.status.code(), StatusCode::kUnsupported) << r.status.text();
  EXPECT_NE(r.status.text().find("Model 1"), std::string::npos);
  BitMatrix slipped(m1.dim());
  for (int y = 0; y < m1.dim(); ++y)
    for (int x = 0; x + 1 < m1.dim(); ++x) slipped.set(x, y, m1.get(x + 1, y));
  writeFormatBits(slipped, 0b111010000001100);
  EXPECT_EQ(decodeBitMatrix(slipped).status.code(), StatusCode::kCorrupt);
}

TEST(Symbols, GarbageMatrixFailsWithAReason) {
  BitMatrix m(25);
  for (int y = 0; y < 25; ++y)
    for (int x = 0; x < 25; ++x) m.set(x, y, (x * 7 + y * 13) % 3 == 0);
  const QrDecodeResult r = decodeBitMatrix(m);
  EXPECT_FALSE(r.status);
  EXPECT_FALSE(r.status.message().empty());
}

}  // namespace
}  // namespace waymark::qr
