// An MCAP writer (https://mcap.dev/spec): messages go into chunks (zstd, lz4 or none) with CRCs
// and a message index per channel after each chunk; closing adds the summary (schemas, channels,
// chunk indexes, statistics), the summary offsets and the footer, so a reader seeks by index.
//
// Crash safety: a chunk is closed and handed to the operating system when it reaches
// chunk_bytes or when its first message is chunk_seconds old (poll() checks the age between
// messages). After a SIGKILL or a power cut the file holds every closed chunk; each chunk repeats
// the schema and channel records it uses, so a reader recovers them without the summary.
//
// A write error (a full disk) stops the writer: error() says why, and every later write returns
// it without touching the file. Not thread-safe; the recorder owns it on one thread.
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "common/status.h"
#include "record/mcap.h"

namespace waymark::rec {

struct McapWriterOptions {
  Compression compression = Compression::kZstd;
  int zstd_level = 1;               // 1 is zstd's fastest standard level
  uint64_t chunk_bytes = 4u << 20;  // uncompressed records per chunk
  double chunk_seconds = 1.0;       // an open chunk is closed at this age (wall clock)
  std::string profile = "ros2";
  std::string library = "waymark";
  bool sync_chunks = false;  // fdatasync after each chunk (power cuts, not just kills)
};

class McapWriter {
 public:
  McapWriter() = default;
  ~McapWriter();
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  /// Creates (truncates) `path` and writes the magic and the header.
  Status open(const std::string& path, const McapWriterOptions& options = {});
  bool isOpen() const { return fd_ >= 0; }

  /// Registers a schema (the same name and data again gives the same id).
  uint16_t addSchema(const std::string& name, const std::string& encoding, const std::string& data);
  /// Registers a channel on a topic (the same topic and schema again gives the same id).
  uint16_t addChannel(const std::string& topic, uint16_t schema_id,
                      const std::string& message_encoding = "cdr",
                      const std::map<std::string, std::string>& metadata = {});

  /// Appends a message. Times are nanoseconds; the sequence is counted per channel.
  Status write(uint16_t channel_id, uint64_t log_time_ns, uint64_t publish_time_ns,
               const uint8_t* data, size_t size);
  Status write(uint16_t channel_id, uint64_t log_time_ns, const std::vector<uint8_t>& data) {
    return write(channel_id, log_time_ns, log_time_ns, data.data(), data.size());
  }
  /// Closes the open chunk if it is older than chunk_seconds.
  Status poll();
  /// Closes the open chunk now.
  Status flushChunk();
  /// Writes the summary and the footer and closes the file.
  Status close();

  /// The first write error; once set, the writer writes nothing more.
  const Status& error() const { return error_; }
  uint64_t bytesWritten() const { return file_pos_; }
  uint64_t messageCount() const { return stats_.message_count; }
  uint64_t uncompressedBytes() const { return uncompressed_total_; }
  const std::string& path() const { return path_; }

 private:
  Status put(const void* data, size_t n);  // to the file, counting the data-section CRC
  Status fail(const Status& st);

  int fd_ = -1;
  std::string path_;
  McapWriterOptions opt_;
  Status error_;
  uint64_t file_pos_ = 0;
  uint32_t data_crc_ = 0;
  std::vector<Schema> schemas_;
  std::vector<Channel> channels_;
  std::map<uint16_t, uint32_t> sequence_;
  Statistics stats_;
  std::vector<ChunkIndex> chunk_indexes_;
  uint64_t uncompressed_total_ = 0;

  // The open chunk.
  RecordBuf chunk_;
  std::set<uint16_t> chunk_schemas_, chunk_channels_;
  std::map<uint16_t, std::vector<std::pair<uint64_t, uint64_t>>> chunk_index_;
  uint64_t chunk_start_ = 0, chunk_end_ = 0;
  bool chunk_has_messages_ = false;
  std::chrono::steady_clock::time_point chunk_opened_;
  std::vector<uint8_t> compressed_;
};

}  // namespace waymark::rec
