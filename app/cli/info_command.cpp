// waymark-cli info: what a recording holds (its summary, or a scan of a file cut short), and with
// --verify every chunk read back (CRCs and decompression).
#include <array>
#include <cstdio>
#include <iostream>
#include <map>

#include "cli/cli_common.h"
#include "cli/commands.h"
#include "record/mcap_reader.h"

namespace waymark::cli {

int runInfo(int argc, char** argv, int first) {
  Args a(argc, argv, first);
  std::string path;
  bool verify = false;
  while (!a.done() && a.error.empty()) {
    if (a.flag("--verify", verify)) continue;
    a.file(path);
  }
  if (a.error.empty() && path.empty()) a.error = "FILE is required";
  if (!a.error.empty()) {
    std::cerr << "waymark-cli info: " << a.error << "\n";
    return kExitUsage;
  }
  rec::McapReader r;
  Status st = r.open(path);
  uint64_t verified = 0;
  // --verify reads every chunk: CRCs and decompression (the summary alone does not show a flipped
  // bit inside a chunk).
  if (st && verify) st = r.readMessages([&](const rec::McapMessage&) { return ++verified, true; });
  if (!st) {
    std::cerr << "waymark-cli info: " << st.text() << "\n";
    return kExitSomeFailed;
  }
  const rec::Statistics& s = r.statistics();
  const double duration = s.end_time > s.start_time ? (s.end_time - s.start_time) * 1e-9 : 0;
  std::printf("file:        %s (%.2f MB)\n", path.c_str(), r.fileSize() / 1e6);
  std::printf("library:     %s\nprofile:     %s\n", r.library().c_str(), r.profile().c_str());
  std::printf("messages:    %llu\nduration:    %.3f s\n",
              static_cast<unsigned long long>(s.message_count), duration);
  std::printf("start:       %.9f\nend:         %.9f\n", s.start_time * 1e-9, s.end_time * 1e-9);
  std::map<std::string, std::array<uint64_t, 3>> comp;  // chunks, compressed, uncompressed
  for (const rec::ChunkIndex& c : r.chunks()) {
    auto& e = comp[c.compression.empty() ? "none" : c.compression];
    ++e[0];
    e[1] += c.compressed_size;
    e[2] += c.uncompressed_size;
  }
  std::printf("compression:\n");
  for (const auto& [name, e] : comp)
    std::printf("\t%s: [%llu/%zu chunks] [%.2f MiB/%.2f MiB (%.2f%%)]\n", name.c_str(),
                static_cast<unsigned long long>(e[0]), r.chunks().size(), e[2] / 1048576.0,
                e[1] / 1048576.0, e[2] ? 100.0 * (1.0 - static_cast<double>(e[1]) / e[2]) : 0.0);
  std::printf("channels:\n");
  for (const auto& [id, c] : r.channels()) {
    const auto it = s.channel_message_counts.find(id);
    const uint64_t n = it == s.channel_message_counts.end() ? 0 : it->second;
    const auto sc = r.schemas().find(c.schema_id);
    std::printf("\t(%u) %-32s %8llu msgs (%.2f Hz) : %s [%s]\n", id, c.topic.c_str(),
                static_cast<unsigned long long>(n), duration > 0 ? n / duration : 0.0,
                sc == r.schemas().end() ? "?" : sc->second.name.c_str(),
                sc == r.schemas().end() ? "?" : sc->second.encoding.c_str());
  }
  std::printf("index:       %s\n", r.indexed() ? "summary with chunk indexes and statistics"
                                               : "none: the file was scanned");
  if (r.lostBytes() > 0)
    std::printf(
        "lost:        the last %llu bytes (an unfinished chunk); everything before byte %llu is "
        "kept\n",
        static_cast<unsigned long long>(r.lostBytes()),
        static_cast<unsigned long long>(r.fileSize() - r.lostBytes()));
  if (verify)
    std::printf("verified:    %llu messages read back from %zu chunks\n",
                static_cast<unsigned long long>(verified), r.chunks().size());
  for (const std::string& p : r.problems()) std::printf("problem:     %s\n", p.c_str());
  return r.problems().empty() ? kExitOk : kExitSomeFailed;
}

}  // namespace waymark::cli
