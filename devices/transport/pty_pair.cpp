#include "transport/pty_pair.h"

#include "common/parse.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>

#include "transport/fd_stream.h"

namespace waymark::dev {

std::unique_ptr<PtyPair> PtyPair::create(Status& status, const std::string& link) {
  const int m = posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (m < 0 || grantpt(m) != 0 || unlockpt(m) != 0) {
    status = {StatusCode::kIoError, std::string("cannot create a pty: ") + std::strerror(errno)};
    if (m >= 0) ::close(m);
    return nullptr;
  }
  char name[128];
  if (ptsname_r(m, name, sizeof name) != 0) {
    status = {StatusCode::kIoError, "ptsname failed"};
    ::close(m);
    return nullptr;
  }
  std::unique_ptr<PtyPair> p(new PtyPair);
  p->slave_path_ = name;
  // Raw mode on the slave so the line discipline passes every byte untouched.
  p->slave_keepalive_fd_ = ::open(name, O_RDWR | O_NOCTTY | O_CLOEXEC);
  // A pty not in raw mode would change bytes (CR/LF, flow control): refused, not used.
  Status raw = Status::ok();
  if (p->slave_keepalive_fd_ >= 0) raw = makeRaw(p->slave_keepalive_fd_, 9600);
  if (raw) raw = makeRaw(m, 9600);
  if (!raw) {
    status = {raw.code(), "raw mode on the pty: " + raw.message(), name};
    ::close(m);
    return nullptr;
  }
  p->master_ = std::make_unique<FdStream>(m, std::string("pty master of ") + name, false);
  if (!link.empty()) {
    struct stat st {};
    if (lstat(link.c_str(), &st) == 0) {
      if (!S_ISLNK(st.st_mode)) {
        status = {StatusCode::kInvalidArgument, "exists and is not a symlink; not replacing it",
                  link};
        return nullptr;
      }
      ::unlink(link.c_str());
    }
    if (::symlink(name, link.c_str()) != 0) {
      status = {StatusCode::kIoError, std::string("cannot create link: ") + std::strerror(errno),
                link};
      return nullptr;
    }
    p->link_ = link;
  }
  status = Status::ok();
  return p;
}

PtyPair::~PtyPair() {
  if (!link_.empty()) ::unlink(link_.c_str());
  if (slave_keepalive_fd_ >= 0) ::close(slave_keepalive_fd_);
}

std::unique_ptr<TcpServer> TcpServer::listen(int port, Status& status, bool loopback_only) {
  in_addr addr{};
  addr.s_addr = htonl(loopback_only ? INADDR_LOOPBACK : INADDR_ANY);
  return listenOn(addr, port, status);
}

std::unique_ptr<TcpServer> TcpServer::listenOn(const in_addr& addr, int port, Status& status) {
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) {
    status = {StatusCode::kIoError, std::strerror(errno), "socket"};
    return nullptr;
  }
  const int one = 1;
  setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(port));
  a.sin_addr = addr;
  if (::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 || ::listen(fd, 1) != 0) {
    char host[INET_ADDRSTRLEN] = "?";
    inet_ntop(AF_INET, &addr, host, sizeof host);
    status = {StatusCode::kIoError, std::string("cannot listen: ") + std::strerror(errno),
              std::string(host) + ":" + std::to_string(port)};
    ::close(fd);
    return nullptr;
  }
  socklen_t len = sizeof a;
  getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  std::unique_ptr<TcpServer> s(new TcpServer);
  s->fd_ = fd;
  s->port_ = ntohs(a.sin_port);
  status = Status::ok();
  return s;
}

Status parseHostPort(const std::string& text, std::string& host, int& port) {
  std::string h;
  uint16_t p = 0;
  if (!waymark::parseHostPort(text, h, p))
    return {StatusCode::kInvalidArgument,
            "expected [HOST:]PORT with a port 0 to 65535, got '" + text + "'"};
  host = h;
  port = p;
  return Status::ok();
}

std::unique_ptr<TcpServer> TcpServer::listen(const std::string& host, int port, Status& status) {
  if (host.empty()) return listen(port, status, true);
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* res = nullptr;
  if (getaddrinfo(host.c_str(), nullptr, &hints, &res) != 0 || !res) {
    status = {StatusCode::kNotFound, "cannot resolve host to an IPv4 address", host};
    return nullptr;
  }
  const in_addr addr = reinterpret_cast<sockaddr_in*>(res->ai_addr)->sin_addr;
  freeaddrinfo(res);
  return listenOn(addr, port, status);
}

TcpServer::~TcpServer() {
  if (fd_ >= 0) ::close(fd_);
}

std::unique_ptr<ByteStream> TcpServer::accept(int timeout_ms) {
  pollfd p{fd_, POLLIN, 0};
  if (::poll(&p, 1, timeout_ms) <= 0) return nullptr;
  const int c = ::accept4(fd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
  if (c < 0) return nullptr;
  const int one = 1;
  setsockopt(c, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  return std::make_unique<FdStream>(c, "tcp client on port " + std::to_string(port_), true);
}

}  // namespace waymark::dev
