// Links that line noise cannot stall: the real clients against the real simulated servers over a
// pseudo-terminal, with faults injected on the simulator's side of the wire (dev::FaultyLink).
// A forged long header must not swallow an E-STOP; a minute at 1e-3 bit errors per byte must
// not cost the link, and nothing damaged may be obeyed.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#include <set>
#include <thread>

#include "arcos/packet.h"
#include "arcos/robot_client.h"
#include "common/stats.h"
#include "scip/scip.h"
#include "sim/simulation.h"
#include "testkit/scripted_robot.h"
#include "testkit/sim_harness.h"
#include "transport/faulty_link.h"
#include "transport/pty_pair.h"

namespace waymark::dev {
namespace {

using arcos::LinkState;
using arcos::Packet;
using arcos::RobotClient;

// Every packet that crosses a link in one direction, decoded as the receiver decodes it.
class PacketLog : public ByteStream {
 public:
  explicit PacketLog(ByteStream& inner, bool log_reads) : inner_(inner), log_reads_(log_reads) {}
  using ByteStream::write;
  Status write(const uint8_t* d, size_t n) override {
    if (!log_reads_) note(d, n);
    return inner_.write(d, n);
  }
  int read(uint8_t* buf, size_t max, int timeout_ms) override {
    const int n = inner_.read(buf, max, timeout_ms);
    if (log_reads_ && n > 0) note(buf, static_cast<size_t>(n));
    return n;
  }
  bool isOpen() const override { return inner_.isOpen(); }
  void close() override { inner_.close(); }
  std::string describe() const override { return inner_.describe(); }
  Status setBaud(int b) override { return inner_.setBaud(b); }
  std::set<std::vector<uint8_t>> packets() const {
    std::lock_guard<std::mutex> lk(mu_);
    return seen_;
  }

 private:
  void note(const uint8_t* d, size_t n) {
    std::lock_guard<std::mutex> lk(mu_);
    for (const Packet& p : decoder_.feed(d, n, steadySeconds())) {
      std::vector<uint8_t> key = {p.id};
      key.insert(key.end(), p.data.begin(), p.data.end());
      seen_.insert(key);
    }
  }
  ByteStream& inner_;
  bool log_reads_;
  mutable std::mutex mu_;
  arcos::PacketDecoder decoder_;
  std::set<std::vector<uint8_t>> seen_;
};

struct NoisyRobot {
  explicit NoisyRobot(double bit_error_rate) {
    Status st;
    pair = PtyPair::create(st);
    EXPECT_TRUE(pair) << st.text();
    wire = std::make_unique<FaultyLink>(pair->master(), 12345);
    LinkFaults f;
    f.bit_error_rate = bit_error_rate;
    wire->setFaults(f);
    obeyed = std::make_unique<PacketLog>(*wire, true);
    harness = std::make_unique<testkit::SimHarness>(obeyed.get(), nullptr);
    EXPECT_TRUE(openTransport(pair->slavePath(), {}, link));
    sent = std::make_unique<PacketLog>(*link, false);
  }
  ~NoisyRobot() { harness.reset(); }
  std::unique_ptr<PtyPair> pair;
  std::unique_ptr<FaultyLink> wire;
  std::unique_ptr<PacketLog> obeyed;
  std::unique_ptr<testkit::SimHarness> harness;
  std::unique_ptr<ByteStream> link;
  std::unique_ptr<PacketLog> sent;
};

void spinFor(RobotClient& c, double seconds) {
  testkit::spinFor(c, seconds, 5);
}

// The stop's time is printed, not bounded here: on a loaded machine the simulator's real-time
// loop and this thread both lag, and a bound in milliseconds tests the machine. What is checked is
// the order of events: the forged partial was dropped, and the ESTOP behind it then stopped the
// robot. (bench_estop measures the key-to-wire time.)
TEST(NoisyLink, AnEStopSent10msAfterAForgedLongHeaderStopsTheRobot) {
  NoisyRobot r(1e-3);
  RobotClient c(*r.sent);
  ASSERT_TRUE(c.connect());
  ASSERT_TRUE(c.enableMotors(true));
  ASSERT_TRUE(c.setVelocity(0.1, 0));
  spinFor(c, 1.0);
  ASSERT_GT(r.harness->with([](sim::Simulation& s) { return s.robot().v(); }), 0.05);
  // Noise forges a header whose length promises 200 more bytes...
  const uint8_t forged[] = {arcos::kHeader0, arcos::kHeader1, 200, 0x0B};
  ASSERT_TRUE(r.link->write(forged, sizeof forged));
  std::this_thread::sleep_for(std::chrono::milliseconds(10));
  // ...and the operator presses E-STOP 10 ms later.
  const double t0 = steadySeconds();
  ASSERT_TRUE(c.estop());
  double stopped = -1;
  while (steadySeconds() - t0 < 30.0) {  // a guard against a robot that never stops
    c.spinOnce(1);
    const bool halted = r.harness->with([](sim::Simulation& s) {
      return std::abs(s.robot().v()) < 1e-6 && std::abs(s.robot().w()) < 1e-6;
    });
    if (halted) {
      stopped = steadySeconds() - t0;
      break;
    }
  }
  ASSERT_GE(stopped, 0) << "the robot never stopped";
  const auto& dec = r.harness->sim.arcos()->decoder();
  EXPECT_GE(dec.dropped_partials, 1u) << "the forged packet was dropped as a stale partial";
  std::printf("E-STOP after a forged header: robot stopped %.1f ms after the key\n",
              stopped * 1000);
}

TEST(NoisyLink, TeleopKeepsControlForAMinuteAtOneBitErrorPerThousandBytes) {
  NoisyRobot r(1e-3);
  RobotClient c(*r.sent);
  ASSERT_TRUE(c.connect());
  ASSERT_TRUE(c.enableMotors(true));
  int lost = 0, refused = 0;
  const double t0 = steadySeconds();
  double last_hold = 0;
  LinkState was = c.linkState();
  int k = 0;
  while (steadySeconds() - t0 < 60.0) {
    c.spinOnce(5);
    const double t = steadySeconds();
    if (t - last_hold >= 0.1) {  // the console's teleop period: turn on the spot, both ways
      if (!c.setVelocity(0, ((k++ / 50) % 2 ? 0.3 : -0.3))) ++refused;
      last_hold = t;
    }
    const LinkState ls = c.linkState();
    if (ls == LinkState::kLost && was != LinkState::kLost) ++lost;
    was = ls;
  }
  EXPECT_TRUE(c.stop());
  spinFor(c, 0.5);
  EXPECT_EQ(lost, 0) << "false LINK LOST under noise";
  EXPECT_EQ(refused, 0);
  const LinkFaultCounts f = r.wire->counts();
  EXPECT_GT(f.tx_flipped, 10u) << "noise reached the client";
  // The client sends ~10 kB a minute, so ~10 flips are expected towards the robot and the count
  // varies with timing (one generator serves both directions): at least a few show noise got there.
  EXPECT_GE(f.rx_flipped, 3u) << "noise reached the robot";
  // Every damaged packet is counted, on both sides...
  const arcos::LinkStats cs = c.stats();
  const auto& sd = r.harness->sim.arcos()->decoder();
  EXPECT_GT(cs.bad_checksum + cs.bad_length + cs.dropped_partials, 0u);
  EXPECT_GT(sd.bad_checksum + sd.bad_length + sd.dropped_partials, 0u);
  // ...and the robot obeyed nothing the client did not send.
  const auto sent = r.sent->packets(), obeyed = r.obeyed->packets();
  for (const auto& p : obeyed)
    EXPECT_TRUE(sent.count(p)) << "obeyed a packet nobody sent, id " << int(p[0]);
  // No damaged SIP was taken for odometry: the client's pose is the robot's own.
  const sim::Pose2 odo = r.harness->with([](sim::Simulation& s) { return s.robot().odometry(); });
  const arcos::RobotState s = c.state();
  EXPECT_NEAR(s.x_m, odo.x, 0.002);
  EXPECT_NEAR(s.y_m, odo.y, 0.002);
  EXPECT_NEAR(std::remainder(s.theta_rad - odo.th, 2 * M_PI), 0, 0.003);
  std::printf(
      "60 s at 1e-3/byte: %llu + %llu bits flipped (to client + to robot); client dropped "
      "%llu bad checksums, %llu bad lengths, %llu stale partials; robot dropped %llu, %llu, %llu; "
      "%zu distinct packets obeyed, all sent\n",
      (unsigned long long)f.tx_flipped, (unsigned long long)f.rx_flipped,
      (unsigned long long)cs.bad_checksum, (unsigned long long)cs.bad_length,
      (unsigned long long)cs.dropped_partials, (unsigned long long)sd.bad_checksum,
      (unsigned long long)sd.bad_length, (unsigned long long)sd.dropped_partials, obeyed.size());
}

TEST(NoisyLink, TheLaserKeepsScanningForAMinuteAtOneBitErrorPerThousandBytes) {
  Status st;
  auto pair = PtyPair::create(st);
  ASSERT_TRUE(pair) << st.text();
  // The reference: a clean scan of the same standing robot.
  std::vector<float> ref;
  FaultyLink wire(pair->master(), 777);
  testkit::SimHarness h(nullptr, &wire);
  std::unique_ptr<ByteStream> link;
  ASSERT_TRUE(openTransport(pair->slavePath(), {}, link));
  scip::ScipClient c(*link);
  ASSERT_TRUE(c.connect());
  ASSERT_TRUE(c.laserOn());
  scip::LaserScan scan;
  ASSERT_TRUE(c.singleScan(scan));
  ref = scan.ranges_m;
  ASSERT_TRUE(c.startContinuous());
  LinkFaults f;
  f.bit_error_rate = 1e-3;
  wire.setFaults(f);
  const double t0 = steadySeconds();
  double last = t0, worst_gap = 0;
  int good = 0, outliers = 0;
  size_t readings = 0, lost = 0;
  while (steadySeconds() - t0 < 60.0) {
    const Status s = c.nextScan(scan, 200);
    if (!s) continue;
    const double t = steadySeconds();
    worst_gap = std::max(worst_gap, t - last);
    last = t;
    ++good;
    ASSERT_EQ(scan.ranges_m.size(), ref.size());
    for (size_t i = 0; i < ref.size(); ++i) {
      if (!std::isfinite(ref[i])) continue;
      ++readings;
      if (!std::isfinite(scan.ranges_m[i]))
        ++lost;  // on a damaged line: not used
      else if (std::abs(scan.ranges_m[i] - ref[i]) > 0.1)
        ++outliers;
    }
  }
  const LinkFaultCounts n = wire.counts();
  EXPECT_GT(n.tx_flipped, 100u);
  EXPECT_GT(good, 450) << "of ~600 scans in 60 s";
  EXPECT_LT(worst_gap, 2.0) << "the console declares the laser lost after 2 s without a scan";
  EXPECT_GT(c.badLines(), 0u) << "damaged scans are counted";
  // SCIP's 6-bit line sum cannot see two flips in one line that cancel (about 1 in 64 of the
  // lines hit twice): at this rate a few readings a minute in ~400,000. A damaged line placed in
  // the wrong slot would shift whole lines of readings and show as hundreds here.
  EXPECT_LE(outliers, static_cast<int>(readings / 20000)) << "damaged readings taken for ranges";
  EXPECT_LT(lost, readings / 10) << "a damaged line costs its own readings, not the scan";
  std::printf(
      "laser, 60 s at 1e-3/byte: %llu bits flipped, %d scans, %llu bad lines, %.2f %% of readings "
      "lost to damaged lines, %d damaged readings passed the line sums (of %zu), worst gap %.0f "
      "ms\n",
      (unsigned long long)n.tx_flipped, good, (unsigned long long)c.badLines(),
      100.0 * lost / std::max<size_t>(1, readings), outliers, readings, worst_gap * 1000);
}

// A line that always loses the client's first OPEN (noise on that one packet, as a fixed fault
// seed once made it): the client sends OPEN again until SIPs come, as ARIA's clients do, and
// connects.
class LoseFirstOpen : public ByteStream {
 public:
  explicit LoseFirstOpen(ByteStream& inner) : inner_(inner) {}
  using ByteStream::write;
  Status write(const uint8_t* d, size_t n) override {
    const std::vector<uint8_t> open = arcos::command(arcos::kOpen);
    if (n == open.size() && std::equal(open.begin(), open.end(), d)) {
      if (opens_++ == 0) return Status::ok();  // lost on the line
    }
    return inner_.write(d, n);
  }
  int read(uint8_t* buf, size_t max, int timeout_ms) override {
    return inner_.read(buf, max, timeout_ms);
  }
  bool isOpen() const override { return inner_.isOpen(); }
  void close() override { inner_.close(); }
  std::string describe() const override { return inner_.describe(); }
  Status setBaud(int b) override { return inner_.setBaud(b); }
  int opens() const { return opens_; }

 private:
  ByteStream& inner_;
  std::atomic<int> opens_{0};
};

TEST(NoisyLink, AClientWhoseFirstOpenIsLostSendsItAgainAndConnects) {
  NoisyRobot r(0);
  LoseFirstOpen lossy(*r.sent);
  RobotClient c(lossy);
  const Status st = c.connect();
  ASSERT_TRUE(st) << st.text();
  EXPECT_EQ(c.linkState(), LinkState::kConnected);
  EXPECT_GE(lossy.opens(), 2) << "OPEN went out again after the first was lost";
  spinFor(c, 0.3);
  EXPECT_GT(c.stats().packets, 0u) << "SIPs stream after the second OPEN";
  EXPECT_GE(c.stats().last_sip_age_s, 0) << "a SIP came";
}

}  // namespace
}  // namespace waymark::dev
