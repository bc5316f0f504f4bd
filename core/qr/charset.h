// Character sets of QR byte, kanji and hanzi segments, converted to UTF-8 with iconv.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace waymark::qr {

/// iconv name for an ECI assignment number (ISO/IEC 18004 §7.4.3, AIM ECI register); empty for
/// assignments we do not map (the caller keeps the current charset and reports it).
std::string charsetForEci(int eci);

/// Best guess for a byte segment with no ECI: "UTF-8" when the bytes are valid UTF-8 with some
/// non-ASCII, "SHIFT_JIS" when they form valid Shift_JIS with double-byte characters and no
/// C1 controls, otherwise the standard's default "ISO-8859-1".
std::string guessCharset(const std::vector<uint8_t>& bytes);

/// Converts bytes in `charset` to UTF-8. Bytes that do not convert become U+FFFD and set *lossy.
std::string toUtf8(const std::vector<uint8_t>& bytes, const std::string& charset,
                   bool* lossy = nullptr);

/// True when s is well-formed UTF-8.
bool isValidUtf8(const std::vector<uint8_t>& s);

}  // namespace waymark::qr
