// An MCAP reader (https://mcap.dev/spec). A complete file is opened through its summary: schemas,
// channels, chunk indexes and statistics, so that seeking is an index lookup. A file without a
// summary (a recording cut short by a kill or a power cut) is scanned from the start instead, up to
// its last complete record; what was lost is reported. A chunk whose CRC or decompression fails is
// reported and skipped; the other chunks are still read.
//
// Every length in the file is checked against the file before it is used: a hostile or damaged
// file gives an error, never a crash or an unbounded allocation.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "common/status.h"
#include "record/mcap.h"

namespace waymark::rec {

struct Cursor;

struct McapMessage {
  uint16_t channel_id = 0;
  uint32_t sequence = 0;
  uint64_t log_time = 0, publish_time = 0;
  std::vector<uint8_t> data;
};

class McapReader {
 public:
  McapReader() = default;
  ~McapReader();
  McapReader(const McapReader&) = delete;
  McapReader& operator=(const McapReader&) = delete;

  /// Opens `path`: by its summary when it has a valid one, else by a scan. Fails only when the
  /// file is not MCAP at all (or cannot be read); damage is in problems().
  Status open(const std::string& path);

  const std::string& profile() const { return profile_; }
  const std::string& library() const { return library_; }
  const std::map<uint16_t, Schema>& schemas() const { return schemas_; }
  const std::map<uint16_t, Channel>& channels() const { return channels_; }
  const std::vector<ChunkIndex>& chunks() const { return chunks_; }
  /// From the Statistics record, or counted by the scan.
  const Statistics& statistics() const { return stats_; }
  /// True when the summary was read; false when the file was scanned (cut short or damaged).
  bool indexed() const { return indexed_; }
  uint64_t fileSize() const { return size_; }
  /// Bytes after the last complete record (a recording cut short), 0 for a whole file.
  uint64_t lostBytes() const { return lost_bytes_; }
  /// Damage found so far, one sentence each ("chunk at byte 1234: CRC mismatch").
  const std::vector<std::string>& problems() const { return problems_; }

  /// The channel of a topic, or 0.
  uint16_t channelOf(const std::string& topic) const;

  /// Calls fn on every message with log_time in [start, end] (on `channels`, or all when empty),
  /// in log-time order within each chunk, chunks in time order. fn returns false to stop.
  Status readMessages(const std::function<bool(const McapMessage&)>& fn, uint64_t start = 0,
                      uint64_t end = UINT64_MAX, const std::set<uint16_t>& channels = {});
  /// The first message on `channel` at or after `time`, by the chunk and message indexes.
  Status seek(uint16_t channel, uint64_t time, McapMessage& out);
  /// The log times of every message on `channel`, in order: from the message indexes, without
  /// decompressing a chunk (a file cut short is read instead).
  std::vector<uint64_t> messageTimes(uint16_t channel);

 private:
  bool readAt(uint64_t offset, size_t n, std::vector<uint8_t>& out) const;
  Status readSummary(uint64_t footer_offset);
  void scan();
  bool loadChunk(const ChunkIndex& ci, std::vector<uint8_t>& records);
  /// A chunk's message index for a channel: (log time, offset in the chunk's records).
  bool messageIndex(const ChunkIndex& ci, uint16_t channel,
                    std::vector<std::pair<uint64_t, uint64_t>>& out);
  void problem(const std::string& s);
  /// Schema and Channel records, wherever they are met; false for any other record.
  bool learn(uint8_t op, const Cursor& c);

  int fd_ = -1;
  std::string path_;
  uint64_t size_ = 0;
  std::string profile_, library_;
  std::map<uint16_t, Schema> schemas_;
  std::map<uint16_t, Channel> channels_;
  std::vector<ChunkIndex> chunks_;
  Statistics stats_;
  bool indexed_ = false;
  uint64_t lost_bytes_ = 0;
  std::vector<std::string> problems_;
  std::set<uint64_t> bad_chunks_;
};

}  // namespace waymark::rec
