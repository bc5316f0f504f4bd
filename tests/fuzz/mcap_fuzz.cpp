// libFuzzer: the MCAP reader on a whole file (footer, summary, chunk indexes, chunks, message
// indexes; the scan of a file without a summary), then every message through the ROS 2 decoders
// Waymark replays with (Image, LaserScan), and a seek on every channel.
#include <cstdint>

#include "fuzz_input.h"
#include "record/mcap_reader.h"
#include "record/ros_msgs.h"

using namespace waymark;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  rec::McapReader r;
  if (!r.open(fuzz::scratchFile(data, size, ".mcap"))) return 0;
  (void)r.readMessages([](const rec::McapMessage& m) {
    rec::Header h;
    cv::Mat image;
    (void)rec::decodeImage(m.data.data(), m.data.size(), h, image);
    rec::LaserScan scan;
    (void)rec::decodeLaserScan(m.data.data(), m.data.size(), scan);
    return true;
  });
  for (const auto& [id, channel] : r.channels()) {
    rec::McapMessage m;
    (void)r.seek(id, r.statistics().start_time, m);
  }
  return 0;
}
