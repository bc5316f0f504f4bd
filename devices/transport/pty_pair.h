// A pseudo-terminal pair for the simulator: the master side is the simulated device, the slave
// path is what clients open (optionally through a symlink).
#pragma once

#include <memory>
#include <string>

#include <netinet/in.h>

#include "transport/byte_stream.h"

namespace waymark::dev {

class PtyPair {
 public:
  /// Creates the pair; `link` (optional) becomes a symlink to the slave, replaced if it is one.
  static std::unique_ptr<PtyPair> create(Status& status, const std::string& link = {});
  ~PtyPair();
  const std::string& slavePath() const { return slave_path_; }
  const std::string& linkPath() const { return link_; }
  /// The master side as a stream (owned by the pair).
  ByteStream& master() { return *master_; }

 private:
  PtyPair() = default;
  std::unique_ptr<ByteStream> master_;
  std::string slave_path_, link_;
  int slave_keepalive_fd_ = -1;  // keeps the slave open so the master sees no hang-up
};

/// A listening TCP socket on 127.0.0.1 (or all interfaces) that accepts one client at a time.
/// Reads "[HOST:]PORT" (PORT 0–65535, all digits; HOST anything before the last ':'; "" when
/// absent). kInvalidArgument naming the text for anything else: "127.0.0.1:" , "x", "99999".
Status parseHostPort(const std::string& text, std::string& host, int& port);

class TcpServer {
 public:
  static std::unique_ptr<TcpServer> listen(int port, Status& status, bool loopback_only = true);
  /// Listens on `host` (an IPv4 address, or a name that resolves to one; "" = 127.0.0.1).
  static std::unique_ptr<TcpServer> listen(const std::string& host, int port, Status& status);
  ~TcpServer();
  int port() const { return port_; }
  /// Waits up to timeout_ms for a client; nullptr on timeout.
  std::unique_ptr<ByteStream> accept(int timeout_ms);

 private:
  static std::unique_ptr<TcpServer> listenOn(const struct in_addr& addr, int port, Status& status);
  int fd_ = -1;
  int port_ = 0;
};

}  // namespace waymark::dev
