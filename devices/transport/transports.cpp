// Opening links: pseudo-terminals (termios), TCP, serial ports (libserialport), and the automatic
// choice between them.
#include <fcntl.h>
#include <libserialport.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstdlib>
#include <cstring>

#include "transport/byte_stream.h"
#include "transport/fd_stream.h"

namespace waymark::dev {
namespace {

// libserialport behind ByteStream. Reads use sp_blocking_read with the timeout.
class SerialStream : public ByteStream {
 public:
  SerialStream(sp_port* port, std::string path, int baud)
      : port_(port),
        path_(std::move(path)),
        desc_(path_ + " @ " + std::to_string(baud)),
        baud_(baud) {}
  ~SerialStream() override { close(); }
  using ByteStream::write;
  Status write(const uint8_t* d, size_t n) override {
    if (!port_) return last_error_ = {StatusCode::kIoError, "link closed", desc_};
    const sp_return r = sp_blocking_write(port_, d, n, 1000);
    if (r < 0 || static_cast<size_t>(r) != n) {
      last_error_ = {StatusCode::kIoError, "serial write failed", desc_};
      close();
      return last_error_;
    }
    return Status::ok();
  }
  int read(uint8_t* buf, size_t max, int timeout_ms) override {
    if (!port_) return -1;
    // Wait for the first byte, then take what else is there without waiting.
    sp_return r = sp_blocking_read(port_, buf, 1, static_cast<unsigned>(std::max(1, timeout_ms)));
    if (r < 0) {
      last_error_ = {StatusCode::kIoError, "serial read failed (cable pulled?)", desc_};
      close();
      return -1;
    }
    if (r == 0) return 0;
    if (max > 1) {
      const sp_return more = sp_nonblocking_read(port_, buf + 1, max - 1);
      if (more > 0) r = static_cast<sp_return>(r + more);
    }
    return r;
  }
  bool isOpen() const override { return port_ != nullptr; }
  void close() override {
    if (!port_) return;
    sp_close(port_);
    sp_free_port(port_);
    port_ = nullptr;
  }
  std::string describe() const override { return desc_; }
  Status setBaud(int baud) override {
    if (!port_ || baud <= 0 || sp_set_baudrate(port_, baud) != SP_OK)
      return {StatusCode::kIoError, "cannot set baud rate", desc_};
    baud_ = baud;
    desc_ = path_ + " @ " + std::to_string(baud);
    return Status::ok();
  }
  double secondsPerByte() const override { return 10.0 / baud_; }  // 8N1: start, 8 data, stop

 private:
  sp_port* port_;
  std::string path_, desc_;
  int baud_;
};

}  // namespace

bool isPseudoTerminal(const std::string& path) {
  char real[PATH_MAX];
  if (!realpath(path.c_str(), real)) return path.rfind("/dev/pts/", 0) == 0;
  const std::string r = real;
  return r.rfind("/dev/pts/", 0) == 0 || r == "/dev/ptmx";
}

std::vector<PortInfo> listSerialPorts() {
  std::vector<PortInfo> out;
  sp_port** list = nullptr;
  if (sp_list_ports(&list) != SP_OK) return out;
  for (int i = 0; list[i]; ++i) {
    const char* d = sp_get_port_description(list[i]);
    out.push_back({sp_get_port_name(list[i]), d ? d : ""});
  }
  sp_free_port_list(list);
  return out;
}

std::unique_ptr<ByteStream> openSerialPort(const std::string& path, const SerialSettings& s,
                                           Status& status) {
  sp_port* port = nullptr;
  if (sp_get_port_by_name(path.c_str(), &port) != SP_OK) {
    status = {StatusCode::kNotFound, "no such serial port", path};
    return nullptr;
  }
  if (sp_open(port, SP_MODE_READ_WRITE) != SP_OK) {
    char* msg = sp_last_error_message();
    status = {StatusCode::kIoError, std::string("cannot open: ") + (msg ? msg : "?"), path};
    if (msg) sp_free_error_message(msg);
    sp_free_port(port);
    return nullptr;
  }
  sp_set_baudrate(port, s.baud);
  sp_set_bits(port, 8);
  sp_set_parity(port, SP_PARITY_NONE);
  sp_set_stopbits(port, 1);
  sp_set_flowcontrol(port, s.rts_cts ? SP_FLOWCONTROL_RTSCTS : SP_FLOWCONTROL_NONE);
  status = Status::ok();
  return std::make_unique<SerialStream>(port, path, s.baud);
}

std::unique_ptr<ByteStream> openPtyDevice(const std::string& path, int baud, Status& status) {
  const int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    status = {StatusCode::kIoError, std::string("cannot open: ") + std::strerror(errno), path};
    return nullptr;
  }
  status = makeRaw(fd, baud);
  if (!status) {
    ::close(fd);
    return nullptr;
  }
  return std::make_unique<FdStream>(fd, path + " (pty)", false);
}

std::unique_ptr<ByteStream> connectTcp(const std::string& host, int port, Status& status,
                                       int timeout_ms) {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* res = nullptr;
  if (getaddrinfo(host.c_str(), std::to_string(port).c_str(), &hints, &res) != 0 || !res) {
    status = {StatusCode::kNotFound, "cannot resolve host", host};
    return nullptr;
  }
  int fd = -1;
  for (addrinfo* a = res; a; a = a->ai_next) {
    fd = ::socket(a->ai_family, a->ai_socktype | SOCK_NONBLOCK | SOCK_CLOEXEC, a->ai_protocol);
    if (fd < 0) continue;
    if (::connect(fd, a->ai_addr, a->ai_addrlen) == 0) break;
    if (errno == EINPROGRESS) {
      pollfd p{fd, POLLOUT, 0};
      int err = 0;
      socklen_t len = sizeof err;
      if (::poll(&p, 1, timeout_ms) == 1 && getsockopt(fd, SOL_SOCKET, SO_ERROR, &err, &len) == 0 &&
          err == 0)
        break;
    }
    ::close(fd);
    fd = -1;
  }
  freeaddrinfo(res);
  const std::string desc = "tcp " + host + ":" + std::to_string(port);
  if (fd < 0) {
    status = {StatusCode::kIoError, "connection refused or timed out", desc};
    return nullptr;
  }
  const int one = 1;
  setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  status = Status::ok();
  return std::make_unique<FdStream>(fd, desc, true);
}

Status openTransport(const std::string& name, const SerialSettings& settings,
                     std::unique_ptr<ByteStream>& out) {
  Status st;
  if (name.rfind("tcp:", 0) == 0) {
    const std::string rest = name.substr(4);
    const size_t colon = rest.rfind(':');
    if (colon == std::string::npos)
      return {StatusCode::kInvalidArgument, "use tcp:HOST:PORT", name};
    const int port = std::atoi(rest.c_str() + colon + 1);
    if (port <= 0 || port > 65535) return {StatusCode::kInvalidArgument, "bad TCP port", name};
    out = connectTcp(rest.substr(0, colon), port, st);
  } else if (isPseudoTerminal(name)) {
    out = openPtyDevice(name, settings.baud, st);
  } else {
    out = openSerialPort(name, settings, st);
  }
  return st;
}

}  // namespace waymark::dev
