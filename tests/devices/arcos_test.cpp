// ARCOS framing against the vectors of docs/arcos.md, corrupted and chunked streams, the SIP's
// fields, and the robot client's odometry against a scripted robot: the parts of the robot link
// with no simulator under them, which the libstdc++ debug-mode job (scripts/waymark-dev
// debugmode) also builds.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <random>

#include "arcos/messages.h"
#include "arcos/packet.h"
#include "arcos/robot_client.h"
#include "testkit/scripted_robot.h"
#include "transport/loopback.h"

namespace waymark::dev::arcos {
namespace {

using testkit::spinFor;

using Bytes = std::vector<uint8_t>;

TEST(ArcosFraming, EncodesTheDocumentedVectors) {
  EXPECT_EQ(command(0), (Bytes{0xFA, 0xFB, 0x03, 0x00, 0x00, 0x00}));
  EXPECT_EQ(command(1), (Bytes{0xFA, 0xFB, 0x03, 0x01, 0x00, 0x01}));
  EXPECT_EQ(command(2), (Bytes{0xFA, 0xFB, 0x03, 0x02, 0x00, 0x02}));
  EXPECT_EQ(command(kEnable, 1), (Bytes{0xFA, 0xFB, 0x06, 0x04, 0x3B, 0x01, 0x00, 0x05, 0x3B}));
  EXPECT_EQ(command(kVel, -100), (Bytes{0xFA, 0xFB, 0x06, 0x0B, 0x1B, 0x64, 0x00, 0x6F, 0x1B}));
  EXPECT_EQ(command(kEStop), (Bytes{0xFA, 0xFB, 0x03, 0x37, 0x00, 0x37}));
  EXPECT_TRUE(encodePacket(1, Bytes(250, 0)).empty());  // strict on send
}

TEST(ArcosFraming, DecodesTheDocumentedVectorsInAnyChunking) {
  Bytes stream;
  for (const Bytes& p : {command(0), command(kEnable, 1), command(kVel, -100), command(kEStop)})
    stream.insert(stream.end(), p.begin(), p.end());
  for (size_t chunk : {size_t(1), size_t(2), size_t(5), stream.size()}) {
    PacketDecoder d;
    std::vector<Packet> got;
    for (size_t i = 0; i < stream.size(); i += chunk) {
      auto v = d.feed(stream.data() + i, std::min(chunk, stream.size() - i));
      got.insert(got.end(), v.begin(), v.end());
    }
    ASSERT_EQ(got.size(), 4u) << chunk;
    EXPECT_EQ(got[1].id, kEnable);
    EXPECT_EQ(intArgument(got[1].data), 1);
    EXPECT_EQ(intArgument(got[2].data), -100);
    EXPECT_EQ(got[3].id, kEStop);
    EXPECT_EQ(d.bad_checksum + d.bad_length + d.garbage_bytes, 0u);
  }
}

TEST(ArcosFraming, AForgedLongHeaderIsDroppedOnceItsTimeIsUp) {
  // Noise forges FA FB with a length of 200; an ESTOP follows 10 ms later, inside the phantom.
  const Bytes forged = {0xFA, 0xFB, 200, 0x0B, 0x3B};
  const Bytes estop = command(kEStop);
  for (double seconds_per_byte : {0.0, 10.0 / 9600}) {
    SCOPED_TRACE(seconds_per_byte);
    PacketDecoder d;
    d.setTiming(seconds_per_byte);
    EXPECT_TRUE(d.feed(forged.data(), forged.size(), 100.000).empty());
    EXPECT_TRUE(d.feed(estop.data(), estop.size(), 100.010).empty()) << "still inside the phantom";
    // The phantom may last its own transmission time (203 bytes) plus the margin, no longer.
    const double allowed = 203 * seconds_per_byte + kPartialMarginS;
    EXPECT_TRUE(d.expire(100.000 + allowed - 0.001).empty());
    const auto got = d.expire(100.000 + allowed + 0.001);
    ASSERT_EQ(got.size(), 1u) << "the ESTOP inside the dropped bytes is found again";
    EXPECT_EQ(got[0].id, kEStop);
    EXPECT_EQ(d.dropped_partials, 1u);
  }
  // Without a clock (now < 0) a partial waits for its bytes, as before.
  PacketDecoder d;
  EXPECT_TRUE(d.feed(forged.data(), forged.size()).empty());
  EXPECT_TRUE(d.feed(estop.data(), estop.size()).empty());
  EXPECT_EQ(d.dropped_partials, 0u);
}

TEST(ArcosFraming, LengthsBeyondAnyKnownPacketAreRefusedAtOnce) {
  Bytes stream = {0xFA, 0xFB, static_cast<uint8_t>(kMaxReceiveLength + 1), 0x20};
  const Bytes estop = command(kEStop);
  stream.insert(stream.end(), estop.begin(), estop.end());
  PacketDecoder d;
  const auto got = d.feed(stream.data(), stream.size(), 1.0);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].id, kEStop);
  EXPECT_EQ(d.bad_length, 1u);
  // The largest length accepted still frames a real packet.
  const Bytes big = encodePacket(0x20, Bytes(kMaxSendBody - 1, 7));
  ASSERT_EQ(big[2], kMaxReceiveLength);
  EXPECT_EQ(d.feed(big.data(), big.size(), 2.0).size(), 1u);
}

TEST(ArcosFraming, RandomCorruptionAndChunkingNeverCrashAndResynchronise) {
  std::mt19937 rng(42);
  for (int trial = 0; trial < 200; ++trial) {
    Bytes stream;
    int good = 0, garbage = 0, corrupted = 0;
    for (int k = 0; k < 20; ++k) {
      const int kind = rng() % 4;
      if (kind == 0) {  // garbage without FA
        const int n = 1 + rng() % 8;
        for (int i = 0; i < n; ++i) stream.push_back(static_cast<uint8_t>(rng() % 0xF0));
        garbage += n;
      } else if (kind == 1) {  // a packet with one flipped payload byte
        Bytes p = command(kVel, static_cast<int>(rng() % 2000) - 1000);
        p[4 + rng() % 3] ^= static_cast<uint8_t>(1 + rng() % 0x0F);
        stream.insert(stream.end(), p.begin(), p.end());
        ++corrupted;
      } else {
        Bytes p = command(kRVel, static_cast<int>(rng() % 200) - 100);
        stream.insert(stream.end(), p.begin(), p.end());
        ++good;
      }
    }
    PacketDecoder d;
    int got = 0;
    for (size_t i = 0; i < stream.size();) {
      const size_t n = std::min<size_t>(1 + rng() % 9, stream.size() - i);
      for (const Packet& p : d.feed(stream.data() + i, n)) got += p.id == kRVel;
      i += n;
    }
    EXPECT_EQ(got, good) << trial;
    EXPECT_EQ(d.bad_checksum, static_cast<uint64_t>(corrupted)) << trial;
    EXPECT_GE(d.garbage_bytes, static_cast<uint64_t>(garbage)) << trial;
  }
  // Impossible length bytes are counted and skipped.
  PacketDecoder d;
  const Bytes bad = {0xFA, 0xFB, 0x01, 0xFA, 0xFB, 0x03, 0x00, 0x00, 0x00};
  EXPECT_EQ(d.feed(bad.data(), bad.size()).size(), 1u);
  EXPECT_EQ(d.bad_length, 1u);
}

TEST(ArcosMessages, SipRoundTripWithOptionalFields) {
  Sip s;
  s.moving = true;
  s.xpos = 0x7FF0;
  s.ypos = 12;
  s.thpos = 4000;
  s.lvel = -250;
  s.rvel = 300;
  s.battery = 125;
  s.stall_bumpers = 0x0301;
  s.flags = 0x21;
  s.sonars = {{1, 500}, {3, 1200}};
  s.has_gripper = s.has_extended = true;
  s.gripstate = kGripClosedBit | kLiftUpBit;
  s.digin = kDiginInnerBeam;
  s.rotvel = -455;
  PacketDecoder d;
  const Bytes b = encodeSip(s);
  const auto p = d.feed(b.data(), b.size());
  ASSERT_EQ(p.size(), 1u);
  const auto r = decodeSip(p[0]);
  ASSERT_TRUE(r);
  EXPECT_TRUE(r->moving);
  EXPECT_EQ(r->xpos, 0x7FF0);
  EXPECT_EQ(r->thpos, 4000);
  EXPECT_EQ(r->lvel, -250);
  EXPECT_EQ(r->sonars.size(), 2u);
  EXPECT_EQ(r->sonars[1].second, 1200);
  EXPECT_TRUE(r->has_gripper);
  EXPECT_EQ(r->gripstate, kGripClosedBit | kLiftUpBit);
  EXPECT_EQ(r->digin, kDiginInnerBeam);
  EXPECT_TRUE(r->has_extended);
  EXPECT_EQ(r->rotvel, -455);
  // A truncated SIP is refused, not read past its end.
  Packet t = p[0];
  t.data.resize(9);
  EXPECT_FALSE(decodeSip(t));
}

TEST(ArcosClient, OdometryUnwrapsAcrossTheFifteenBitWrap) {
  // A scripted server: answers the handshake by hand, then sends SIPs whose 15-bit XPOS and
  // 12-bit THPOS cross their wrap-arounds.
  auto [x, y] = makeLoopback();
  RobotClient u(*x);
  std::vector<Bytes> sips;
  for (int k = 0; k < 6; ++k) {
    Sip s;
    s.xpos = static_cast<uint16_t>((32760 + k * 4) & 0x7FFF);  // 32760 … 32780 wraps at 32768
    s.thpos = static_cast<int16_t>((4090 + k * 3) % 4096);
    sips.push_back(encodeSip(s));
  }
  testkit::ScriptedRobot server(*y, "p3dx", sips);
  ASSERT_TRUE(u.connect());
  spinFor(u, 0.4);
  server.join();
  spinFor(u, 0.1);
  const RobotState s = u.state();
  EXPECT_EQ(s.sip_count, 6u);
  // First SIP: 32760 units read as −8 (15 bits sign-extended); then +20 units in all, each a
  // legacy p3dx unit of 0.485 mm.
  EXPECT_NEAR(s.x_m, (-8 + 20) * 0.485e-3, 1e-9);
  EXPECT_NEAR(s.theta_rad, (-6 + 15) * 2 * M_PI / 4096, 1e-9);
}

TEST(ArcosClient, EstopGoesOutTwiceBackToBackAndLatches) {
  // The two copies (one spoiled by line noise must not lose the stop) as the robot's end of the
  // link receives them, after the handshake a scripted robot answered.
  auto [x, y] = makeLoopback();
  RobotClient u(*x);
  testkit::ScriptedRobot server(*y, "p3dx", {encodeSip(Sip{})});
  ASSERT_TRUE(u.connect());
  server.join();
  ASSERT_TRUE(u.estop());
  PacketDecoder d;
  std::vector<uint8_t> ids;
  uint8_t buf[4096];
  for (int n; (n = y->read(buf, sizeof buf, 50)) > 0;)
    for (const Packet& p : d.feed(buf, static_cast<size_t>(n))) ids.push_back(p.id);
  ASSERT_GE(ids.size(), 2u);
  EXPECT_EQ(ids[ids.size() - 2], kEStop);
  EXPECT_EQ(ids.back(), kEStop);
  EXPECT_TRUE(u.estopLatched());
}

}  // namespace
}  // namespace waymark::dev::arcos
