// MCAP, the container of ROS 2 bags and Foxglove (https://mcap.dev/spec, major version 0): the
// record layout shared by the writer and the reader. Written from the published specification.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace waymark::rec {

constexpr uint8_t kMcapMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

enum class Op : uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kAttachment = 0x09,
  kAttachmentIndex = 0x0A,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

enum class Compression { kNone, kLz4, kZstd };
/// The spec's names: "", "lz4", "zstd".
const char* compressionName(Compression c);
bool parseCompression(const std::string& name, Compression& out);

struct Schema {
  uint16_t id = 0;
  std::string name;      // e.g. sensor_msgs/msg/Image
  std::string encoding;  // e.g. ros2msg
  std::string data;      // the definition text
};

struct Channel {
  uint16_t id = 0;
  uint16_t schema_id = 0;
  std::string topic;
  std::string message_encoding;  // e.g. cdr
  std::map<std::string, std::string> metadata;
};

struct ChunkIndex {
  uint64_t start_time = 0, end_time = 0;
  uint64_t chunk_offset = 0, chunk_length = 0;
  std::map<uint16_t, uint64_t> message_index_offsets;
  uint64_t message_index_length = 0;
  std::string compression;
  uint64_t compressed_size = 0, uncompressed_size = 0;
};

struct Statistics {
  uint64_t message_count = 0;
  uint16_t schema_count = 0;
  uint32_t channel_count = 0, attachment_count = 0, metadata_count = 0, chunk_count = 0;
  uint64_t start_time = 0, end_time = 0;
  std::map<uint16_t, uint64_t> channel_message_counts;
};

/// CRC-32 (IEEE 802.3, as zlib), continued from `crc` (0 to start).
uint32_t crc32(uint32_t crc, const void* data, size_t n);

/// Little-endian record building.
class RecordBuf {
 public:
  void u8(uint8_t v) { b_.push_back(v); }
  void u16(uint16_t v) { le(v, 2); }
  void u32(uint32_t v) { le(v, 4); }
  void u64(uint64_t v) { le(v, 8); }
  void str(const std::string& s) {
    u32(static_cast<uint32_t>(s.size()));
    raw(s.data(), s.size());
  }
  void raw(const void* p, size_t n) {
    const auto* c = static_cast<const uint8_t*>(p);
    b_.insert(b_.end(), c, c + n);
  }
  void strMap(const std::map<std::string, std::string>& m);
  void u16u64Map(const std::map<uint16_t, uint64_t>& m);
  /// Starts a record: opcode and a length patched by endRecord().
  size_t beginRecord(Op op);
  void endRecord(size_t start);
  std::vector<uint8_t>& bytes() { return b_; }
  const std::vector<uint8_t>& bytes() const { return b_; }
  size_t size() const { return b_.size(); }
  void clear() { b_.clear(); }

 private:
  void le(uint64_t v, int n) {
    for (int i = 0; i < n; ++i) b_.push_back(static_cast<uint8_t>(v >> (8 * i)));
  }
  std::vector<uint8_t> b_;
};

void writeSchema(RecordBuf& b, const Schema& s);
void writeChannel(RecordBuf& b, const Channel& c);

}  // namespace waymark::rec
