#include "qr/charset.h"

#include <iconv.h>

#include <algorithm>
#include <cerrno>

namespace waymark::qr {

std::string charsetForEci(int eci) {
  switch (eci) {
    case 0:
      return "CP437";
    case 1:
      return "ISO-8859-1";
    case 2:
      return "CP437";
    case 3:
      return "ISO-8859-1";
    case 20:
      return "SHIFT_JIS";
    case 21:
      return "CP1250";
    case 22:
      return "CP1251";
    case 23:
      return "CP1252";
    case 24:
      return "CP1256";
    case 25:
      return "UTF-16BE";
    case 26:
      return "UTF-8";
    case 27:
      return "ASCII";
    case 28:
      return "BIG5";
    case 29:
      return "GB18030";
    case 30:
      return "EUC-KR";
    case 170:
      return "ASCII";
    case 899:
      return "ISO-8859-1";  // binary data: shown byte for byte
    default:
      break;
  }
  if (eci >= 4 && eci <= 18 && eci != 14) return "ISO-8859-" + std::to_string(eci - 2);
  return {};
}

bool isValidUtf8(const std::vector<uint8_t>& s) {
  size_t i = 0;
  while (i < s.size()) {
    const uint8_t b = s[i];
    size_t len;
    unsigned cp;
    if (b < 0x80) {
      ++i;
      continue;
    }
    if ((b & 0xE0) == 0xC0) {
      len = 2;
      cp = b & 0x1F;
    } else if ((b & 0xF0) == 0xE0) {
      len = 3;
      cp = b & 0x0F;
    } else if ((b & 0xF8) == 0xF0) {
      len = 4;
      cp = b & 0x07;
    } else
      return false;
    if (i + len > s.size()) return false;
    for (size_t k = 1; k < len; ++k) {
      if ((s[i + k] & 0xC0) != 0x80) return false;
      cp = (cp << 6) | (s[i + k] & 0x3F);
    }
    if ((len == 2 && cp < 0x80) || (len == 3 && cp < 0x800) || (len == 4 && cp < 0x10000) ||
        (cp >= 0xD800 && cp <= 0xDFFF) || cp > 0x10FFFF)
      return false;
    i += len;
  }
  return true;
}

std::string guessCharset(const std::vector<uint8_t>& bytes) {
  bool ascii = true;
  for (uint8_t b : bytes) ascii = ascii && b < 0x80;
  if (ascii) return "ISO-8859-1";
  if (bytes.size() >= 3 && bytes[0] == 0xEF && bytes[1] == 0xBB && bytes[2] == 0xBF) return "UTF-8";
  if (isValidUtf8(bytes)) return "UTF-8";

  // Shift_JIS: lead bytes 0x81–0x9F, 0xE0–0xEF (JIS X 0208 rows), trail 0x40–0xFC except 0x7F;
  // single bytes ASCII or half-width katakana 0xA1–0xDF. ISO-8859-1 text rarely fits this shape
  // with double-byte pairs and no C1 controls, so a fit with at least one pair means Shift_JIS.
  int pairs = 0, kana_run = 0, max_kana_run = 0;
  bool sjis = true;
  for (size_t i = 0; i < bytes.size() && sjis; ++i) {
    const uint8_t b = bytes[i];
    if (b < 0x80) {
      kana_run = 0;
      continue;
    }
    if (b >= 0xA1 && b <= 0xDF) {
      max_kana_run = std::max(max_kana_run, ++kana_run);
      continue;
    }
    kana_run = 0;
    if ((b >= 0x81 && b <= 0x9F) || (b >= 0xE0 && b <= 0xEF)) {
      if (i + 1 >= bytes.size()) {
        sjis = false;
        break;
      }
      const uint8_t t = bytes[i + 1];
      if (t < 0x40 || t > 0xFC || t == 0x7F) {
        sjis = false;
        break;
      }
      ++pairs;
      ++i;
      continue;
    }
    sjis = false;
  }
  // Half-width katakana words (two or more in a row) are as telling as double-byte pairs: in
  // ISO-8859-1 they would be runs of accented capitals and symbols.
  if (sjis && (pairs > 0 || max_kana_run >= 2)) return "SHIFT_JIS";
  return "ISO-8859-1";
}

namespace {

std::string iconvToUtf8(const std::vector<uint8_t>& bytes, const std::string& charset, bool* lossy);

void appendUtf8(std::string& out, unsigned cp) {
  if (cp < 0x80) {
    out += static_cast<char>(cp);
  } else if (cp < 0x800) {
    out += static_cast<char>(0xC0 | (cp >> 6));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else {
    out += static_cast<char>(0xE0 | (cp >> 12));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  }
}

// Shift_JIS as QR readers expect it: bytes below 0x80 are ASCII (so 0x5C is '\', not '¥'),
// 0xA1–0xDF half-width katakana, pairs through JIS X 0208 (iconv SHIFT_JIS), then CP932 for the
// vendor rows.
std::string sjisToUtf8(const std::vector<uint8_t>& b, bool* lossy) {
  std::string out;
  for (size_t i = 0; i < b.size(); ++i) {
    if (b[i] < 0x80) {
      out += static_cast<char>(b[i]);
    } else if (b[i] >= 0xA1 && b[i] <= 0xDF) {
      appendUtf8(out, 0xFF61 + (b[i] - 0xA1));
    } else if (i + 1 < b.size()) {
      const std::vector<uint8_t> pair = {b[i], b[i + 1]};
      bool bad = false;
      std::string c = iconvToUtf8(pair, "SHIFT_JIS", &bad);
      if (bad) c = iconvToUtf8(pair, "CP932", &bad);
      if (lossy && bad) *lossy = true;
      out += c;
      ++i;
    } else {
      out += "\xEF\xBF\xBD";
      if (lossy) *lossy = true;
    }
  }
  return out;
}

}  // namespace

std::string toUtf8(const std::vector<uint8_t>& bytes, const std::string& charset, bool* lossy) {
  if (lossy) *lossy = false;
  if (charset == "SHIFT_JIS") return sjisToUtf8(bytes, lossy);
  return iconvToUtf8(bytes, charset, lossy);
}

namespace {

std::string iconvToUtf8(const std::vector<uint8_t>& bytes, const std::string& charset,
                        bool* lossy) {
  if (lossy) *lossy = false;
  if (bytes.empty()) return {};
  if (charset == "UTF-8" && isValidUtf8(bytes)) return {bytes.begin(), bytes.end()};
  if (charset == "ISO-8859-1") {  // byte b is U+00bb: what iconv would give, without opening it
    std::string out;
    out.reserve(bytes.size() * 2);
    for (uint8_t b : bytes) appendUtf8(out, b);
    return out;
  }
  iconv_t cd = iconv_open("UTF-8", charset.c_str());
  if (cd == reinterpret_cast<iconv_t>(-1)) cd = iconv_open("UTF-8", "ISO-8859-1");
  if (cd == reinterpret_cast<iconv_t>(-1)) {
    if (lossy) *lossy = true;
    return {bytes.begin(), bytes.end()};
  }
  std::string out;
  std::vector<char> in(bytes.begin(), bytes.end());
  char* inp = in.data();
  size_t inleft = in.size();
  char buf[1024];
  while (inleft > 0) {
    char* outp = buf;
    size_t outleft = sizeof buf;
    const size_t r = iconv(cd, &inp, &inleft, &outp, &outleft);
    out.append(buf, static_cast<size_t>(outp - buf));
    if (r == static_cast<size_t>(-1)) {
      if (errno == E2BIG) continue;
      // EILSEQ or EINVAL: an invalid or truncated sequence; replace one byte and go on.
      out += "\xEF\xBF\xBD";
      if (lossy) *lossy = true;
      ++inp;
      --inleft;
      iconv(cd, nullptr, nullptr, nullptr, nullptr);
    }
  }
  iconv_close(cd);
  return out;
}

}  // namespace

}  // namespace waymark::qr
