// Version-dependent structure of a QR symbol (ISO/IEC 18004 §6.3, Tables 1 and 9, Annex E).
#pragma once

#include <vector>

#include "qr/bit_matrix.h"

namespace waymark::qr {

enum class EcLevel { kL = 0, kM = 1, kQ = 2, kH = 3 };

/// "L", "M", "Q" or "H".
const char* ecLevelName(EcLevel level);

constexpr int kMinVersion = 1;
constexpr int kMaxVersion = 40;

/// Modules per side: 17 + 4·version.
constexpr int dimensionForVersion(int version) {
  return 17 + 4 * version;
}
/// Inverse of dimensionForVersion; 0 when dim is not 21, 25, … 177.
int versionForDimension(int dim);

/// Row/column centres of the alignment patterns (Annex E); empty for version 1.
std::vector<int> alignmentCentres(int version);

/// One group of equal blocks: `count` blocks of `data_codewords` data codewords each.
struct BlockGroup {
  int count = 0;
  int data_codewords = 0;
};

/// Error-correction structure for a version and level (Table 9).
struct EcBlocks {
  int ec_codewords_per_block = 0;
  BlockGroup groups[2];  // groups[1].count may be 0
  int totalBlocks() const { return groups[0].count + groups[1].count; }
  int totalDataCodewords() const {
    return groups[0].count * groups[0].data_codewords + groups[1].count * groups[1].data_codewords;
  }
};
EcBlocks ecBlocks(int version, EcLevel level);

/// Total codewords (data + EC) a symbol of this version holds.
int totalCodewords(int version);

/// 1 where a module belongs to a function pattern (finders, separators, timing, alignment,
/// format and version information, the dark module); codewords live in the rest.
BitMatrix functionPatternMap(int version);

/// Share (0–1) of the fixed modules a sampled matrix reads as the standard says: the three
/// finders, their separators and the timing patterns (the same under transposition, so a mirrored
/// symbol scores alike). A grid on a real symbol scores near 1, a grid on the wrong modules about
/// a half: the cheap test of whether retries on this grid can pay off.
double functionPatternAgreement(const BitMatrix& m);

/// Data mask condition (§7.8.2): true where mask `mask` (0–7) inverts the module at row i, col j.
bool maskBit(int mask, int i, int j);

// --- Format information (§7.9): 5 data bits (EC level, mask), BCH(15,5), XOR 0x5412. ---
struct FormatInfo {
  EcLevel level = EcLevel::kM;
  int mask = 0;
  int distance = 0;  // Hamming distance from the read bits to the chosen codeword
};
int encodeFormatBits(EcLevel level, int mask);  // 15-bit word, mask pattern applied
/// Nearest valid format word to either read copy; ok=false when both are more than 3 bits away.
bool decodeFormatBits(int copy1, int copy2, FormatInfo& out);
/// QR Model 1, the 1994 model without alignment patterns, writes the same BCH(15,5) format word
/// but XORs it with 0x2825, not 0x5412 (the corpus's Model 1 photo reads so in both copies, with
/// no bit wrong, and 5 bits off every Model 2 word). True when both copies read as one such word,
/// with at most 3 bits wrong between them: a random pair of copies does so about once in 7,400.
bool isModel1Format(int copy1, int copy2);

// --- Version information (§7.10): 6 data bits, BCH(18,6), versions 7–40 only. ---
int encodeVersionBits(int version);
/// Nearest valid version word (≤ 3 bit errors) to either copy; 0 when none is close enough.
int decodeVersionBits(int copy1, int copy2, int* distance = nullptr);

}  // namespace waymark::qr
