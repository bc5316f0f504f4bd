#include "record/mcap_reader.h"

#include <algorithm>
#include <cerrno>
#include <cstring>

#include <fcntl.h>
#include <lz4frame.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zstd.h>

namespace waymark::rec {
namespace {

// Chunks above this uncompressed size are refused rather than allocated (writers use ~1–4 MiB).
constexpr uint64_t kMaxChunkBytes = 512ull << 20;
constexpr uint64_t kMaxSummaryBytes = 256ull << 20;
constexpr size_t kFooterRecord = 1 + 8 + 8 + 8 + 4;

}  // namespace

// Bounds-checked little-endian reading of one record's content.
struct Cursor {
  const uint8_t* p;
  size_t n;
  size_t i = 0;
  bool ok = true;
  bool need(size_t k) {
    if (!ok || n - i < k) ok = false;
    return ok;
  }
  uint64_t le(int bytes) {
    if (!need(static_cast<size_t>(bytes))) return 0;
    uint64_t v = 0;
    for (int k = 0; k < bytes; ++k) v |= static_cast<uint64_t>(p[i + k]) << (8 * k);
    i += static_cast<size_t>(bytes);
    return v;
  }
  uint8_t u8() { return static_cast<uint8_t>(le(1)); }
  uint16_t u16() { return static_cast<uint16_t>(le(2)); }
  uint32_t u32() { return static_cast<uint32_t>(le(4)); }
  uint64_t u64() { return le(8); }
  std::string str() {
    const uint32_t len = u32();
    if (!need(len)) return {};
    std::string s(reinterpret_cast<const char*>(p + i), len);
    i += len;
    return s;
  }
  std::map<std::string, std::string> strMap() {
    std::map<std::string, std::string> m;
    const uint32_t len = u32();
    if (!need(len)) return m;
    const size_t end = i + len;
    while (ok && i < end) {
      std::string k = str();
      std::string v = str();
      if (ok) m[k] = v;
    }
    if (i != end) ok = false;
    return m;
  }
  std::map<uint16_t, uint64_t> u16u64Map() {
    std::map<uint16_t, uint64_t> m;
    const uint32_t len = u32();
    if (!need(len) || len % 10) {
      ok = false;
      return m;
    }
    for (uint32_t k = 0; k < len / 10; ++k) {
      const uint16_t key = u16();
      m[key] = u64();
    }
    return m;
  }
};

namespace {

bool parseSchema(Cursor c, Schema& s) {
  s.id = c.u16();
  s.name = c.str();
  s.encoding = c.str();
  s.data = c.str();
  return c.ok && s.id != 0;
}

bool parseChannel(Cursor c, Channel& ch) {
  ch.id = c.u16();
  ch.schema_id = c.u16();
  ch.topic = c.str();
  ch.message_encoding = c.str();
  ch.metadata = c.strMap();
  return c.ok;
}

bool parseMessage(Cursor c, McapMessage& m) {
  m.channel_id = c.u16();
  m.sequence = c.u32();
  m.log_time = c.u64();
  m.publish_time = c.u64();
  if (!c.ok) return false;
  m.data.assign(c.p + c.i, c.p + c.n);
  return true;
}

// The fixed part of a Chunk record's content, up to its records field.
struct ChunkHead {
  uint64_t start = 0, end = 0, uncompressed_size = 0;
  uint32_t crc = 0;
  std::string compression;
  uint64_t records_size = 0;
  size_t records_at = 0;  // offset of the records inside the content
};

bool parseChunkHead(Cursor& c, ChunkHead& h) {
  h.start = c.u64();
  h.end = c.u64();
  h.uncompressed_size = c.u64();
  h.crc = c.u32();
  h.compression = c.str();
  h.records_size = c.u64();
  h.records_at = c.i;
  return c.ok;
}

// Walks the records in a buffer: fn(op, content cursor); false from fn stops.
template <class Fn>
bool eachRecord(const uint8_t* p, size_t n, Fn&& fn) {
  size_t i = 0;
  while (i < n) {
    if (n - i < 9) return false;
    const uint8_t op = p[i];
    uint64_t len = 0;
    for (int k = 0; k < 8; ++k) len |= static_cast<uint64_t>(p[i + 1 + k]) << (8 * k);
    if (len > n - i - 9) return false;
    if (!fn(op, Cursor{p + i + 9, static_cast<size_t>(len)}, i)) return true;
    i += 9 + static_cast<size_t>(len);
  }
  return true;
}

std::string at(uint64_t offset) {
  return "byte " + std::to_string(offset);
}

}  // namespace

McapReader::~McapReader() {
  if (fd_ >= 0) ::close(fd_);
}

void McapReader::problem(const std::string& s) {
  if (std::find(problems_.begin(), problems_.end(), s) == problems_.end()) problems_.push_back(s);
}

bool McapReader::readAt(uint64_t offset, size_t n, std::vector<uint8_t>& out) const {
  if (offset > size_ || n > size_ - offset) return false;
  out.resize(n);
  size_t done = 0;
  while (done < n) {
    const ssize_t r = ::pread(fd_, out.data() + done, n - done, static_cast<off_t>(offset + done));
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) return false;
    done += static_cast<size_t>(r);
  }
  return true;
}

uint16_t McapReader::channelOf(const std::string& topic) const {
  for (const auto& [id, c] : channels_)
    if (c.topic == topic) return id;
  return 0;
}

Status McapReader::open(const std::string& path) {
  if (fd_ >= 0) ::close(fd_);
  fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd_ < 0)
    return {StatusCode::kNotFound, std::string("cannot open: ") + std::strerror(errno), path};
  path_ = path;
  schemas_.clear();
  channels_.clear();
  chunks_.clear();
  stats_ = {};
  indexed_ = false;
  lost_bytes_ = 0;
  problems_.clear();
  bad_chunks_.clear();
  struct stat sb {};
  if (::fstat(fd_, &sb) != 0) return {StatusCode::kIoError, "cannot read file size", path};
  size_ = static_cast<uint64_t>(sb.st_size);
  std::vector<uint8_t> head;
  if (!readAt(0, 8 + 9, head) || std::memcmp(head.data(), kMcapMagic, 8) != 0)
    return {StatusCode::kCorrupt, "not an MCAP file (no MCAP magic at the start)", path};
  uint64_t hlen = 0;
  for (int k = 0; k < 8; ++k) hlen |= static_cast<uint64_t>(head[9 + k]) << (8 * k);
  std::vector<uint8_t> header;
  if (head[8] != static_cast<uint8_t>(Op::kHeader) || hlen > (1u << 20) ||
      !readAt(17, hlen, header))
    return {StatusCode::kCorrupt, "MCAP header record is missing or damaged", path};
  Cursor hc{header.data(), header.size()};
  profile_ = hc.str();
  library_ = hc.str();
  // The footer and the summary, when the file is whole.
  std::vector<uint8_t> tail;
  const bool whole = size_ >= 17 + hlen + kFooterRecord + 8 &&
                     readAt(size_ - 8 - kFooterRecord, kFooterRecord + 8, tail) &&
                     std::memcmp(tail.data() + kFooterRecord, kMcapMagic, 8) == 0 &&
                     tail[0] == static_cast<uint8_t>(Op::kFooter);
  if (whole) {
    const Status st = readSummary(size_ - 8 - kFooterRecord);
    if (st) {
      indexed_ = true;
      return Status::ok();
    }
    problem("summary unusable (" + st.message() + "); the file was scanned instead");
    schemas_.clear();
    channels_.clear();
    chunks_.clear();
    stats_ = {};
  } else {
    problem("no footer: the recording was cut short; scanned up to its last complete record");
  }
  scan();
  return Status::ok();
}

bool McapReader::learn(uint8_t op, const Cursor& c) {
  if (op == static_cast<uint8_t>(Op::kSchema)) {
    Schema s;
    if (parseSchema(c, s)) schemas_[s.id] = s;
    return true;
  }
  if (op == static_cast<uint8_t>(Op::kChannel)) {
    Channel ch;
    if (parseChannel(c, ch)) channels_[ch.id] = ch;
    return true;
  }
  return false;
}

Status McapReader::readSummary(uint64_t footer_offset) {
  std::vector<uint8_t> footer;
  readAt(footer_offset, kFooterRecord, footer);
  Cursor fc{footer.data() + 9, kFooterRecord - 9};
  const uint64_t summary_start = fc.u64();
  (void)fc.u64();  // summary_offset_start: the groups are found by walking the summary
  const uint32_t summary_crc = fc.u32();
  if (summary_start == 0) return {StatusCode::kNotFound, "the file has no summary"};
  if (summary_start >= footer_offset || footer_offset - summary_start > kMaxSummaryBytes)
    return {StatusCode::kCorrupt, "summary offset out of range"};
  std::vector<uint8_t> summary;
  if (!readAt(summary_start, footer_offset - summary_start, summary))
    return {StatusCode::kIoError, "cannot read the summary"};
  if (summary_crc != 0) {
    uint32_t crc = crc32(0, summary.data(), summary.size());
    crc = crc32(crc, footer.data(), 1 + 8 + 8 + 8);
    if (crc != summary_crc) return {StatusCode::kCorrupt, "summary CRC mismatch"};
  }
  bool have_stats = false;
  const bool ok = eachRecord(summary.data(), summary.size(), [&](uint8_t op, Cursor c, size_t) {
    if (learn(op, c)) {
    } else if (op == static_cast<uint8_t>(Op::kChunkIndex)) {
      ChunkIndex ci;
      ci.start_time = c.u64();
      ci.end_time = c.u64();
      ci.chunk_offset = c.u64();
      ci.chunk_length = c.u64();
      ci.message_index_offsets = c.u16u64Map();
      ci.message_index_length = c.u64();
      ci.compression = c.str();
      ci.compressed_size = c.u64();
      ci.uncompressed_size = c.u64();
      if (c.ok && ci.chunk_offset < size_ && ci.chunk_length <= size_ - ci.chunk_offset)
        chunks_.push_back(ci);
      else
        problem("a chunk index points outside the file");
    } else if (op == static_cast<uint8_t>(Op::kStatistics)) {
      stats_.message_count = c.u64();
      stats_.schema_count = c.u16();
      stats_.channel_count = c.u32();
      stats_.attachment_count = c.u32();
      stats_.metadata_count = c.u32();
      stats_.chunk_count = c.u32();
      stats_.start_time = c.u64();
      stats_.end_time = c.u64();
      stats_.channel_message_counts = c.u16u64Map();
      have_stats = c.ok;
    }
    return true;
  });
  if (!ok) return {StatusCode::kCorrupt, "summary records are damaged"};
  if (!have_stats) stats_.chunk_count = static_cast<uint32_t>(chunks_.size());
  std::stable_sort(chunks_.begin(), chunks_.end(), [](const ChunkIndex& a, const ChunkIndex& b) {
    return a.start_time < b.start_time;
  });
  return Status::ok();
}

void McapReader::scan() {
  std::vector<uint8_t> head(9), content, records;
  uint64_t pos = 8;
  bool started = false;
  while (pos < size_) {
    if (!readAt(pos, 9, head)) break;
    uint64_t len = 0;
    for (int k = 0; k < 8; ++k) len |= static_cast<uint64_t>(head[1 + k]) << (8 * k);
    if (len > size_ - pos - 9) break;  // cut short here
    const uint8_t op = head[0];
    const uint64_t next = pos + 9 + len;
    if (!started) {  // the header
      started = true;
      pos = next;
      continue;
    }
    if (op == static_cast<uint8_t>(Op::kDataEnd) || op == static_cast<uint8_t>(Op::kFooter)) {
      pos = size_;
      break;
    }
    if (op == static_cast<uint8_t>(Op::kChunk)) {
      std::vector<uint8_t> fixed;
      readAt(pos + 9, static_cast<size_t>(std::min<uint64_t>(len, 4096)), fixed);
      Cursor c{fixed.data(), fixed.size()};
      ChunkHead h;
      if (parseChunkHead(c, h) && h.records_size <= len - h.records_at) {
        ChunkIndex ci;
        ci.start_time = h.start;
        ci.end_time = h.end;
        ci.chunk_offset = pos;
        ci.chunk_length = 9 + len;
        ci.compression = h.compression;
        ci.compressed_size = h.records_size;
        ci.uncompressed_size = h.uncompressed_size;
        chunks_.push_back(ci);
        if (loadChunk(ci, records)) {
          eachRecord(records.data(), records.size(), [&](uint8_t rop, Cursor rc, size_t) {
            if (learn(rop, rc)) {
            } else if (rop == static_cast<uint8_t>(Op::kMessage)) {
              const uint16_t channel = rc.u16();
              (void)rc.u32();
              const uint64_t t = rc.u64();
              if (rc.ok) {
                if (stats_.message_count == 0 || t < stats_.start_time) stats_.start_time = t;
                stats_.end_time = std::max(stats_.end_time, t);
                ++stats_.message_count;
                ++stats_.channel_message_counts[channel];
              }
            }
            return true;
          });
        }
      } else {
        problem("chunk at " + at(pos) + ": damaged chunk header");
      }
    } else if (op == static_cast<uint8_t>(Op::kMessageIndex) && !chunks_.empty()) {
      std::vector<uint8_t> ch;
      if (readAt(pos + 9, 2, ch)) {
        const uint16_t channel = static_cast<uint16_t>(ch[0] | (ch[1] << 8));
        chunks_.back().message_index_offsets[channel] = pos;
        chunks_.back().message_index_length += 9 + len;
      }
    } else if ((op == static_cast<uint8_t>(Op::kSchema) ||
                op == static_cast<uint8_t>(Op::kChannel)) &&
               len < (16u << 20) && readAt(pos + 9, len, content)) {
      learn(op, Cursor{content.data(), content.size()});
    }
    pos = next;
  }
  lost_bytes_ = pos < size_ ? size_ - pos : 0;
  stats_.chunk_count = static_cast<uint32_t>(chunks_.size());
  stats_.channel_count = static_cast<uint32_t>(channels_.size());
  stats_.schema_count = static_cast<uint16_t>(schemas_.size());
}

bool McapReader::loadChunk(const ChunkIndex& ci, std::vector<uint8_t>& records) {
  if (bad_chunks_.count(ci.chunk_offset)) return false;
  auto bad = [&](const std::string& why) {
    problem("chunk at " + at(ci.chunk_offset) + ": " + why);
    bad_chunks_.insert(ci.chunk_offset);
    return false;
  };
  std::vector<uint8_t> raw;
  if (ci.chunk_length < 9 || !readAt(ci.chunk_offset, static_cast<size_t>(ci.chunk_length), raw))
    return bad("outside the file");
  if (raw[0] != static_cast<uint8_t>(Op::kChunk)) return bad("not a chunk record");
  Cursor c{raw.data() + 9, raw.size() - 9};
  ChunkHead h;
  if (!parseChunkHead(c, h) || h.records_size > c.n - h.records_at)
    return bad("damaged chunk header");
  if (h.uncompressed_size > kMaxChunkBytes) return bad("uncompressed size too large");
  const uint8_t* src = c.p + h.records_at;
  const size_t n = static_cast<size_t>(h.records_size);
  records.resize(static_cast<size_t>(h.uncompressed_size));
  if (h.compression.empty()) {
    if (n != records.size()) return bad("size mismatch");
    if (n > 0) std::memcpy(records.data(), src, n);
  } else if (h.compression == "zstd") {
    const size_t got = ZSTD_decompress(records.data(), records.size(), src, n);
    if (ZSTD_isError(got) || got != records.size())
      return bad(std::string("zstd: ") +
                 (ZSTD_isError(got) ? ZSTD_getErrorName(got) : "size mismatch"));
  } else if (h.compression == "lz4") {
    LZ4F_dctx* dctx = nullptr;
    if (LZ4F_isError(LZ4F_createDecompressionContext(&dctx, LZ4F_VERSION)))
      return bad("lz4 context");
    size_t in_done = 0, out_done = 0;
    size_t rc = 1;
    while (rc != 0 && in_done < n) {
      size_t in_size = n - in_done, out_size = records.size() - out_done;
      rc = LZ4F_decompress(dctx, records.data() + out_done, &out_size, src + in_done, &in_size,
                           nullptr);
      if (LZ4F_isError(rc)) break;
      in_done += in_size;
      out_done += out_size;
      if (in_size == 0 && out_size == 0) break;
    }
    LZ4F_freeDecompressionContext(dctx);
    if (LZ4F_isError(rc) || out_done != records.size())
      return bad(std::string("lz4: ") +
                 (LZ4F_isError(rc) ? LZ4F_getErrorName(rc) : "size mismatch"));
  } else {
    return bad("unsupported compression '" + h.compression + "'");
  }
  if (h.crc != 0 && crc32(0, records.data(), records.size()) != h.crc) return bad("CRC mismatch");
  return true;
}

Status McapReader::readMessages(const std::function<bool(const McapMessage&)>& fn, uint64_t start,
                                uint64_t end, const std::set<uint16_t>& channels) {
  if (fd_ < 0) return {StatusCode::kInvalidArgument, "no file open"};
  std::vector<uint8_t> records;
  std::vector<McapMessage> batch;
  for (const ChunkIndex& ci : chunks_) {
    if (ci.end_time < start || ci.start_time > end) continue;
    if (!loadChunk(ci, records)) continue;
    batch.clear();
    const bool ok = eachRecord(records.data(), records.size(), [&](uint8_t op, Cursor c, size_t) {
      if (op != static_cast<uint8_t>(Op::kMessage)) return true;
      McapMessage m;
      if (!parseMessage(c, m)) return true;
      if (m.log_time < start || m.log_time > end) return true;
      if (!channels.empty() && !channels.count(m.channel_id)) return true;
      batch.push_back(std::move(m));
      return true;
    });
    if (!ok) problem("chunk at " + at(ci.chunk_offset) + ": records damaged after a point");
    std::stable_sort(batch.begin(), batch.end(), [](const McapMessage& a, const McapMessage& b) {
      return a.log_time < b.log_time;
    });
    for (const McapMessage& m : batch)
      if (!fn(m)) return Status::ok();
  }
  return Status::ok();
}

bool McapReader::messageIndex(const ChunkIndex& ci, uint16_t channel,
                              std::vector<std::pair<uint64_t, uint64_t>>& out) {
  out.clear();
  const auto it = ci.message_index_offsets.find(channel);
  if (it == ci.message_index_offsets.end()) return false;
  std::vector<uint8_t> head, index;
  if (!readAt(it->second, 9, head) || head[0] != static_cast<uint8_t>(Op::kMessageIndex)) {
    problem("message index at " + at(it->second) + " is damaged");
    return false;
  }
  uint64_t len = 0;
  for (int k = 0; k < 8; ++k) len |= static_cast<uint64_t>(head[1 + k]) << (8 * k);
  if (len > (256u << 20) || !readAt(it->second + 9, static_cast<size_t>(len), index)) return false;
  Cursor c{index.data(), index.size()};
  if (c.u16() != channel) return false;
  const uint32_t bytes = c.u32();
  if (!c.need(bytes) || bytes % 16) return false;
  out.reserve(bytes / 16);
  for (uint32_t k = 0; k < bytes / 16; ++k) {
    const uint64_t t = c.u64(), off = c.u64();
    out.push_back({t, off});
  }
  return true;
}

std::vector<uint64_t> McapReader::messageTimes(uint16_t channel) {
  std::vector<uint64_t> times;
  std::vector<std::pair<uint64_t, uint64_t>> index;
  bool complete = fd_ >= 0;
  for (const ChunkIndex& ci : chunks_) {
    if (messageIndex(ci, channel, index)) {
      for (const auto& e : index) times.push_back(e.first);
    } else if (ci.message_index_offsets.empty()) {
      complete = false;  // a chunk without indexes (a file cut short): read it
    }
  }
  if (!complete) {
    times.clear();
    // A file cut short: the times of the messages that could be read are the answer.
    static_cast<void>(readMessages(
        [&](const McapMessage& m) {
          times.push_back(m.log_time);
          return true;
        },
        0, UINT64_MAX, {channel}));
  }
  std::sort(times.begin(), times.end());
  return times;
}

Status McapReader::seek(uint16_t channel, uint64_t time, McapMessage& out) {
  if (fd_ < 0) return {StatusCode::kInvalidArgument, "no file open"};
  std::vector<uint8_t> records;
  std::vector<std::pair<uint64_t, uint64_t>> index;
  for (const ChunkIndex& ci : chunks_) {
    if (ci.end_time < time) continue;
    if (!messageIndex(ci, channel, index)) continue;
    uint64_t offset = UINT64_MAX, best = UINT64_MAX;
    for (const auto& [t, off] : index) {
      if (t >= time && t < best) {
        best = t;
        offset = off;
      }
    }
    if (offset == UINT64_MAX || !loadChunk(ci, records)) continue;
    if (offset > records.size() || records.size() - offset < 9) continue;
    bool found = false;
    eachRecord(records.data() + offset, records.size() - offset,
               [&](uint8_t op, Cursor mc, size_t) {
                 found = op == static_cast<uint8_t>(Op::kMessage) && parseMessage(mc, out);
                 return false;
               });
    if (found) return Status::ok();
  }
  return {StatusCode::kNotFound, "no message on that channel at or after the time"};
}

}  // namespace waymark::rec
