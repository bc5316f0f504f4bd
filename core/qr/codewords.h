// From a bit matrix to corrected data codewords: format and version information, unmasking,
// codeword extraction in placement order (§7.7.3), block de-interleaving (§7.6) and RS correction.
#pragma once

#include <cstdint>
#include <vector>

#include "common/status.h"
#include "qr/bit_matrix.h"
#include "qr/version.h"

namespace waymark::qr {

/// Reads both copies of the format information (§7.9.1) as 15-bit words, bit 14 first.
void readFormatCopies(const BitMatrix& m, int& copy1, int& copy2);
/// Writes the format word into both copies and sets the dark module (used by tests and renderers).
void writeFormatBits(BitMatrix& m, int word);

/// Reads both copies of the version information (§7.10) as 18-bit words; dim ≥ 45 only.
void readVersionCopies(const BitMatrix& m, int& copy1, int& copy2);
void writeVersionBits(BitMatrix& m, int word);

/// Visits the data modules in placement order (§7.7.3): fn(x, y) for each non-function module.
template <class Fn>
void forEachDataModule(const BitMatrix& function_map, Fn&& fn) {
  const int dim = function_map.dim();
  bool upward = true;
  for (int right = dim - 1; right >= 1; right -= 2) {
    if (right == 6) right = 5;  // the vertical timing column is skipped
    for (int k = 0; k < dim; ++k) {
      const int y = upward ? dim - 1 - k : k;
      for (int dx = 0; dx < 2; ++dx) {
        const int x = right - dx;
        if (!function_map.get(x, y)) fn(x, y);
      }
    }
    upward = !upward;
  }
}

/// All codewords of a symbol, unmasked, in placement order.
std::vector<uint8_t> extractCodewords(const BitMatrix& m, int version, int mask);
/// The inverse: writes `codewords` (placement order) masked into the data modules of `m`.
void placeCodewords(BitMatrix& m, int version, int mask, const std::vector<uint8_t>& codewords);

struct CorrectedData {
  std::vector<uint8_t> data;  // data codewords, blocks concatenated in order
  int corrected = 0;          // codewords changed by RS, all blocks
  int min_margin = 0;         // smallest (capacity − corrected) over blocks: a quality number
  std::vector<int> corrected_per_block;
  /// Indices (into the placement-order codeword stream) of codewords RS changed, for the GUI.
  std::vector<int> corrected_positions;
  /// Every codeword after correction, data and EC, in placement order (the stream as written).
  std::vector<uint8_t> stream;
};

/// De-interleaves `codewords` into blocks, corrects each, and concatenates the data parts.
/// Fails (kCorrupt) when any block has more errors than it can correct.
Status correctCodewords(const std::vector<uint8_t>& codewords, int version, EcLevel level,
                        CorrectedData& out);

}  // namespace waymark::qr
