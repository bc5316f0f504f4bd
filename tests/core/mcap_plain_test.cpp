// The MCAP writer and reader on plain byte messages, with no ROS types or images over them: every
// compression, two channels interleaved, seeking by the index, the times from the message
// indexes, and a file cut short. The libstdc++ debug-mode job (scripts/waymark-dev debugmode)
// builds this file too. (Waymark's reader on Waymark's writer proves the round trip only;
// tests/interop reads recordings with the reference reader.)
#include <gtest/gtest.h>

#include <filesystem>

#include "record/mcap_reader.h"
#include "record/mcap_writer.h"

namespace waymark::rec {
namespace {

std::vector<uint8_t> body(int k) {
  std::vector<uint8_t> b(1 + k % 300);
  for (size_t i = 0; i < b.size(); ++i) b[i] = static_cast<uint8_t>(k * 31 + i);
  return b;
}

// 2000 messages on two channels, /a every 10 ms and /b every 30 ms, in chunks of about 16 KiB.
std::string writePlain(const std::string& name, Compression c, uint16_t& a, uint16_t& b) {
  const std::string path = testing::TempDir() + "/" + name;
  McapWriter w;
  McapWriterOptions o;
  o.compression = c;
  o.chunk_bytes = 16 << 10;
  EXPECT_TRUE(w.open(path, o));
  const uint16_t schema = w.addSchema("test/Bytes", "ros2msg", "uint8[] data\n");
  a = w.addChannel("/a", schema);
  b = w.addChannel("/b", schema);
  EXPECT_EQ(w.addChannel("/a", schema), a);  // the same topic again: the same channel
  for (int k = 0; k < 2000; ++k) {
    const uint64_t t = 1'000'000'000ull + k * 10'000'000ull;
    EXPECT_TRUE(w.write(k % 3 == 0 ? b : a, t, body(k)));
  }
  EXPECT_TRUE(w.close());
  return path;
}

TEST(McapPlain, EveryCompressionRoundTripsAndSeeksByTheIndex) {
  for (const Compression c : {Compression::kNone, Compression::kLz4, Compression::kZstd}) {
    uint16_t a = 0, b = 0;
    const std::string path =
        writePlain(std::string("plain_") + compressionName(c) + ".mcap", c, a, b);
    McapReader r;
    ASSERT_TRUE(r.open(path)) << compressionName(c);
    EXPECT_TRUE(r.indexed());
    EXPECT_GT(r.chunks().size(), 5u);
    EXPECT_EQ(r.statistics().message_count, 2000u);
    int n = 0;
    bool same = true;
    ASSERT_TRUE(r.readMessages([&](const McapMessage& m) {
      const int k = static_cast<int>((m.log_time - 1'000'000'000ull) / 10'000'000ull);
      same = same && m.data == body(k) && m.channel_id == (k % 3 == 0 ? b : a);
      ++n;
      return true;
    }));
    EXPECT_EQ(n, 2000);
    EXPECT_TRUE(same) << compressionName(c);
    McapMessage m;
    ASSERT_TRUE(r.seek(b, 1'000'000'000ull + 1000 * 10'000'000ull + 1, m));
    EXPECT_EQ(m.log_time, 1'000'000'000ull + 1002 * 10'000'000ull);  // the next /b: k = 1002
    EXPECT_EQ(m.data, body(1002));
    EXPECT_EQ(r.messageTimes(b).size(), 667u);
    EXPECT_EQ(r.messageTimes(a).size(), 1333u);
  }
}

TEST(McapPlain, AFileCutShortIsReadUpToItsLastCompleteChunk) {
  uint16_t a = 0, b = 0;
  const std::string path = writePlain("plain_cut.mcap", Compression::kZstd, a, b);
  std::filesystem::resize_file(path, std::filesystem::file_size(path) / 2);
  McapReader r;
  ASSERT_TRUE(r.open(path));
  EXPECT_FALSE(r.indexed());
  EXPECT_GT(r.lostBytes(), 0u);
  int n = 0;
  bool same = true;
  ASSERT_TRUE(r.readMessages([&](const McapMessage& m) {
    const int k = static_cast<int>((m.log_time - 1'000'000'000ull) / 10'000'000ull);
    same = same && m.data == body(k);
    ++n;
    return true;
  }));
  EXPECT_GT(n, 300);
  EXPECT_LT(n, 2000);
  EXPECT_TRUE(same);
}

}  // namespace
}  // namespace waymark::rec
