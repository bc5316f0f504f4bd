#include "record/mcap.h"

#include <zlib.h>

namespace waymark::rec {

const char* compressionName(Compression c) {
  switch (c) {
    case Compression::kLz4:
      return "lz4";
    case Compression::kZstd:
      return "zstd";
    case Compression::kNone:
      break;
  }
  return "";
}

bool parseCompression(const std::string& name, Compression& out) {
  if (name == "" || name == "none")
    out = Compression::kNone;
  else if (name == "lz4")
    out = Compression::kLz4;
  else if (name == "zstd")
    out = Compression::kZstd;
  else
    return false;
  return true;
}

uint32_t crc32(uint32_t crc, const void* data, size_t n) {
  const auto* p = static_cast<const Bytef*>(data);
  while (n > 0) {  // zlib takes a uInt length
    const uInt part = n > (1u << 30) ? (1u << 30) : static_cast<uInt>(n);
    crc = static_cast<uint32_t>(::crc32(crc, p, part));
    p += part;
    n -= part;
  }
  return crc;
}

void RecordBuf::strMap(const std::map<std::string, std::string>& m) {
  uint32_t len = 0;
  for (const auto& [k, v] : m) len += static_cast<uint32_t>(8 + k.size() + v.size());
  u32(len);
  for (const auto& [k, v] : m) {
    str(k);
    str(v);
  }
}

void RecordBuf::u16u64Map(const std::map<uint16_t, uint64_t>& m) {
  u32(static_cast<uint32_t>(m.size() * 10));
  for (const auto& [k, v] : m) {
    u16(k);
    u64(v);
  }
}

size_t RecordBuf::beginRecord(Op op) {
  const size_t start = b_.size();
  u8(static_cast<uint8_t>(op));
  u64(0);
  return start;
}

void RecordBuf::endRecord(size_t start) {
  const uint64_t len = b_.size() - start - 9;
  for (int i = 0; i < 8; ++i) b_[start + 1 + i] = static_cast<uint8_t>(len >> (8 * i));
}

void writeSchema(RecordBuf& b, const Schema& s) {
  const size_t r = b.beginRecord(Op::kSchema);
  b.u16(s.id);
  b.str(s.name);
  b.str(s.encoding);
  b.str(s.data);  // uint32 length-prefixed bytes: the same layout as a string
  b.endRecord(r);
}

void writeChannel(RecordBuf& b, const Channel& c) {
  const size_t r = b.beginRecord(Op::kChannel);
  b.u16(c.id);
  b.u16(c.schema_id);
  b.str(c.topic);
  b.str(c.message_encoding);
  b.strMap(c.metadata);
  b.endRecord(r);
}

}  // namespace waymark::rec
