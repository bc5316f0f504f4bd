#include "record/mcap_writer.h"

#include <algorithm>
#include <cerrno>
#include <cstring>

#include <fcntl.h>
#include <lz4frame.h>
#include <unistd.h>
#include <zstd.h>

namespace waymark::rec {
namespace {

std::string osError(int err) {
  if (err == ENOSPC) return "the disk is full";
  if (err == EDQUOT) return "the disk quota is used up";
  return std::strerror(err);
}

}  // namespace

McapWriter::~McapWriter() {
  if (isOpen()) (void)close();
}

Status McapWriter::fail(const Status& st) {
  if (error_.isOk()) error_ = st;
  return error_;
}

Status McapWriter::put(const void* data, size_t n) {
  if (!error_.isOk()) return error_;
  const auto* p = static_cast<const uint8_t*>(data);
  size_t left = n;
  while (left > 0) {
    const ssize_t w = ::write(fd_, p, left);
    if (w < 0) {
      if (errno == EINTR) continue;
      return fail({StatusCode::kIoError, "recording stopped: " + osError(errno), path_});
    }
    p += w;
    left -= static_cast<size_t>(w);
  }
  data_crc_ = crc32(data_crc_, data, n);
  file_pos_ += n;
  return Status::ok();
}

Status McapWriter::open(const std::string& path, const McapWriterOptions& options) {
  if (isOpen()) return {StatusCode::kInvalidArgument, "already recording", path_};
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return {StatusCode::kIoError, std::string("cannot create: ") + osError(errno), path};
  fd_ = fd;
  path_ = path;
  opt_ = options;
  error_ = Status::ok();
  file_pos_ = 0;
  data_crc_ = 0;
  schemas_.clear();
  channels_.clear();
  sequence_.clear();
  stats_ = {};
  chunk_indexes_.clear();
  uncompressed_total_ = 0;
  chunk_.clear();
  chunk_schemas_.clear();
  chunk_channels_.clear();
  chunk_index_.clear();
  chunk_has_messages_ = false;
  RecordBuf b;
  b.raw(kMcapMagic, sizeof kMcapMagic);
  const size_t r = b.beginRecord(Op::kHeader);
  b.str(opt_.profile);
  b.str(opt_.library);
  b.endRecord(r);
  return put(b.bytes().data(), b.size());
}

uint16_t McapWriter::addSchema(const std::string& name, const std::string& encoding,
                               const std::string& data) {
  for (const Schema& s : schemas_)
    if (s.name == name && s.encoding == encoding && s.data == data) return s.id;
  schemas_.push_back({static_cast<uint16_t>(schemas_.size() + 1), name, encoding, data});
  return schemas_.back().id;
}

uint16_t McapWriter::addChannel(const std::string& topic, uint16_t schema_id,
                                const std::string& message_encoding,
                                const std::map<std::string, std::string>& metadata) {
  for (const Channel& c : channels_)
    if (c.topic == topic && c.schema_id == schema_id && c.message_encoding == message_encoding)
      return c.id;
  // Channel ids start at 1: some readers take 0 for "none".
  channels_.push_back(
      {static_cast<uint16_t>(channels_.size() + 1), schema_id, topic, message_encoding, metadata});
  return channels_.back().id;
}

Status McapWriter::write(uint16_t channel_id, uint64_t log_time_ns, uint64_t publish_time_ns,
                         const uint8_t* data, size_t size) {
  if (!isOpen()) return {StatusCode::kInvalidArgument, "not recording"};
  if (!error_.isOk()) return error_;
  if (channel_id == 0 || channel_id > channels_.size())
    return {StatusCode::kInvalidArgument, "unknown channel " + std::to_string(channel_id), path_};
  const Channel& ch = channels_[channel_id - 1];
  // Every chunk carries the schema and channel records its messages use: a file cut short
  // (no summary) is still readable chunk by chunk.
  if (!chunk_channels_.count(channel_id)) {
    if (ch.schema_id != 0 && !chunk_schemas_.count(ch.schema_id)) {
      writeSchema(chunk_, schemas_[ch.schema_id - 1]);
      chunk_schemas_.insert(ch.schema_id);
    }
    writeChannel(chunk_, ch);
    chunk_channels_.insert(channel_id);
  }
  if (!chunk_has_messages_) {
    chunk_start_ = chunk_end_ = log_time_ns;
    chunk_opened_ = std::chrono::steady_clock::now();
    chunk_has_messages_ = true;
  }
  chunk_start_ = std::min(chunk_start_, log_time_ns);
  chunk_end_ = std::max(chunk_end_, log_time_ns);
  chunk_index_[channel_id].push_back({log_time_ns, chunk_.size()});
  const size_t r = chunk_.beginRecord(Op::kMessage);
  chunk_.u16(channel_id);
  chunk_.u32(sequence_[channel_id]++);
  chunk_.u64(log_time_ns);
  chunk_.u64(publish_time_ns);
  chunk_.raw(data, size);
  chunk_.endRecord(r);
  if (stats_.message_count == 0 || log_time_ns < stats_.start_time) stats_.start_time = log_time_ns;
  stats_.end_time = std::max(stats_.end_time, log_time_ns);
  ++stats_.message_count;
  ++stats_.channel_message_counts[channel_id];
  if (chunk_.size() >= opt_.chunk_bytes) return flushChunk();
  return poll();
}

Status McapWriter::poll() {
  if (!isOpen() || !chunk_has_messages_) return error_;
  const double age =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - chunk_opened_).count();
  return age >= opt_.chunk_seconds ? flushChunk() : error_;
}

Status McapWriter::flushChunk() {
  if (!isOpen() || !error_.isOk()) return error_;
  if (chunk_.size() == 0) return Status::ok();
  const std::vector<uint8_t>& raw = chunk_.bytes();
  const uint8_t* payload = raw.data();
  size_t payload_size = raw.size();
  if (opt_.compression == Compression::kZstd) {
    compressed_.resize(ZSTD_compressBound(raw.size()));
    const size_t n = ZSTD_compress(compressed_.data(), compressed_.size(), raw.data(), raw.size(),
                                   opt_.zstd_level);
    if (ZSTD_isError(n))
      return fail({StatusCode::kIoError, std::string("zstd: ") + ZSTD_getErrorName(n), path_});
    payload = compressed_.data();
    payload_size = n;
  } else if (opt_.compression == Compression::kLz4) {
    LZ4F_preferences_t prefs;
    std::memset(&prefs, 0, sizeof prefs);
    prefs.frameInfo.contentSize = raw.size();
    compressed_.resize(LZ4F_compressFrameBound(raw.size(), &prefs));
    const size_t n =
        LZ4F_compressFrame(compressed_.data(), compressed_.size(), raw.data(), raw.size(), &prefs);
    if (LZ4F_isError(n))
      return fail({StatusCode::kIoError, std::string("lz4: ") + LZ4F_getErrorName(n), path_});
    payload = compressed_.data();
    payload_size = n;
  }
  ChunkIndex ci;
  ci.start_time = chunk_has_messages_ ? chunk_start_ : 0;
  ci.end_time = chunk_has_messages_ ? chunk_end_ : 0;
  ci.chunk_offset = file_pos_;
  ci.compression = compressionName(opt_.compression);
  ci.compressed_size = payload_size;
  ci.uncompressed_size = raw.size();
  RecordBuf b;
  const size_t r = b.beginRecord(Op::kChunk);
  b.u64(ci.start_time);
  b.u64(ci.end_time);
  b.u64(raw.size());
  b.u32(crc32(0, raw.data(), raw.size()));
  b.str(ci.compression);
  b.u64(payload_size);
  b.endRecord(r);  // patched below: the records field follows outside the buffer
  const uint64_t content = b.size() - 9 + payload_size;
  for (int i = 0; i < 8; ++i) b.bytes()[1 + i] = static_cast<uint8_t>(content >> (8 * i));
  Status st = put(b.bytes().data(), b.size());
  if (st) st = put(payload, payload_size);
  if (!st) return st;
  ci.chunk_length = file_pos_ - ci.chunk_offset;
  // The message indexes, one per channel, entries in log-time order.
  RecordBuf idx;
  const uint64_t index_start = file_pos_;
  for (auto& [channel, entries] : chunk_index_) {
    std::stable_sort(entries.begin(), entries.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    ci.message_index_offsets[channel] = index_start + idx.size();
    const size_t m = idx.beginRecord(Op::kMessageIndex);
    idx.u16(channel);
    idx.u32(static_cast<uint32_t>(entries.size() * 16));
    for (const auto& [t, off] : entries) {
      idx.u64(t);
      idx.u64(off);
    }
    idx.endRecord(m);
  }
  if (!(st = put(idx.bytes().data(), idx.size()))) return st;
  ci.message_index_length = idx.size();
  chunk_indexes_.push_back(ci);
  uncompressed_total_ += raw.size();
  ++stats_.chunk_count;
  chunk_.clear();
  chunk_schemas_.clear();
  chunk_channels_.clear();
  chunk_index_.clear();
  chunk_has_messages_ = false;
  if (opt_.sync_chunks) ::fdatasync(fd_);
  return Status::ok();
}

Status McapWriter::close() {
  if (!isOpen()) return error_;
  Status st = flushChunk();
  if (st) {
    RecordBuf b;
    size_t r = b.beginRecord(Op::kDataEnd);
    b.u32(data_crc_);  // the CRC of every byte before this record
    b.endRecord(r);
    st = put(b.bytes().data(), b.size());
  }
  if (st) {
    const uint64_t summary_start = file_pos_;
    RecordBuf s;
    struct Group {
      Op op;
      uint64_t start, length;
    };
    std::vector<Group> groups;
    auto group = [&](Op op, auto&& body) {
      const size_t before = s.size();
      body();
      if (s.size() > before) groups.push_back({op, summary_start + before, s.size() - before});
    };
    group(Op::kSchema, [&] {
      for (const Schema& x : schemas_) writeSchema(s, x);
    });
    group(Op::kChannel, [&] {
      for (const Channel& x : channels_) writeChannel(s, x);
    });
    group(Op::kChunkIndex, [&] {
      for (const ChunkIndex& c : chunk_indexes_) {
        const size_t k = s.beginRecord(Op::kChunkIndex);
        s.u64(c.start_time);
        s.u64(c.end_time);
        s.u64(c.chunk_offset);
        s.u64(c.chunk_length);
        s.u16u64Map(c.message_index_offsets);
        s.u64(c.message_index_length);
        s.str(c.compression);
        s.u64(c.compressed_size);
        s.u64(c.uncompressed_size);
        s.endRecord(k);
      }
    });
    group(Op::kStatistics, [&] {
      const size_t k = s.beginRecord(Op::kStatistics);
      s.u64(stats_.message_count);
      s.u16(static_cast<uint16_t>(schemas_.size()));
      s.u32(static_cast<uint32_t>(channels_.size()));
      s.u32(0);  // attachments
      s.u32(0);  // metadata
      s.u32(stats_.chunk_count);
      s.u64(stats_.message_count ? stats_.start_time : 0);
      s.u64(stats_.message_count ? stats_.end_time : 0);
      s.u16u64Map(stats_.channel_message_counts);
      s.endRecord(k);
    });
    const uint64_t offsets_start = summary_start + s.size();
    for (const Group& g : groups) {
      const size_t k = s.beginRecord(Op::kSummaryOffset);
      s.u8(static_cast<uint8_t>(g.op));
      s.u64(g.start);
      s.u64(g.length);
      s.endRecord(k);
    }
    // The footer; the summary CRC runs from the summary's start through summary_offset_start.
    // (The footer's length is written out first: it is inside the CRC.)
    s.u8(static_cast<uint8_t>(Op::kFooter));
    s.u64(8 + 8 + 4);
    s.u64(summary_start);
    s.u64(groups.empty() ? 0 : offsets_start);
    const uint32_t summary_crc = crc32(0, s.bytes().data(), s.size());
    s.u32(summary_crc);
    s.raw(kMcapMagic, sizeof kMcapMagic);
    st = put(s.bytes().data(), s.size());
  }
  if (::close(fd_) != 0 && st) st = fail({StatusCode::kIoError, "close: " + osError(errno), path_});
  fd_ = -1;
  return st;
}

}  // namespace waymark::rec
