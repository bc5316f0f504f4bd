// The data bit stream (§7.4): mode indicators, character counts and segment payloads — numeric,
// alphanumeric, byte, kanji, hanzi (GB/T 18284), ECI, structured append and FNC1 — to UTF-8 text.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/status.h"

namespace waymark::qr {

enum class SegmentMode {
  kNumeric,
  kAlphanumeric,
  kByte,
  kKanji,
  kHanzi,
  kEci,
  kStructuredAppend,
  kFnc1First,
  kFnc1Second
};

struct Segment {
  SegmentMode mode;
  int count = 0;        // characters (or bytes) in the segment; ECI: the assignment number
  std::string charset;  // byte/kanji/hanzi: the charset the bytes were read in
};

struct StructuredAppend {
  int index = -1;  // 0-based position of this symbol in the sequence
  int count = 0;   // symbols in the sequence
  int parity = 0;  // XOR of all bytes of the whole message
};

struct DecodedContent {
  std::string text;                // UTF-8
  std::vector<uint8_t> raw_bytes;  // concatenated payload bytes before charset conversion
  std::vector<Segment> segments;
  StructuredAppend structured_append;  // index −1 when absent
  bool fnc1 = false;                   // GS1 (first position) or AIM (second position) data
  int fnc1_application = -1;           // application indicator for FNC1 in second position
  bool lossy_charset = false;          // some bytes did not convert and became U+FFFD
};

/// Parses the data codewords of a symbol of `version`. Fails (kCorrupt) on a stream that runs
/// past its end or uses a reserved mode; an unmapped ECI is kept in segments and the text is read
/// in the last known charset.
Status parseSegments(const std::vector<uint8_t>& data, int version, DecodedContent& out);

}  // namespace waymark::qr
