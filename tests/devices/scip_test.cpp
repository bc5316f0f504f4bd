// SCIP 2.0: codec round trips, the client against the simulated URG over loopback and a pty,
// error statuses, corrupted lines.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <thread>

#include "scip/scip.h"
#include "sim/simulation.h"
#include "testkit/sim_harness.h"
#include "transport/loopback.h"
#include "transport/pty_pair.h"

namespace waymark::dev::scip {
namespace {

TEST(ScipCodec, ChecksumsAndEncodingsFromTheProtocolNotes) {
  EXPECT_EQ(checksum("00"), 'P');  // the ubiquitous "00P" status line
  EXPECT_EQ(checksum("99"), 'b');
  for (uint32_t v : {0u, 1u, 63u, 64u, 4095u, 5600u, 262143u}) {
    const int chars = v < 4096 ? 2 : 3;
    EXPECT_EQ(decodeValue(encodeValue(v, chars), 0, chars), v);
    EXPECT_EQ(decodeValue(encodeValue(v, 3), 0, 3), v);
  }
  EXPECT_EQ(encodeValue(1234, 2), "CB");   // the SCIP 2.0 specification's 2-character example
  EXPECT_EQ(encodeValue(5600, 3), "1GP");  // 5600 = 1·4096 + 23·64 + 32
  EXPECT_FALSE(decodeValue("0 0", 0, 3));
  // A data block splits into 64-character lines, each with its own checksum.
  std::vector<uint32_t> v(100, 1234);
  const std::string block = encodeDataBlock(v, 3);
  std::vector<std::string> lines;
  size_t s = 0, e;
  while ((e = block.find('\n', s)) != std::string::npos) {
    lines.push_back(block.substr(s, e - s));
    s = e + 1;
  }
  ASSERT_EQ(lines.size(), 5u);  // 300 characters → 4 × 64 + 44
  EXPECT_EQ(lines[0].size(), 65u);
  std::string joined;
  ASSERT_TRUE(joinDataLines(lines, joined));
  EXPECT_EQ(joined.size(), 300u);
  lines[2][10] ^= 1;
  EXPECT_FALSE(joinDataLines(lines, joined));
}

TEST(ScipCodec, AnInfoLineWhoseSumIsASemicolonKeepsItsValue) {
  // "TIME:006L" sums to ';': the line ends ";;", and the separator is the one before the sum.
  ASSERT_EQ(checksum("TIME:006L"), ';');
  auto m = parseInfo({"TIME:006L;;", "MODL:UTM-30LX;" + std::string(1, checksum("MODL:UTM-30LX"))});
  EXPECT_EQ(m["TIME"], "006L");
  EXPECT_EQ(m["MODL"], "UTM-30LX");
  // A line whose sum is wrong is not taken: a garbled value is worse than the default.
  m = parseInfo({"ARES:1024;!"});
  EXPECT_EQ(m.count("ARES"), 0u);
}

/// What `link` sends until `end` has arrived (or a second passes with nothing).
std::string readUntil(ByteStream& link, const std::string& end) {
  std::string rx;
  uint8_t buf[512];
  while (rx.find(end) == std::string::npos) {
    const int n = link.read(buf, sizeof buf, 1000);
    if (n <= 0) break;
    rx.append(reinterpret_cast<char*>(buf), static_cast<size_t>(n));
  }
  return rx;
}

struct LaserHarness : testkit::SimHarness {
  explicit LaserHarness(ByteStream& end) : testkit::SimHarness(nullptr, &end) {}
};

TEST(ScipClient, ConnectsReadsParametersAndMatchesRayCasting) {
  auto [a, b] = makeLoopback();
  LaserHarness h(*b);
  ScipClient c(*a);
  ASSERT_TRUE(c.connect());
  EXPECT_EQ(c.params().ares, 1024);
  EXPECT_EQ(c.params().amin, 44);
  EXPECT_EQ(c.params().amax, 725);
  EXPECT_EQ(c.params().afrt, 384);
  EXPECT_NE(c.versionInfo().at("PROT").find("SCIP 2.0"), std::string::npos);
  LaserScan scan;
  EXPECT_FALSE(c.singleScan(scan)) << "GD with the laser off reports an error status";
  ASSERT_TRUE(c.laserOn());
  ASSERT_TRUE(c.singleScan(scan));
  ASSERT_EQ(scan.ranges_m.size(), 725u - 44u + 1u);
  EXPECT_NEAR(scan.angle_min, (44 - 384) * 2 * M_PI / 1024, 1e-12);
  // The robot stands at (1, 1) facing +x in a room whose walls are at x = -0.3 and 6.3: the
  // front reading (step 384) sees the far wall 5.3 m − 0.15 m (laser mount) ahead.
  const float front = scan.ranges_m[384 - 44];
  EXPECT_NEAR(front, 6.3 - 1.0 - 0.15, 0.05);
}

TEST(ScipClient, ContinuousScansArriveAtTenHertzOverAPty) {
  Status st;
  auto pair = PtyPair::create(st);
  ASSERT_TRUE(pair) << st.text();
  LaserHarness h(pair->master());
  std::unique_ptr<ByteStream> link;
  ASSERT_TRUE(openTransport(pair->slavePath(), {}, link));
  ScipClient c(*link);
  ASSERT_TRUE(c.connect());
  ASSERT_TRUE(c.startContinuous(0, 5));
  const auto t0 = std::chrono::steady_clock::now();
  int scans = 0;
  LaserScan s;
  while (scans < 5 && c.nextScan(s, 1000)) ++scans;
  const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(scans, 5);
  EXPECT_NEAR(dt, 0.4, 0.25);  // the first at once, then every 100 ms
  EXPECT_EQ(s.ranges_m.size(), 682u);
  EXPECT_EQ(c.badLines(), 0u);
}

TEST(ScipServer, RefusesBadParametersWithStatuses) {
  auto [a, b] = makeLoopback();
  LaserHarness h(*b);
  auto ask = [&](const std::string& cmd) {
    const std::string line = cmd + "\n";
    EXPECT_TRUE(a->write(reinterpret_cast<const uint8_t*>(line.data()), line.size()));
    const std::string rx = readUntil(*a, "\n\n");
    const size_t nl = rx.find('\n');
    return nl == std::string::npos ? std::string() : rx.substr(nl + 1, 2);
  };
  EXPECT_EQ(ask("BM"), "00");
  EXPECT_EQ(ask("GD0000072501"), "04");  // start below AMIN
  EXPECT_EQ(ask("GD0500040001"), "05");  // end before start
  EXPECT_EQ(ask("GDxx"), "01");
  EXPECT_EQ(ask("XX"), "0E");       // unknown command
  EXPECT_EQ(ask("BM;tag7"), "02");  // already on; tags are echoed
}

TEST(ScipClient, AScannerInTroubleIsReportedWithItsStatusAndScansAgainOnceWell) {
  auto [a, b] = makeLoopback();
  LaserHarness h(*b);
  ScipClient c(*a);
  ASSERT_TRUE(c.connect());
  ASSERT_TRUE(c.laserOn());
  ASSERT_TRUE(c.startContinuous());
  LaserScan s;
  ASSERT_TRUE(c.nextScan(s, 1000));
  // Mid-stream, the scanner reports hardware trouble: the stream ends with that status, and the
  // client says so at once rather than waiting for data that will not come.
  h.with([](sim::Simulation& sim) {
    sim.scip()->setErrorStatus("50");
    return 0;
  });
  Status st;
  for (int i = 0; i < 5 && (st = c.nextScan(s, 1000)); ++i) {
  }
  ASSERT_FALSE(st);
  EXPECT_EQ(st.code(), StatusCode::kIoError);
  EXPECT_NE(st.text().find("status 50 (hardware trouble)"), std::string::npos) << st.text();
  // While in trouble it refuses to measure.
  EXPECT_FALSE(c.laserOn());
  EXPECT_FALSE(c.startContinuous());
  // Well again: scans as before.
  h.with([](sim::Simulation& sim) {
    sim.scip()->setErrorStatus("");
    return 0;
  });
  ASSERT_TRUE(c.laserOn());
  ASSERT_TRUE(c.startContinuous());
  EXPECT_TRUE(c.nextScan(s, 1000));
  EXPECT_EQ(s.ranges_m.size(), 682u);
}

TEST(ScipClient, RepliesThatAreNotScansDoNotStretchTheTimeout) {
  // A peer that keeps answering, but never with a scan, must not hold the caller past its
  // timeout (each reply used to start the wait again).
  auto [a, b] = makeLoopback();
  ScipClient c(*a);
  std::atomic<bool> stop{false};
  std::thread peer([&, link = b.get()] {
    const std::string reply = std::string("II\n00") + checksum("00") + "\n\n";
    while (!stop) {
      static_cast<void>(link->write(reinterpret_cast<const uint8_t*>(reply.data()), reply.size()));
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  });
  LaserScan s;
  const auto t0 = std::chrono::steady_clock::now();
  const Status st = c.nextScan(s, 300);
  const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  stop = true;
  peer.join();
  EXPECT_EQ(st.code(), StatusCode::kNotFound);
  EXPECT_LT(dt, 0.6);
}

TEST(ScipClient, AStreamStillRunningFromBeforeIsNotTakenForTheAnswerToTheNewOne) {
  // After a cable is plugged back, the scans of the stream started before it still arrive, and
  // with count 00 their echo is the very MD the client sends again: a scan (99) is skipped, and
  // the acknowledgement (00) that follows starts the stream.
  auto [a, b] = makeLoopback();
  ScipClient c(*a);
  std::thread peer([link = b.get()] {
    const std::string rx = readUntil(*link, "\n");
    if (rx.find('\n') == std::string::npos) return;
    const std::string cmd = rx.substr(0, rx.find('\n'));
    const std::string ts = encodeValue(1234, 4);
    const std::string reply = cmd + "\n99" + checksum("99") + "\n" + ts + checksum(ts) + "\n" +
                              encodeDataBlock(std::vector<uint32_t>(682, 1000), 3) + "\n" + cmd +
                              "\n00" + checksum("00") + "\n\n";
    static_cast<void>(link->write(reinterpret_cast<const uint8_t*>(reply.data()), reply.size()));
  });
  const Status st = c.startContinuous(0, 0);
  peer.join();
  EXPECT_TRUE(st) << st.text();
}

}  // namespace
}  // namespace waymark::dev::scip
