#include "record/bag_metadata.h"

#include <cstdio>
#include <fstream>
#include <sstream>

#include "record/mcap_reader.h"

namespace waymark::rec {

std::string yamlQuoted(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\')
      out += '\\', out += c;
    else if (c == '\n')
      out += "\\n";
    else if (c == '\t')
      out += "\\t";
    else
      out += c;
  }
  return out + "\"";
}

Status writeBagMetadata(const std::string& dir, const std::string& mcap_name) {
  McapReader r;
  Status st = r.open(dir + "/" + mcap_name);
  if (!st) return st;
  if (!r.indexed())
    return {StatusCode::kInvalidArgument, "no summary: recover it first", dir + "/" + mcap_name};
  const Statistics& s = r.statistics();
  const uint64_t start = s.message_count ? s.start_time : 0;
  const uint64_t duration =
      s.message_count && s.end_time > s.start_time ? s.end_time - s.start_time : 0;
  // The layout of rosbag2_storage's YAML (metadata_io.cpp): keys and nesting as ROS 2 Humble
  // reads them; rosbag2 itself uses no compression here (the MCAP compresses its chunks).
  std::ostringstream y;
  y << "rosbag2_bagfile_information:\n"
    << "  version: 5\n"
    << "  storage_identifier: mcap\n"
    << "  duration:\n    nanoseconds: " << duration << "\n"
    << "  starting_time:\n    nanoseconds_since_epoch: " << start << "\n"
    << "  message_count: " << s.message_count << "\n"
    << "  topics_with_message_count:\n";
  for (const auto& [id, ch] : r.channels()) {
    const auto sc = r.schemas().find(ch.schema_id);
    const auto n = s.channel_message_counts.find(id);
    const auto q = ch.metadata.find("offered_qos_profiles");
    y << "    - topic_metadata:\n"
      << "        name: " << ch.topic << "\n"
      << "        type: " << (sc == r.schemas().end() ? std::string() : sc->second.name) << "\n"
      << "        serialization_format: " << ch.message_encoding << "\n"
      << "        offered_qos_profiles: " << yamlQuoted(q == ch.metadata.end() ? "" : q->second)
      << "\n"
      << "      message_count: " << (n == s.channel_message_counts.end() ? 0 : n->second) << "\n";
  }
  y << "  compression_format: \"\"\n"
    << "  compression_mode: \"\"\n"
    << "  relative_file_paths:\n    - " << mcap_name << "\n"
    << "  files:\n"
    << "    - path: " << mcap_name << "\n"
    << "      starting_time:\n        nanoseconds_since_epoch: " << start << "\n"
    << "      duration:\n        nanoseconds: " << duration << "\n"
    << "      message_count: " << s.message_count << "\n";
  const std::string path = dir + "/metadata.yaml", tmp = path + ".part";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    f << y.str();
    f.flush();
    if (!f) {
      std::remove(tmp.c_str());
      return {StatusCode::kIoError, "cannot write the bag's metadata", path};
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    return {StatusCode::kIoError, "cannot write the bag's metadata", path};
  return Status::ok();
}

}  // namespace waymark::rec
