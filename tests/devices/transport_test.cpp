// Transports: loopback, pseudo-terminals (chosen automatically from the path), TCP, and clear
// errors for ports that are not there.
#include <gtest/gtest.h>

#include <unistd.h>

#include <thread>

#include "transport/byte_stream.h"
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

}  // namespace
}  // namespace waymark::dev
