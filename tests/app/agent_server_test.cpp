// The agent's server and the console's client over wss://: the certificates are made by the
// openssl tool (not by our code), and the console trusts a server only as told (a CA file or a
// pinned fingerprint, which the openssl tool computes too). And the token at rest.
#include <sys/stat.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <set>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "agent/foxglove_server.h"
#include "console/foxglove_client.h"
#include "console/token_file.h"

using namespace waymark;
namespace fs = std::filesystem;

namespace {

std::string run(const std::string& cmd) {
  std::string out;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return out;
  char buf[512];
  while (fgets(buf, sizeof buf, p)) out += buf;
  pclose(p);
  return out;
}

/// A CA, a certificate for 127.0.0.1 signed by it, and another CA, made by `openssl`.
struct Certs {
  fs::path dir;
  Certs() {
    dir = fs::temp_directory_path() / ("waymark-tls-" + std::to_string(::getpid()));
    fs::create_directories(dir);
    const std::string d = dir.string();
    for (const char* ca : {"ca", "other"})
      run("openssl req -x509 -newkey rsa:2048 -nodes -days 2 -subj '/CN=test " + std::string(ca) +
          "' -keyout " + d + "/" + ca + ".key -out " + d + "/" + ca + ".pem 2>/dev/null");
    run("openssl req -newkey rsa:2048 -nodes -subj /CN=127.0.0.1 -keyout " + d + "/srv.key -out " +
        d + "/srv.csr 2>/dev/null");
    std::ofstream(dir / "ext.cnf") << "subjectAltName=IP:127.0.0.1\n";
    run("openssl x509 -req -in " + d + "/srv.csr -CA " + d + "/ca.pem -CAkey " + d +
        "/ca.key -CAcreateserial -days 2 -extfile " + d + "/ext.cnf -out " + d +
        "/srv.pem 2>/dev/null");
  }
  ~Certs() { fs::remove_all(dir); }
  std::string at(const char* f) const { return (dir / f).string(); }
  /// The server certificate's SHA-256 as openssl prints it ("AB:CD:…").
  std::string fingerprint() const {
    const std::string out = run("openssl x509 -noout -fingerprint -sha256 -in " + at("srv.pem"));
    return out.substr(out.find('=') + 1, 95);
  }
};

/// What one client connection came to: opened, or closed with a reason.
struct Outcome {
  std::mutex mu;
  bool opened = false, closed = false;
  std::string why;
  bool wait() {  // an event, with a guard for a hung machine only
    for (int i = 0; i < 3000; ++i) {
      {
        std::lock_guard<std::mutex> lk(mu);
        if (opened || closed) return opened;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return false;
  }
};

bool attach(const std::string& url, const console::TlsTrust& trust, std::string* why = nullptr) {
  Outcome o;
  console::FoxgloveClient client;
  console::FoxgloveClient::Handlers h;
  h.opened = [&] {
    std::lock_guard<std::mutex> lk(o.mu);
    o.opened = true;
  };
  h.closed = [&](const std::string& w) {
    std::lock_guard<std::mutex> lk(o.mu);
    o.closed = true;
    o.why = w;
  };
  if (Status st = client.start(url, "", h, 30.0, trust); !st) {
    if (why) *why = st.text();
    return false;
  }
  const bool ok = o.wait();
  client.stop();
  if (why) *why = o.why;
  return ok;
}

class TlsAgent : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(fs::exists(certs_.at("srv.pem"))) << "the openssl tool made no certificate";
    agent::FoxgloveServer::Options o;
    o.port = 0;
    o.tls_cert = certs_.at("srv.pem");
    o.tls_key = certs_.at("srv.key");
    ASSERT_TRUE(server_.start(o, {}));
    url_ = "wss://127.0.0.1:" + std::to_string(server_.port());
  }
  Certs certs_;
  agent::FoxgloveServer server_;
  std::string url_;
};

}  // namespace

TEST_F(TlsAgent, AConsoleTrustingTheAgentsCaAttaches) {
  EXPECT_TRUE(attach(url_, {certs_.at("ca.pem"), ""}));
}

TEST_F(TlsAgent, AConsoleTrustingAnotherCaIsRefused) {
  std::string why;
  EXPECT_FALSE(attach(url_, {certs_.at("other.pem"), ""}, &why));
  EXPECT_NE(why.find("TLS"), std::string::npos) << why;
}

TEST_F(TlsAgent, APinnedFingerprintAttachesAndAWrongOneIsRefused) {
  const std::string fp = certs_.fingerprint();
  ASSERT_EQ(fp.size(), 95u) << fp;
  EXPECT_TRUE(attach(url_, {"", fp}));
  std::string wrong = fp;
  wrong[0] = wrong[0] == 'A' ? 'B' : 'A';
  EXPECT_FALSE(attach(url_, {"", wrong}));
  std::string why;
  EXPECT_FALSE(attach(url_, {"", "12:34"}, &why));
  EXPECT_NE(why.find("64 hex digits"), std::string::npos) << why;
}

TEST_F(TlsAgent, PlainWebSocketToATlsAgentFails) {
  EXPECT_FALSE(attach("ws://127.0.0.1:" + std::to_string(server_.port()), {}));
}

TEST(TlsAgentStart, ACertificateThatCannotBeLoadedIsRefused) {
  agent::FoxgloveServer s;
  agent::FoxgloveServer::Options o;
  o.port = 0;
  o.tls_cert = "/nonexistent/cert.pem";
  o.tls_key = "/nonexistent/key.pem";
  const Status st = s.start(o, {});
  EXPECT_FALSE(st);
  EXPECT_NE(st.text().find("--tls-cert"), std::string::npos) << st.text();
  o.tls_key.clear();
  EXPECT_FALSE(s.start(o, {}));
}

TEST(AgentToken, AFileOthersCanReadIsRefusedAndAMadeOneIsPrivate) {
  const fs::path dir = fs::temp_directory_path() / ("waymark-token-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string open = (dir / "open").string();
  std::ofstream(open) << "s3cret\n";
  ::chmod(open.c_str(), 0644);
  std::string token, why;
  EXPECT_FALSE(console::readTokenFile(open, token, why));
  EXPECT_NE(why.find("chmod 600"), std::string::npos) << why;
  ::chmod(open.c_str(), 0600);
  EXPECT_TRUE(console::readTokenFile(open, token, why)) << why;
  EXPECT_EQ(token, "s3cret");

  const std::string made = (dir / "state" / "token").string();
  std::string first, again;
  ASSERT_TRUE(console::makeTokenFile(made, first, why)) << why;
  EXPECT_EQ(first.size(), 32u);
  struct stat st {};
  ASSERT_EQ(::stat(made.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  ASSERT_TRUE(console::makeTokenFile(made, again, why)) << why;
  EXPECT_EQ(again, first) << "a kept token is read back, not made anew";
  fs::remove_all(dir);
}

// A server on loopback can answer a service call before the caller's callService returns. The
// caller learns the call's id before the request leaves, so every answer finds its call (the
// console's E-STOP latch cleared only when the answer to /motors/enable found it).
TEST(AgentServices, EveryAnswerFindsItsCallEvenWhenItComesAtOnce) {
  agent::FoxgloveServer server;
  agent::FoxgloveServer::Options o;
  o.port = 0;
  agent::FoxgloveServer::Handlers sh;
  sh.services = {{"/now", "std_srvs/srv/Trigger", "", ""}};
  sh.call = [](uint64_t, bool, const std::string&, const std::vector<uint8_t>&) {
    return std::vector<uint8_t>{0, 1, 0, 0};
  };
  ASSERT_TRUE(server.start(o, sh));

  std::mutex mu;
  std::set<uint32_t> pending;
  int answered = 0, unknown = 0;
  std::condition_variable cv;
  console::FoxgloveClient client;
  console::FoxgloveClient::Handlers h;
  h.service_response = [&](uint32_t call, const std::vector<uint8_t>&) {
    std::lock_guard<std::mutex> lk(mu);
    if (pending.erase(call))
      ++answered;
    else
      ++unknown;
    cv.notify_all();
  };
  ASSERT_TRUE(client.start("ws://127.0.0.1:" + std::to_string(server.port()), "", h, 30.0));
  for (int i = 0; i < 3000 && !client.serviceId("/now"); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_NE(client.serviceId("/now"), 0u) << "the service was never advertised";

  constexpr int kCalls = 300;
  for (int i = 0; i < kCalls; ++i)
    ASSERT_NE(client.callService("/now", {0, 1, 0, 0},
                                 [&](uint32_t call) {
                                   std::lock_guard<std::mutex> lk(mu);
                                   pending.insert(call);
                                 }),
              0u);
  std::unique_lock<std::mutex> lk(mu);
  cv.wait_for(lk, std::chrono::seconds(60),
              [&] { return answered + unknown == kCalls; });  // a hung machine's guard
  EXPECT_EQ(answered, kCalls);
  EXPECT_EQ(unknown, 0) << "answers came for calls their caller did not know yet";
  lk.unlock();
  client.stop();
  server.stop();
}
