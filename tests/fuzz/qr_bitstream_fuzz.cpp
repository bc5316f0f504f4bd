// libFuzzer: the QR bitstream decoder (data codewords to segments: every mode, ECI, structured
// append, FNC1, charset conversion) for every version.
#include <cstdint>
#include <vector>

#include "qr/segments.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const int version = 1 + data[0] % 40;
  const std::vector<uint8_t> codewords(data + 1, data + size);
  waymark::qr::DecodedContent out;
  (void)waymark::qr::parseSegments(codewords, version, out);
  return 0;
}
