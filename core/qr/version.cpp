#include "qr/version.h"

#include <algorithm>
#include <array>
#include <bitset>
#include <climits>
#include <cstdlib>
#include <utility>

namespace waymark::qr {
namespace {

// Table 9, per level L, M, Q, H and version 1–40: EC codewords per block and number of blocks.
// The data codewords follow: the symbol's total codewords are split as evenly as possible over the
// blocks, the longer blocks last (§7.5.1, note 2 of Table 9).
constexpr int kEcPerBlock[4][41] = {
    {0,  7,  10, 15, 20, 26, 18, 20, 24, 30, 18, 20, 24, 26, 30, 22, 24, 28, 30, 28, 28,
     28, 28, 30, 30, 26, 28, 30, 30, 30, 30, 30, 30, 30, 30, 30, 30, 30, 30, 30, 30},
    {0,  10, 16, 26, 18, 24, 16, 18, 22, 22, 26, 30, 22, 22, 24, 24, 28, 28, 26, 26, 26,
     26, 28, 28, 28, 28, 28, 28, 28, 28, 28, 28, 28, 28, 28, 28, 28, 28, 28, 28, 28},
    {0,  13, 22, 18, 26, 18, 24, 18, 22, 20, 24, 28, 26, 24, 20, 30, 24, 28, 28, 26, 30,
     28, 30, 30, 30, 30, 28, 30, 30, 30, 30, 30, 30, 30, 30, 30, 30, 30, 30, 30, 30},
    {0,  17, 28, 22, 16, 22, 28, 26, 26, 24, 28, 24, 28, 22, 24, 24, 30, 28, 28, 26, 28,
     30, 24, 30, 30, 30, 30, 30, 30, 30, 30, 30, 30, 30, 30, 30, 30, 30, 30, 30, 30},
};
constexpr int kNumBlocks[4][41] = {
    {0, 1, 1, 1,  1,  1,  2,  2,  2,  2,  4,  4,  4,  4,  4,  6,  6,  6,  6,  7, 8,
     8, 9, 9, 10, 12, 12, 12, 13, 14, 15, 16, 17, 18, 19, 19, 20, 21, 22, 24, 25},
    {0,  1,  1,  1,  2,  2,  4,  4,  4,  5,  5,  5,  8,  9,  9,  10, 10, 11, 13, 14, 16,
     17, 17, 18, 20, 21, 23, 25, 26, 28, 29, 31, 33, 35, 37, 38, 40, 43, 45, 47, 49},
    {0,  1,  1,  2,  2,  4,  4,  6,  6,  8,  8,  8,  10, 12, 16, 12, 17, 16, 18, 21, 20,
     23, 23, 25, 27, 29, 34, 34, 35, 38, 40, 43, 45, 48, 51, 53, 56, 59, 62, 65, 68},
    {0,  1,  1,  2,  4,  4,  4,  5,  6,  8,  8,  11, 11, 16, 16, 18, 16, 19, 21, 25, 25,
     25, 34, 30, 32, 35, 37, 40, 42, 45, 48, 51, 54, 57, 60, 63, 66, 70, 74, 77, 81},
};

int bchRemainder(int value, int generator, int generator_degree) {
  int v = value << generator_degree;
  for (int bit = 31; bit >= generator_degree; --bit)
    if (v & (1 << bit)) v ^= generator << (bit - generator_degree);
  return v;
}

int popcount(int v) {
  return static_cast<int>(std::bitset<32>(static_cast<unsigned>(v)).count());
}

}  // namespace

const char* ecLevelName(EcLevel level) {
  switch (level) {
    case EcLevel::kL:
      return "L";
    case EcLevel::kM:
      return "M";
    case EcLevel::kQ:
      return "Q";
    case EcLevel::kH:
      return "H";
  }
  return "?";
}

int versionForDimension(int dim) {
  if (dim < 21 || dim > 177 || (dim - 17) % 4 != 0) return 0;
  return (dim - 17) / 4;
}

std::vector<int> alignmentCentres(int version) {
  if (version < 2 || version > kMaxVersion) return {};
  // Annex E: the centres are evenly spaced from column 6 to dim−7, with an even step; version 32
  // is the one exception (step 26).
  const int count = version / 7 + 2;
  const int dim = dimensionForVersion(version);
  const int step = version == 32 ? 26 : (version * 4 + count * 2 + 1) / (count * 2 - 2) * 2;
  std::vector<int> c(count);
  c[0] = 6;
  for (int i = count - 1, pos = dim - 7; i >= 1; --i, pos -= step) c[i] = pos;
  return c;
}

EcBlocks ecBlocks(int version, EcLevel level) {
  EcBlocks b;
  if (version < kMinVersion || version > kMaxVersion) return b;
  const int li = static_cast<int>(level);
  const int blocks = kNumBlocks[li][version];
  b.ec_codewords_per_block = kEcPerBlock[li][version];
  const int total = totalCodewords(version);
  const int short_len = total / blocks;
  const int long_count = total % blocks;
  b.groups[0] = {blocks - long_count, short_len - b.ec_codewords_per_block};
  b.groups[1] = {long_count, short_len + 1 - b.ec_codewords_per_block};
  return b;
}

int totalCodewords(int version) {
  if (version < kMinVersion || version > kMaxVersion) return 0;
  static const std::array<int, kMaxVersion + 1> kTotals = [] {
    std::array<int, kMaxVersion + 1> t{};
    for (int v = kMinVersion; v <= kMaxVersion; ++v) {
      const BitMatrix f = functionPatternMap(v);
      int free_modules = 0;
      for (int y = 0; y < f.dim(); ++y)
        for (int x = 0; x < f.dim(); ++x) free_modules += f.get(x, y) ? 0 : 1;
      t[v] = free_modules / 8;  // remainder bits (0, 3, 4 or 7) carry nothing
    }
    return t;
  }();
  return kTotals[version];
}

BitMatrix functionPatternMap(int version) {
  const int dim = dimensionForVersion(version);
  BitMatrix m(dim);
  auto region = [&m](int x0, int y0, int w, int h) {
    for (int y = y0; y < y0 + h; ++y)
      for (int x = x0; x < x0 + w; ++x) m.set(x, y, true);
  };
  // Finders, separators and the format information beside them (the dark module is inside the
  // bottom-left region).
  region(0, 0, 9, 9);
  region(dim - 8, 0, 8, 9);
  region(0, dim - 8, 9, 8);
  // Timing patterns.
  region(6, 9, 1, dim - 17);
  region(9, 6, dim - 17, 1);
  // Alignment patterns, except where they would overlap a finder.
  const std::vector<int> c = alignmentCentres(version);
  const int n = static_cast<int>(c.size());
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      if ((i == 0 && j == 0) || (i == 0 && j == n - 1) || (i == n - 1 && j == 0)) continue;
      region(c[j] - 2, c[i] - 2, 5, 5);
    }
  // Version information.
  if (version >= 7) {
    region(dim - 11, 0, 3, 6);
    region(0, dim - 11, 6, 3);
  }
  return m;
}

double functionPatternAgreement(const BitMatrix& m) {
  const int dim = m.dim();
  if (dim < 21) return 0;
  int agree = 0, total = 0;
  auto expect = [&](int x, int y, bool dark) {
    agree += m.get(x, y) == dark;
    ++total;
  };
  for (auto [ox, oy] : {std::pair{0, 0}, {dim - 7, 0}, {0, dim - 7}}) {
    for (int y = 0; y < 7; ++y)
      for (int x = 0; x < 7; ++x)
        expect(ox + x, oy + y, std::max(std::abs(x - 3), std::abs(y - 3)) != 2);
    // The separator: the light ring one module outside the finder, inside the symbol.
    const int sx = ox == 0 ? 7 : ox - 1, sy = oy == 0 ? 7 : oy - 1;
    for (int k = 0; k < 8; ++k) {
      expect(sx, oy == 0 ? k : dim - 1 - k, false);
      expect(ox == 0 ? k : dim - 1 - k, sy, false);
    }
  }
  for (int k = 8; k < dim - 8; ++k) {
    expect(k, 6, k % 2 == 0);
    expect(6, k, k % 2 == 0);
  }
  return static_cast<double>(agree) / total;
}

bool maskBit(int mask, int i, int j) {
  switch (mask) {
    case 0:
      return (i + j) % 2 == 0;
    case 1:
      return i % 2 == 0;
    case 2:
      return j % 3 == 0;
    case 3:
      return (i + j) % 3 == 0;
    case 4:
      return (i / 2 + j / 3) % 2 == 0;
    case 5:
      return (i * j) % 2 + (i * j) % 3 == 0;
    case 6:
      return ((i * j) % 2 + (i * j) % 3) % 2 == 0;
    case 7:
      return ((i * j) % 3 + (i + j) % 2) % 2 == 0;
    default:
      return false;
  }
}

int encodeFormatBits(EcLevel level, int mask) {
  // Level bits: L = 01, M = 00, Q = 11, H = 10 (Table 12).
  static constexpr int kLevelBits[4] = {1, 0, 3, 2};
  const int data = (kLevelBits[static_cast<int>(level)] << 3) | (mask & 7);
  return ((data << 10) | bchRemainder(data, 0x537, 10)) ^ 0x5412;
}

bool decodeFormatBits(int copy1, int copy2, FormatInfo& out) {
  static constexpr EcLevel kFromBits[4] = {EcLevel::kM, EcLevel::kL, EcLevel::kH, EcLevel::kQ};
  int best = INT_MAX;
  for (int data = 0; data < 32; ++data) {
    const EcLevel level = kFromBits[data >> 3];
    const int word = encodeFormatBits(level, data & 7);
    const int d = std::min(popcount(word ^ copy1), popcount(word ^ copy2));
    if (d < best) {
      best = d;
      out = {level, data & 7, d};
    }
  }
  return best <= 3;
}

bool isModel1Format(int copy1, int copy2) {
  for (int data = 0; data < 32; ++data) {
    const int word = ((data << 10) | bchRemainder(data, 0x537, 10)) ^ 0x2825;
    if (popcount(word ^ copy1) + popcount(word ^ copy2) <= 3) return true;
  }
  return false;
}

int encodeVersionBits(int version) {
  return (version << 12) | bchRemainder(version, 0x1F25, 12);
}

int decodeVersionBits(int copy1, int copy2, int* distance) {
  int best = INT_MAX, best_version = 0;
  for (int v = 7; v <= kMaxVersion; ++v) {
    const int word = encodeVersionBits(v);
    const int d = std::min(popcount(word ^ copy1), popcount(word ^ copy2));
    if (d < best) {
      best = d;
      best_version = v;
    }
  }
  if (distance) *distance = best;
  return best <= 3 ? best_version : 0;
}

}  // namespace waymark::qr
