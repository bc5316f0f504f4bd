#include "qr/segments.h"

#include "qr/charset.h"

namespace waymark::qr {
namespace {

class BitReader {
 public:
  explicit BitReader(const std::vector<uint8_t>& d) : d_(d) {}
  int available() const { return static_cast<int>(d_.size()) * 8 - pos_; }
  // Reads n ≤ 24 bits MSB first; returns −1 when the stream is shorter.
  int read(int n) {
    if (n > available()) return -1;
    int v = 0;
    for (int i = 0; i < n; ++i, ++pos_) v = (v << 1) | ((d_[pos_ >> 3] >> (7 - (pos_ & 7))) & 1);
    return v;
  }

 private:
  const std::vector<uint8_t>& d_;
  int pos_ = 0;
};

// Character count indicator lengths, Table 3: versions 1–9, 10–26, 27–40.
int countBits(SegmentMode mode, int version) {
  static constexpr int kNumeric[3] = {10, 12, 14}, kAlpha[3] = {9, 11, 13}, kByte[3] = {8, 16, 16},
                       kKanji[3] = {8, 10, 12};
  const int band = version <= 9 ? 0 : version <= 26 ? 1 : 2;
  switch (mode) {
    case SegmentMode::kNumeric:
      return kNumeric[band];
    case SegmentMode::kAlphanumeric:
      return kAlpha[band];
    case SegmentMode::kByte:
      return kByte[band];
    case SegmentMode::kKanji:
    case SegmentMode::kHanzi:
      return kKanji[band];
    default:
      return 0;
  }
}

// Kanji (§7.4.6) and hanzi pack a double-byte character in 13 bits the same way: the value is
// high · divisor + low, and the character code is that pair plus one of two bases.
struct DoubleByteCode {
  int divisor, base, base_limit, high_base;
};

std::vector<uint8_t> readDoubleByte(BitReader& br, int n, DoubleByteCode k) {
  std::vector<uint8_t> bytes;
  for (int i = 0; i < n; ++i) {
    const int v = br.read(13);
    int c = ((v / k.divisor) << 8) | (v % k.divisor);
    c += c + k.base <= k.base_limit ? k.base : k.high_base;
    bytes.push_back(static_cast<uint8_t>(c >> 8));
    bytes.push_back(static_cast<uint8_t>(c & 0xFF));
  }
  return bytes;
}

constexpr char kAlnum[] = "0123456789ABCDEFGHIJKLMNOPQRSTUVWXYZ $%*+-./:";

Status corrupt(const std::string& what) {
  return {StatusCode::kCorrupt, what, "qr segments"};
}

/// Digits of a numeric segment of n characters (§7.4.3): triples in 10 bits, then a pair in 7 or
/// a digit in 4.
Status readNumeric(BitReader& br, int n, std::string& s) {
  while (n >= 3) {
    const int v = br.read(10);
    if (v < 0 || v > 999) return corrupt("bad numeric triple");
    s += std::to_string(1000 + v).substr(1);
    n -= 3;
  }
  if (n == 2) {
    const int v = br.read(7);
    if (v < 0 || v > 99) return corrupt("bad numeric pair");
    s += std::to_string(100 + v).substr(1);
  } else if (n == 1) {
    const int v = br.read(4);
    if (v < 0 || v > 9) return corrupt("bad numeric digit");
    s += static_cast<char>('0' + v);
  }
  return Status::ok();
}

/// §7.4.8.3, with FNC1: '%' stands for GS, "%%" for a literal '%'.
std::string gs1Percent(const std::string& s) {
  std::string t;
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] != '%') {
      t += s[i];
    } else if (i + 1 < s.size() && s[i + 1] == '%') {
      t += '%';
      ++i;
    } else {
      t += '\x1D';
    }
  }
  return t;
}

/// Characters of an alphanumeric segment of n characters (§7.4.4): pairs in 11 bits, then one
/// in 6.
Status readAlphanumeric(BitReader& br, int n, bool fnc1, std::string& s) {
  while (n >= 2) {
    const int v = br.read(11);
    if (v < 0 || v >= 45 * 45) return corrupt("bad alphanumeric pair");
    s += kAlnum[v / 45];
    s += kAlnum[v % 45];
    n -= 2;
  }
  if (n == 1) {
    const int v = br.read(6);
    if (v < 0 || v >= 45) return corrupt("bad alphanumeric character");
    s += kAlnum[v];
  }
  if (fnc1) s = gs1Percent(s);
  return Status::ok();
}

/// An ECI designator: 1, 2 or 3 bytes (§7.4.3.2).
Status readEci(BitReader& br, int& v) {
  v = br.read(8);
  if (v < 0) return corrupt("ECI runs past the end");
  if ((v & 0x80) == 0) return Status::ok();
  if ((v & 0xC0) == 0x80) {
    const int b = br.read(8);
    if (b < 0) return corrupt("ECI runs past the end");
    v = ((v & 0x3F) << 8) | b;
    return Status::ok();
  }
  if ((v & 0xE0) == 0xC0) {
    const int b = br.read(16);
    if (b < 0) return corrupt("ECI runs past the end");
    v = ((v & 0x1F) << 16) | b;
    return Status::ok();
  }
  return corrupt("bad ECI designator");
}

/// The text as it is read: bytes collected in runs of one charset and converted when the charset
/// changes, so a multi-byte character split over two byte segments still converts.
class TextRuns {
 public:
  explicit TextRuns(DecodedContent& out) : out_(out) {}
  void flush() {
    if (run_.empty()) return;
    bool lossy = false;
    out_.text += toUtf8(run_, charset_.empty() ? guessCharset(run_) : charset_, &lossy);
    out_.lossy_charset = out_.lossy_charset || lossy;
    run_.clear();
  }
  void append(const std::vector<uint8_t>& bytes, const std::string& cs) {
    if (cs != charset_) {
      flush();
      charset_ = cs;
    }
    run_.insert(run_.end(), bytes.begin(), bytes.end());
    out_.raw_bytes.insert(out_.raw_bytes.end(), bytes.begin(), bytes.end());
  }
  /// ASCII reads the same in every charset we map except UTF-16, so it joins the current run.
  void appendAscii(const std::string& s) {
    const bool wide = charset_.rfind("UTF-16", 0) == 0;
    append(std::vector<uint8_t>(s.begin(), s.end()), wide ? "ISO-8859-1" : charset_);
  }

 private:
  DecodedContent& out_;
  std::vector<uint8_t> run_;
  std::string charset_;
};

}  // namespace

Status parseSegments(const std::vector<uint8_t>& data, int version, DecodedContent& out) {
  out = {};
  BitReader br(data);
  std::string charset;  // from the last ECI; empty = guess per byte segment
  TextRuns text(out);
  while (br.available() >= 4) {
    const int mode = br.read(4);
    if (mode == 0) break;  // terminator
    switch (mode) {
      case 0x1: {  // numeric
        const int n = br.read(countBits(SegmentMode::kNumeric, version));
        if (n < 0) return corrupt("numeric count runs past the end");
        out.segments.push_back({SegmentMode::kNumeric, n, {}});
        std::string s;
        if (Status st = readNumeric(br, n, s); !st) return st;
        text.appendAscii(s);
        break;
      }
      case 0x2: {  // alphanumeric
        const int n = br.read(countBits(SegmentMode::kAlphanumeric, version));
        if (n < 0) return corrupt("alphanumeric count runs past the end");
        out.segments.push_back({SegmentMode::kAlphanumeric, n, {}});
        std::string s;
        if (Status st = readAlphanumeric(br, n, out.fnc1, s); !st) return st;
        text.appendAscii(s);
        break;
      }
      case 0x4: {  // byte
        const int n = br.read(countBits(SegmentMode::kByte, version));
        if (n < 0 || n * 8 > br.available()) return corrupt("byte segment runs past the end");
        std::vector<uint8_t> bytes(n);
        for (int i = 0; i < n; ++i) bytes[i] = static_cast<uint8_t>(br.read(8));
        const std::string cs = charset.empty() ? guessCharset(bytes) : charset;
        out.segments.push_back({SegmentMode::kByte, n, cs});
        text.append(bytes, cs);
        break;
      }
      case 0x8: {  // kanji: 13 bits per character → Shift_JIS (§7.4.6)
        const int n = br.read(countBits(SegmentMode::kKanji, version));
        if (n < 0 || n * 13 > br.available()) return corrupt("kanji segment runs past the end");
        out.segments.push_back({SegmentMode::kKanji, n, "SHIFT_JIS"});
        text.append(readDoubleByte(br, n, {0xC0, 0x8140, 0x9FFC, 0xC140}), "SHIFT_JIS");
        break;
      }
      case 0xD: {  // hanzi (GB/T 18284): subset 1 = GB 2312, 13 bits per character
        const int subset = br.read(4);
        const int n = br.read(countBits(SegmentMode::kHanzi, version));
        if (subset != 1 || n < 0 || n * 13 > br.available())
          return corrupt("unsupported or truncated hanzi segment");
        out.segments.push_back({SegmentMode::kHanzi, n, "GB2312"});
        text.append(readDoubleByte(br, n, {0x60, 0xA1A1, 0xAAFE, 0xA6A1}), "GB2312");
        break;
      }
      case 0x7: {  // ECI designator
        int v = 0;
        if (Status st = readEci(br, v); !st) return st;
        out.segments.push_back({SegmentMode::kEci, v, charsetForEci(v)});
        const std::string cs = charsetForEci(v);
        if (!cs.empty()) charset = cs;
        break;
      }
      case 0x3: {  // structured append (§8): index, total − 1, parity
        const int idx = br.read(4), total = br.read(4), parity = br.read(8);
        if (parity < 0) return corrupt("structured append header runs past the end");
        out.structured_append = {idx, total + 1, parity};
        out.segments.push_back({SegmentMode::kStructuredAppend, total + 1, {}});
        break;
      }
      case 0x5:  // FNC1 in first position (GS1)
        out.fnc1 = true;
        out.segments.push_back({SegmentMode::kFnc1First, 0, {}});
        break;
      case 0x9: {  // FNC1 in second position: an 8-bit application indicator follows
        const int app = br.read(8);
        if (app < 0) return corrupt("FNC1 application indicator runs past the end");
        out.fnc1 = true;
        out.fnc1_application = app;
        out.segments.push_back({SegmentMode::kFnc1Second, app, {}});
        break;
      }
      default:
        return corrupt("reserved mode indicator " + std::to_string(mode));
    }
  }
  text.flush();
  return Status::ok();
}

}  // namespace waymark::qr
