#include "record/recover.h"

#include <map>

#include <sys/stat.h>

#include "record/mcap_reader.h"

namespace waymark::rec {
namespace {

bool sameFile(const std::string& a, const std::string& b) {
  struct stat sa {
  }, sb{};
  return ::stat(a.c_str(), &sa) == 0 && ::stat(b.c_str(), &sb) == 0 && sa.st_dev == sb.st_dev &&
         sa.st_ino == sb.st_ino;
}

}  // namespace

Status recoverMcap(const std::string& in, const std::string& out, RecoverReport& report,
                   McapWriterOptions options) {
  report = {};
  if (sameFile(in, out))
    return {StatusCode::kInvalidArgument, "the output would overwrite the input", out};
  McapReader r;
  Status st = r.open(in);
  if (!st) return st;
  report.was_indexed = r.indexed();
  report.chunks_in = r.chunks().size();
  report.lost_bytes = r.lostBytes();
  // The chunks' compression and the file's profile and library, as they were.
  if (!r.chunks().empty() &&
      !parseCompression(
          r.chunks().front().compression.empty() ? "none" : r.chunks().front().compression,
          options.compression))
    options.compression = Compression::kZstd;
  options.profile = r.profile();
  options.library = r.library().empty() ? "waymark recover" : r.library();
  McapWriter w;
  st = w.open(out, options);
  if (!st) return st;
  std::map<uint16_t, uint16_t> channel;  // old id → new id
  for (const auto& [id, ch] : r.channels()) {
    const auto s = r.schemas().find(ch.schema_id);
    const uint16_t schema = s == r.schemas().end()
                                ? 0
                                : w.addSchema(s->second.name, s->second.encoding, s->second.data);
    channel[id] = w.addChannel(ch.topic, schema, ch.message_encoding, ch.metadata);
  }
  Status wst;
  st = r.readMessages([&](const McapMessage& m) {
    const auto it = channel.find(m.channel_id);
    if (it == channel.end()) return true;  // a message whose channel record was lost
    wst = w.write(it->second, m.log_time, m.publish_time, m.data.data(), m.data.size());
    return static_cast<bool>(wst);
  });
  const Status closed = w.close();
  report.messages = w.messageCount();
  report.problems = r.problems();
  if (!wst) return wst;
  return closed ? st : closed;
}

}  // namespace waymark::rec
