// Transports: loopback, pseudo-terminals (chosen automatically from the path), TCP, and clear
// errors for ports that are not there.
#include <gtest/gtest.h>

#include <atomic>

#include <unistd.h>

#include <chrono>
#include <thread>

#include "transport/byte_stream.h"
#include "transport/faulty_link.h"
#include "transport/loopback.h"
#include "transport/pty_pair.h"

namespace waymark::dev {
namespace {

TEST(Transport, LoopbackCarriesBytesBothWaysAndReportsClose) {
  auto [a, b] = makeLoopback();
  ASSERT_TRUE(a->write({1, 2, 3}));
  uint8_t buf[8];
  EXPECT_EQ(b->read(buf, sizeof buf, 100), 3);
  EXPECT_EQ(buf[2], 3);
  EXPECT_EQ(b->read(buf, sizeof buf, 10), 0);  // timeout
  a->close();
  EXPECT_EQ(b->read(buf, sizeof buf, 10), -1);
  EXPECT_FALSE(b->write({4}));
}

TEST(Transport, PtyPairIsDetectedAndCarriesBytes) {
  Status st;
  const std::string link = testing::TempDir() + "/waymark-test-robot";
  auto pair = PtyPair::create(st, link);
  ASSERT_TRUE(pair) << st.text();
  EXPECT_TRUE(isPseudoTerminal(pair->slavePath()));
  EXPECT_TRUE(isPseudoTerminal(link));
  std::unique_ptr<ByteStream> client;
  ASSERT_TRUE(openTransport(link, {}, client));
  EXPECT_NE(client->describe().find("pty"), std::string::npos);
  ASSERT_TRUE(client->write({0xFA, 0xFB, 0x00, 0x0A, 0x0D}));
  uint8_t buf[16];
  int n = 0;
  for (int i = 0; i < 10 && n < 5; ++i) {
    const int r = pair->master().read(buf + n, sizeof buf - n, 50);
    if (r > 0) n += r;
  }
  ASSERT_EQ(n, 5);
  EXPECT_EQ(buf[3], 0x0A);  // raw mode: no LF/CR translation
  EXPECT_EQ(buf[4], 0x0D);
  pair.reset();
  EXPECT_NE(access(link.c_str(), F_OK), 0) << "the link is removed with the pair";
}

TEST(Transport, TcpClientAndServer) {
  Status st;
  auto server = TcpServer::listen(0, st);
  ASSERT_TRUE(server) << st.text();
  std::unique_ptr<ByteStream> accepted;
  std::thread t([&] { accepted = server->accept(2000); });
  std::unique_ptr<ByteStream> c;
  ASSERT_TRUE(openTransport("tcp:127.0.0.1:" + std::to_string(server->port()), {}, c));
  t.join();
  ASSERT_TRUE(accepted);
  ASSERT_TRUE(c->write({9, 8, 7}));
  uint8_t buf[8];
  EXPECT_EQ(accepted->read(buf, sizeof buf, 500), 3);
  accepted->close();
  EXPECT_EQ(c->read(buf, sizeof buf, 500), -1) << "peer close is a closed link";
}

TEST(Transport, MissingPortsAndBadNamesGiveClearErrors) {
  std::unique_ptr<ByteStream> s;
  Status st = openTransport("/dev/ttyWAYMARK_NOPE", {}, s);
  EXPECT_FALSE(st);
  EXPECT_FALSE(st.message().empty());
  st = openTransport("tcp:127.0.0.1", {}, s);
  EXPECT_EQ(st.code(), StatusCode::kInvalidArgument);
  st = openTransport("tcp:127.0.0.1:1", {}, s);  // nothing listens on port 1
  EXPECT_FALSE(st);
  (void)listSerialPorts();  // must not crash on a machine without serial ports
}

TEST(Transport, HostAndPortAreReadInTheUsualFormAndBadOnesRefused) {
  std::string host;
  int port = -1;
  ASSERT_TRUE(parseHostPort("127.0.0.1:18301", host, port));
  EXPECT_EQ(host, "127.0.0.1");
  EXPECT_EQ(port, 18301);
  ASSERT_TRUE(parseHostPort("8101", host, port));
  EXPECT_EQ(host, "");
  EXPECT_EQ(port, 8101);
  for (const char* bad : {"127.0.0.1:", ":8101", "x", "99999", "12a", "", "host:-1"})
    EXPECT_EQ(parseHostPort(bad, host, port).code(), StatusCode::kInvalidArgument) << bad;
  Status st;
  auto server = TcpServer::listen("127.0.0.1", 0, st);
  ASSERT_TRUE(server) << st.text();
  EXPECT_GT(server->port(), 0);
  EXPECT_FALSE(TcpServer::listen("no-such-host.invalid", 0, st));
}

// Reads whatever arrives within `ms`.
// Everything `s` has to give: read while bytes come, and at least for `ms` (a machine that stalls
// in between loses none, since reading goes on while there is something to read).
std::vector<uint8_t> drain(ByteStream& s, int ms) {
  std::vector<uint8_t> got;
  const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(ms);
  uint8_t buf[256];
  while (true) {
    const int n = s.read(buf, sizeof buf, 5);
    if (n > 0)
      got.insert(got.end(), buf, buf + n);
    else if (std::chrono::steady_clock::now() >= end)
      break;
  }
  return got;
}

TEST(FaultyLink, NoiseFlipsOneBitPerDamagedByteInBothDirections) {
  auto [a, b] = makeLoopback();
  FaultyLink f(*a, 3);
  LinkFaults faults;
  faults.bit_error_rate = 1;  // every byte
  f.setFaults(faults);
  const std::vector<uint8_t> data(100, 0x5A);
  ASSERT_TRUE(f.write(data));
  const auto out = drain(*b, 50);
  ASSERT_EQ(out.size(), data.size());
  for (uint8_t x : out) EXPECT_EQ(__builtin_popcount(x ^ 0x5A), 1);
  ASSERT_TRUE(b->write(data));
  const auto in = drain(f, 50);
  ASSERT_EQ(in.size(), data.size());
  for (uint8_t x : in) EXPECT_EQ(__builtin_popcount(x ^ 0x5A), 1);
  EXPECT_EQ(f.counts().tx_flipped, 100u);
  EXPECT_EQ(f.counts().rx_flipped, 100u);
  // At 1e-3 the rate is what was asked (10,000 bytes: 10 ± a few).
  faults.bit_error_rate = 1e-3;
  f.setFaults(faults);
  ASSERT_TRUE(f.write(std::vector<uint8_t>(10000, 0)));
  drain(*b, 50);
  EXPECT_GE(f.counts().tx_flipped - 100, 2u);
  EXPECT_LE(f.counts().tx_flipped - 100, 25u);
}

// waymark-sim --fault-seed: the same seed and the same traffic give the same damage, byte for
// byte and in both directions, so a run that failed on a noisy line can be repeated.
TEST(FaultyLink, ASeededNoisyLinkRepeatsItsErrorsByteForByte) {
  auto run = [](uint64_t seed) {
    auto [a, b] = makeLoopback();
    FaultyLink f(*a, seed);
    LinkFaults faults;
    faults.bit_error_rate = 1e-2;
    faults.drop_rate = 1e-3;
    f.setFaults(faults);
    std::vector<uint8_t> seen;  // what each far end received, both directions in turn
    for (int round = 0; round < 20; ++round) {
      std::vector<uint8_t> out(500), in(300);
      for (size_t i = 0; i < out.size(); ++i) out[i] = static_cast<uint8_t>(i * 7 + round);
      for (size_t i = 0; i < in.size(); ++i) in[i] = static_cast<uint8_t>(i * 13 + round);
      EXPECT_TRUE(f.write(out));
      const auto tx = drain(*b, 20);
      EXPECT_TRUE(b->write(in));
      const auto rx = drain(f, 20);
      seen.insert(seen.end(), tx.begin(), tx.end());
      seen.push_back(0xEE);  // a separator the comparison keeps in place
      seen.insert(seen.end(), rx.begin(), rx.end());
    }
    return std::make_pair(seen, f.counts());
  };
  const auto [first, c1] = run(42);
  const auto [again, c2] = run(42);
  const auto [other, c3] = run(43);
  EXPECT_GT(c1.tx_flipped + c1.rx_flipped, 50u) << "the link must actually damage bytes";
  EXPECT_GT(c1.tx_dropped + c1.rx_dropped, 0u);
  EXPECT_EQ(first, again) << "the same seed must damage the same bytes the same way";
  EXPECT_EQ(c1.tx_flipped, c2.tx_flipped);
  EXPECT_EQ(c1.rx_dropped, c2.rx_dropped);
  EXPECT_NE(first, other) << "another seed, other damage";
}

TEST(FaultyLink, DropsDelaysAndAPulledCable) {
  auto [a, b] = makeLoopback();
  // The link's clock is moved by hand: a delay is a matter of what is due when, not of how fast
  // this machine runs the test.
  std::atomic<double> clock{100.0};
  FaultyLink f(*a, 1, [&] { return clock.load(); });
  LinkFaults faults;
  faults.drop_rate = 1;
  f.setFaults(faults);
  ASSERT_TRUE(f.write({1, 2, 3}));
  EXPECT_TRUE(drain(*b, 30).empty());
  EXPECT_EQ(f.counts().tx_dropped, 3u);
  // Delay: nothing before its time, everything in order after it.
  faults = {};
  faults.delay_ms = 80;
  f.setFaults(faults);
  ASSERT_TRUE(f.write({4, 5, 6}));
  // The owner's polling reads (the simulator reads every tick) let due bytes out.
  uint8_t none[1];
  f.read(none, 0, 0);
  EXPECT_TRUE(drain(*b, 30).empty());
  clock = clock + 0.079;
  f.read(none, 0, 0);
  EXPECT_TRUE(drain(*b, 30).empty()) << "out 1 ms early";
  clock = clock + 0.002;
  f.read(none, 0, 0);
  EXPECT_EQ(drain(*b, 30), (std::vector<uint8_t>{4, 5, 6}));
  ASSERT_TRUE(b->write({7, 8}));
  EXPECT_TRUE(drain(f, 30).empty());
  clock = clock + 0.081;
  EXPECT_EQ(drain(f, 30), (std::vector<uint8_t>{7, 8}));
  // A pulled cable: nothing either way; plugged back, the link works again.
  faults = {};
  faults.cut = true;
  f.setFaults(faults);
  ASSERT_TRUE(f.write({9}));
  ASSERT_TRUE(b->write({10}));
  EXPECT_TRUE(drain(*b, 30).empty());
  EXPECT_TRUE(drain(f, 30).empty());
  f.setFaults({});
  ASSERT_TRUE(f.write({11}));
  EXPECT_EQ(drain(*b, 30), (std::vector<uint8_t>{11}));
}

}  // namespace
}  // namespace waymark::dev
