#include "qr/qr_decoder.h"

#include "qr/codewords.h"

namespace waymark::qr {
namespace {

QrDecodeResult decodeOnce(const BitMatrix& m) {
  QrDecodeResult r;
  r.version = versionForDimension(m.dim());
  if (r.version == 0) {
    r.status = {StatusCode::kInvalidArgument, "matrix size is not 21..177 in steps of 4", "qr"};
    return r;
  }
  if (r.version >= 7) {
    const int v = readVersionInfo(m, &r.version_distance);
    if (v != 0 && v != r.version) {
      r.status = {StatusCode::kCorrupt,
                  "version information says " + std::to_string(v) + ", grid has " +
                      std::to_string(r.version),
                  "qr"};
      return r;
    }
  }
  int f1 = 0, f2 = 0;
  readFormatCopies(m, f1, f2);
  FormatInfo fi;
  if (!decodeFormatBits(f1, f2, fi)) {
    // A grid on a real symbol (its fixed modules right) whose format words are Model 1's: no
    // retry will read it as Model 2, so it says what it is.
    if (isModel1Format(f1, f2) && functionPatternAgreement(m) >= 0.9)
      r.status = {StatusCode::kUnsupported,
                  "a QR Model 1 symbol (the 1994 model, without alignment patterns): not supported",
                  "qr"};
    else
      r.status = {StatusCode::kCorrupt, "format information unreadable", "qr"};
    return r;
  }
  r.ec_level = fi.level;
  r.mask = fi.mask;
  r.format_distance = fi.distance;

  CorrectedData cd;
  r.status = correctCodewords(extractCodewords(m, r.version, r.mask), r.version, r.ec_level, cd);
  if (!r.status) return r;
  r.corrected = cd.corrected;
  r.min_margin = cd.min_margin;
  r.corrected_positions = std::move(cd.corrected_positions);
  r.repaired = m;
  placeCodewords(r.repaired, r.version, r.mask, cd.stream);
  writeFormatBits(r.repaired, encodeFormatBits(r.ec_level, r.mask));
  r.status = parseSegments(cd.data, r.version, r.content);
  return r;
}

}  // namespace

int readVersionInfo(const BitMatrix& m, int* distance) {
  if (m.dim() < 45) return 0;
  int c1 = 0, c2 = 0;
  readVersionCopies(m, c1, c2);
  return decodeVersionBits(c1, c2, distance);
}

QrDecodeResult decodeBitMatrix(const BitMatrix& m) {
  QrDecodeResult r = decodeOnce(m);
  if (r.status) return r;
  QrDecodeResult t = decodeOnce(m.transposed());
  if (t.status) {
    t.mirrored = true;
    t.repaired = t.repaired.transposed();
    return t;
  }
  return r;
}

}  // namespace waymark::qr
