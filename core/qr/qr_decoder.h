// Bit matrix → text: the whole of ISO/IEC 18004 decoding after sampling. Tries the matrix as read
// and mirrored (a code seen from behind, or a mirrored print).
#pragma once

#include <string>
#include <vector>

#include "common/status.h"
#include "qr/bit_matrix.h"
#include "qr/segments.h"
#include "qr/version.h"

namespace waymark::qr {

struct QrDecodeResult {
  Status status;
  int version = 0;
  EcLevel ec_level = EcLevel::kM;
  int mask = -1;
  bool mirrored = false;
  int format_distance = 0;               // bit errors in the better format copy
  int version_distance = 0;              // bit errors in the better version copy (v ≥ 7)
  int corrected = 0;                     // codewords corrected by Reed–Solomon
  int min_margin = 0;                    // smallest unused correction capacity over the blocks
  std::vector<int> corrected_positions;  // indices in placement order, for drawing
  /// The symbol as it was written: the matrix read, with its codewords and format information
  /// as corrected (in the matrix's own orientation, mirrored or not). Its module edges are
  /// certain, so a grid can be fitted to them.
  BitMatrix repaired;
  DecodedContent content;
};

/// Decodes a sampled symbol. The matrix dimension decides the version; a version word that
/// disagrees with the dimension is reported (kCorrupt) so the sampler can retry at that size. A
/// QR Model 1 symbol read on its fixed modules is reported as kUnsupported.
QrDecodeResult decodeBitMatrix(const BitMatrix& m);

/// Version read from the version information of a sampled matrix (v ≥ 7), 0 when unreadable.
int readVersionInfo(const BitMatrix& m, int* distance = nullptr);

}  // namespace waymark::qr
