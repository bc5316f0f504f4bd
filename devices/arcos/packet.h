// ARCOS packet framing (docs/arcos.md): 0xFA 0xFB N ID ARGS… CKhi CKlo, N = bytes after N
// including the checksum. The decoder takes arbitrary chunks and returns whole packets; split
// packets, garbage between packets, bad checksums and impossible lengths are counted and
// skipped, never fatal.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace waymark::dev::arcos {

constexpr uint8_t kHeader0 = 0xFA, kHeader1 = 0xFB;
constexpr size_t kMaxSendBody = 200;  // strict on send
/// The largest length byte accepted on receive: a 200-byte body plus its checksum. Every packet
/// a Pioneer server or client is known to send fits (the config packet, the largest, is ~120);
/// a longer length can only be noise, and waiting for it would swallow the commands behind it
/// (docs/arcos-notes.md, "Framing on receive").
constexpr size_t kMaxReceiveLength = kMaxSendBody + 2;
/// Slack beyond a partial packet's own transmission time before it is dropped, s. Covers USB
/// adapters' 16 ms latency timer and a loaded scheduler; on links without a baud rate (pty,
/// TCP) it is the whole allowance.
constexpr double kPartialMarginS = 0.030;

/// The ARCOS checksum of a packet body (ID and arguments): big-endian 16-bit words summed mod
/// 2^16, a trailing odd byte XORed into the low byte.
uint16_t checksum(const uint8_t* body, size_t n);

struct Packet {
  uint8_t id = 0;
  std::vector<uint8_t> data;  // bytes after the ID, checksum excluded
};

/// Frames a packet. Bodies longer than kMaxSendBody are refused (empty result).
std::vector<uint8_t> encodePacket(uint8_t id, const std::vector<uint8_t>& data = {});

class PacketDecoder {
 public:
  /// The link's time per byte (ByteStream::secondsPerByte(); 0 without a physical rate) and the
  /// slack allowed beyond it. A partial packet is dropped once its header has waited longer
  /// than its own length takes on the wire plus the margin.
  void setTiming(double seconds_per_byte, double margin_s = kPartialMarginS) {
    seconds_per_byte_ = seconds_per_byte;
    margin_s_ = margin_s;
  }
  /// Appends bytes received at `now_s` (steady seconds) and returns every packet now complete,
  /// in order. A partial packet whose time is up is dropped and the hunt restarts just after
  /// its header, so packets inside the dropped bytes are found again. now_s < 0: no clock, a
  /// partial waits for its bytes however long they take.
  std::vector<Packet> feed(const uint8_t* bytes, size_t n, double now_s = -1);
  /// The same with no new bytes: call when a read times out, so a stale partial is dropped
  /// even when nothing follows it.
  std::vector<Packet> expire(double now_s) { return feed(nullptr, 0, now_s); }
  void reset() {
    buf_.clear();
    partial_since_ = -1;
  }

  uint64_t packets = 0;           // good packets returned
  uint64_t bad_checksum = 0;      // dropped for a wrong checksum
  uint64_t bad_length = 0;        // dropped for a length byte below 3 or above kMaxReceiveLength
  uint64_t garbage_bytes = 0;     // bytes skipped while hunting for FA FB
  uint64_t dropped_partials = 0;  // partial packets that did not complete in time

 private:
  std::vector<uint8_t> buf_;
  double seconds_per_byte_ = 0, margin_s_ = kPartialMarginS;
  double partial_since_ = -1;  // when the header at the front of buf_ started waiting
};

// --- Command arguments (client → server) ---
enum class ArgType : uint8_t { kInt = 0x3B, kNegInt = 0x1B, kString = 0x2B };

/// A command packet with no argument, an integer argument (sign as 0x3B / 0x1B + |v|), or a string.
std::vector<uint8_t> command(uint8_t cmd);
std::vector<uint8_t> command(uint8_t cmd, int value);
std::vector<uint8_t> commandString(uint8_t cmd, const std::string& s);

/// Reads an integer argument from a command packet's data; nullopt when there is none (or it is
/// malformed). Values are clamped to ±65535 by the format itself.
std::optional<int> intArgument(const std::vector<uint8_t>& data);

// --- Little-endian field helpers ---
inline void putU16(std::vector<uint8_t>& b, uint16_t v) {
  b.push_back(static_cast<uint8_t>(v & 0xFF));
  b.push_back(static_cast<uint8_t>(v >> 8));
}
inline void putI16(std::vector<uint8_t>& b, int v) {
  putU16(b, static_cast<uint16_t>(v));
}

/// Cursor over a packet's data that never reads past the end (ok() turns false instead).
class Reader {
 public:
  explicit Reader(const std::vector<uint8_t>& d) : d_(d) {}
  bool ok() const { return ok_; }
  size_t remaining() const { return pos_ < d_.size() ? d_.size() - pos_ : 0; }
  uint8_t u8() {
    if (pos_ + 1 > d_.size()) {
      ok_ = false;
      return 0;
    }
    return d_[pos_++];
  }
  uint16_t u16() {
    if (pos_ + 2 > d_.size()) {
      ok_ = false;
      return 0;
    }
    const uint16_t v = static_cast<uint16_t>(d_[pos_] | (d_[pos_ + 1] << 8));
    pos_ += 2;
    return v;
  }
  int16_t i16() { return static_cast<int16_t>(u16()); }

 private:
  const std::vector<uint8_t>& d_;
  size_t pos_ = 0;
  bool ok_ = true;
};

}  // namespace waymark::dev::arcos
