// Reed–Solomon error correction over GF(256) as used by QR codes (ISO/IEC 18004 §7.5.2):
// field polynomial x^8 + x^4 + x^3 + x^2 + 1 (0x11D), generator roots α^0 … α^(n−k−1).
#pragma once

#include <cstdint>
#include <vector>

namespace waymark::qr {

/// GF(256) arithmetic with α = 2.
struct Gf256 {
  static uint8_t mul(uint8_t a, uint8_t b);
  static uint8_t div(uint8_t a, uint8_t b);  // b != 0
  static uint8_t inv(uint8_t a);             // a != 0
  static uint8_t exp(int power);             // α^power, power taken mod 255
  static int log(uint8_t a);                 // a != 0
};

/// Computes `ec_count` error-correction codewords for `data` (encoder side; used by tests and by
/// the landmark-sheet generator's self-check).
std::vector<uint8_t> rsEncode(const std::vector<uint8_t>& data, int ec_count);

struct RsResult {
  bool ok = false;
  int corrected = 0;  // symbols changed in this block
  int capacity = 0;   // floor(ec_count / 2): how many it could have corrected
};

/// Corrects `block` (data followed by `ec_count` EC codewords) in place. Returns ok=false when the
/// errors exceed the capacity (the block is then left unchanged).
RsResult rsDecode(std::vector<uint8_t>& block, int ec_count);

}  // namespace waymark::qr
