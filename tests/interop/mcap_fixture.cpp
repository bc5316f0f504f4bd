// Writes recordings with known content through Waymark's session writer (the recorder's own
// path), one per chunk compression, for the independent reader in read_recording.mjs, which
// checks every value against the same formulas.
#include <cmath>
#include <cstdio>
#include <string>

#include "record/session_writer.h"

using namespace waymark;

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: interop_mcap_fixture DIR\n");
    return 2;
  }
  // Each chunk compression with raw frames, then png and jpeg:90 frames (zstd chunks).
  struct Variant {
    rec::Compression c;
    const char* images;
  };
  for (const Variant v :
       {Variant{rec::Compression::kZstd, "raw"}, Variant{rec::Compression::kLz4, "raw"},
        Variant{rec::Compression::kNone, "raw"}, Variant{rec::Compression::kZstd, "png"},
        Variant{rec::Compression::kZstd, "jpeg:90"}}) {
    const rec::Compression c = v.c;
    const std::string images = v.images;
    const std::string path =
        std::string(argv[1]) + "/fixture_" +
        (images != "raw"                ? images.substr(0, images.find(':'))
         : c == rec::Compression::kNone ? std::string("none")
                                        : std::string(rec::compressionName(c))) +
        ".mcap";
    rec::McapWriter w;
    rec::McapWriterOptions o;
    o.compression = c;
    o.chunk_bytes = 32 << 10;  // several chunks
    o.library = "waymark interop fixture";
    Status st = w.open(path, o);
    rec::SessionWriter s(w);
    rec::ImageRecording ir;
    if (!rec::parseImageRecording(images, ir)) return 2;
    s.setImages(ir);
    const uint64_t t0 = 1700000000ull * 1000000000ull;
    loc::CameraInfo info;
    info.width = 64;
    info.height = 48;
    info.fx = 500;
    info.fy = 501;
    info.cx = 32;
    info.cy = 24;
    info.dist = {-0.1, 0.01, 0, 0, 0};
    // The latched topics first, as every recording starts.
    rec::LatchedTopics latched;
    latched.static_tf = {
        rec::mountTransform(t0, "laser", {0.15, 0, 0.3, 0, 0, 0}),
        rec::mountTransform(t0, "ceiling_camera_optical_frame", {0, 0, 0.6, 0, 0, 90})};
    latched.cameras = {{"ceiling_camera", info}};
    if (st) st = s.latched(t0, latched);
    for (int k = 0; k < 60 && st; ++k) {
      const uint64_t t = t0 + static_cast<uint64_t>(k) * 50000000ull;  // 20 Hz
      cv::Mat g(48, 64, CV_8U);
      for (int y = 0; y < 48; ++y)
        for (int x = 0; x < 64; ++x)
          g.at<uint8_t>(y, x) = static_cast<uint8_t>((x * 7 + y * 3 + k * 11) & 0xFF);
      st = s.frame("ceiling_camera", t, g, info);
      if (st && k % 3 == 0) {
        const int j = k / 3;
        map::Scan scan;
        scan.angle_min = -2.0;
        scan.angle_increment = 0.01;
        for (int i = 0; i < 401; ++i)
          // REP 117's cases: no return (0), beyond range_max (6 m), below range_min (1 cm).
          scan.ranges_m.push_back(i % 50 == 0    ? 0.f
                                  : i % 50 == 25 ? 6.f
                                  : i % 50 == 10 ? 0.01f
                                                 : static_cast<float>(1 + 0.01 * j + 0.001 * i));
        st = s.scan(t, scan, 0.02, 5.6, 0.1);
        const rec::Pose2D odom{0.1 * j, 0.05 * j, 0.01 * j};
        if (st) st = s.odometry(t, odom, 0.3, 0.1);
        if (st) st = s.pose(t, {0.1 * j + 0.5, 0.05 * j, 0.01 * j + 0.2}, odom, 1e-4, 2e-4, 3e-4);
        if (st) st = s.groundTruth(t, {0.1 * j + 0.5, 0.05 * j, 0.01 * j + 0.2});
      }
      if (st && k % 10 == 0) {  // Waymark's own messages, with values the reader checks
        const int j = k / 10;
        st = s.missionEvent(t, {0.5 * j, "APPROACH", "event " + std::to_string(j)});
        if (st) st = s.command(t, {bus::CommandKind::kTeleop, 0.25 * j, -0.5, 1.5, -2.5, "hold"});
        if (st)
          st = s.parameters(t, {"pipeline", {"binarize.block_px", "retry.max"}, {31.0 + j, 4}});
        if (st) st = s.linkBytes(t, {j % 2 == 1, {0xFA, 0xFB, static_cast<uint8_t>(j), 0x00}});
        if (st) st = s.cmdVel(t, 0.1 * j, -0.2 * j);
        bus::LogLine line;
        line.seq = static_cast<uint64_t>(j + 1);
        line.level = j % 2 ? bus::LogLine::kWarn : bus::LogLine::kInfo;
        line.text = "line " + std::to_string(j);
        if (st) st = s.log(t, line);
      }
      if (st && k % 30 == 0) {
        map::OccupancyGrid grid(map::GridParams{}, {-1.0, -2.0}, 10, 8);
        for (int y = 0; y < 8; ++y)
          for (int x = 0; x < 10; ++x)
            if ((x + y) % 3 == 0) grid.setProbability(x, y, x == 0 ? 0.05 : 0.95);
        st = s.map(t, grid);
        if (st) st = s.path(t, {{0, 0}, {1, 0}, {1, 1}});
      }
    }
    if (st) st = w.close();
    if (!st) {
      std::fprintf(stderr, "interop_mcap_fixture: %s\n", st.text().c_str());
      return 1;
    }
    std::printf("%s\n", path.c_str());
  }
  return 0;
}
