#include "arcos/packet.h"

#include <algorithm>
#include <cstdlib>

namespace waymark::dev::arcos {

uint16_t checksum(const uint8_t* b, size_t n) {
  uint16_t c = 0;
  size_t i = 0;
  for (; i + 1 < n; i += 2) c = static_cast<uint16_t>(c + ((b[i] << 8) | b[i + 1]));
  if (i < n) c ^= b[i];
  return c;
}

std::vector<uint8_t> encodePacket(uint8_t id, const std::vector<uint8_t>& data) {
  if (data.size() + 1 > kMaxSendBody) return {};
  std::vector<uint8_t> out = {kHeader0, kHeader1, static_cast<uint8_t>(data.size() + 3), id};
  out.insert(out.end(), data.begin(), data.end());
  const uint16_t c = checksum(out.data() + 3, data.size() + 1);
  out.push_back(static_cast<uint8_t>(c >> 8));
  out.push_back(static_cast<uint8_t>(c & 0xFF));
  return out;
}

std::vector<Packet> PacketDecoder::feed(const uint8_t* bytes, size_t n, double now_s) {
  if (n > 0) buf_.insert(buf_.end(), bytes, bytes + n);
  std::vector<Packet> out;
  size_t start = 0;
  while (true) {
    // Hunt for FA FB.
    size_t i = start;
    while (i + 1 < buf_.size() && !(buf_[i] == kHeader0 && buf_[i + 1] == kHeader1)) ++i;
    if (i + 1 >= buf_.size()) {
      // Keep a trailing FA: it may be the start of the next header.
      const size_t keep =
          (!buf_.empty() && buf_.back() == kHeader0) ? buf_.size() - 1 : buf_.size();
      garbage_bytes += keep - start;
      start = keep;
      break;
    }
    garbage_bytes += i - start;
    if (i != start) partial_since_ = -1;  // a new header starts waiting
    start = i;
    if (buf_.size() < i + 3) break;
    const size_t len = buf_[i + 2];
    if (len < 3 || len > kMaxReceiveLength) {
      ++bad_length;
      start = i + 1;
      partial_since_ = -1;
      continue;
    }
    if (buf_.size() < i + 3 + len) {
      // Wait for the rest, but only as long as the rest can take on this link.
      if (now_s < 0) break;
      if (partial_since_ < 0) partial_since_ = now_s;
      if (now_s - partial_since_ <= (3 + len) * seconds_per_byte_ + margin_s_) break;
      ++dropped_partials;
      start = i + 2;  // hunt again just after this header
      partial_since_ = -1;
      continue;
    }
    partial_since_ = -1;
    const uint8_t* body = buf_.data() + i + 3;
    const uint16_t want = static_cast<uint16_t>((body[len - 2] << 8) | body[len - 1]);
    if (checksum(body, len - 2) != want) {
      ++bad_checksum;
      start = i + 1;  // resynchronise on the next FA FB, which may lie inside this one
      continue;
    }
    Packet p;
    p.id = body[0];
    p.data.assign(body + 1, body + len - 2);
    out.push_back(std::move(p));
    ++packets;
    start = i + 3 + len;
  }
  buf_.erase(buf_.begin(), buf_.begin() + static_cast<long>(std::min(start, buf_.size())));
  return out;
}

std::vector<uint8_t> command(uint8_t cmd) {
  return encodePacket(cmd);
}

std::vector<uint8_t> command(uint8_t cmd, int value) {
  const int mag = std::min(std::abs(value), 0xFFFF);
  std::vector<uint8_t> d = {static_cast<uint8_t>(value < 0 ? ArgType::kNegInt : ArgType::kInt)};
  putU16(d, static_cast<uint16_t>(mag));
  return encodePacket(cmd, d);
}

std::vector<uint8_t> commandString(uint8_t cmd, const std::string& s) {
  std::vector<uint8_t> d = {static_cast<uint8_t>(ArgType::kString),
                            static_cast<uint8_t>(std::min<size_t>(s.size(), 190))};
  d.insert(d.end(), s.begin(), s.begin() + static_cast<long>(std::min<size_t>(s.size(), 190)));
  return encodePacket(cmd, d);
}

std::optional<int> intArgument(const std::vector<uint8_t>& data) {
  if (data.size() < 3) return std::nullopt;
  const int mag = data[1] | (data[2] << 8);
  if (data[0] == static_cast<uint8_t>(ArgType::kInt)) return mag;
  if (data[0] == static_cast<uint8_t>(ArgType::kNegInt)) return -mag;
  return std::nullopt;
}

}  // namespace waymark::dev::arcos
