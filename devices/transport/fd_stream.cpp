#include "transport/fd_stream.h"

#include <fcntl.h>
#include <poll.h>
#include <sys/socket.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace waymark::dev {
namespace {

speed_t speedFor(int baud) {
  switch (baud) {
    case 9600:
      return B9600;
    case 19200:
      return B19200;
    case 38400:
      return B38400;
    case 57600:
      return B57600;
    case 115200:
      return B115200;
    case 230400:
      return B230400;
    default:
      return B0;
  }
}

}  // namespace

Status makeRaw(int fd, int baud) {
  termios t{};
  if (tcgetattr(fd, &t) != 0) return {StatusCode::kIoError, std::strerror(errno), "tcgetattr"};
  cfmakeraw(&t);
  t.c_cflag |= CLOCAL | CREAD;
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 0;
  const speed_t sp = speedFor(baud);
  if (sp != B0) {
    cfsetispeed(&t, sp);
    cfsetospeed(&t, sp);
  }
  if (tcsetattr(fd, TCSANOW, &t) != 0)
    return {StatusCode::kIoError, std::strerror(errno), "tcsetattr"};
  return Status::ok();
}

FdStream::FdStream(int fd, std::string description, bool is_socket)
    : fd_(fd), description_(std::move(description)), is_socket_(is_socket) {}

FdStream::~FdStream() {
  close();
}

void FdStream::close() {
  const int fd = fd_.exchange(-1);
  if (fd >= 0) ::close(fd);
}

Status FdStream::write(const uint8_t* data, size_t n) {
  size_t done = 0;
  while (done < n) {
    const int fd = fd_.load();
    if (fd < 0) return last_error_ = {StatusCode::kIoError, "link closed", description_};
    const ssize_t w = is_socket_ ? ::send(fd, data + done, n - done, MSG_NOSIGNAL)
                                 : ::write(fd, data + done, n - done);
    if (w > 0) {
      done += static_cast<size_t>(w);
      continue;
    }
    if (w < 0 && (errno == EINTR)) continue;
    if (w < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
      pollfd p{fd, POLLOUT, 0};
      if (::poll(&p, 1, 1000) <= 0) {
        last_error_ = {StatusCode::kIoError, "write timed out", description_};
        return last_error_;
      }
      continue;
    }
    last_error_ = {StatusCode::kIoError,
                   std::string("write failed: ") + (w < 0 ? std::strerror(errno) : "closed"),
                   description_};
    close();
    return last_error_;
  }
  return Status::ok();
}

int FdStream::read(uint8_t* buf, size_t max, int timeout_ms) {
  const int fd = fd_.load();
  if (fd < 0) return -1;
  pollfd p{fd, POLLIN, 0};
  const int r = ::poll(&p, 1, timeout_ms);
  if (r < 0) return errno == EINTR ? 0 : -1;
  if (r == 0) return 0;
  if (p.revents & (POLLIN)) {
    const ssize_t n = ::read(fd, buf, max);
    if (n > 0) return static_cast<int>(n);
    if (n < 0 && (errno == EAGAIN || errno == EINTR)) return 0;
    // n == 0: peer closed (socket) or pty master gone; EIO: pty other side closed.
    last_error_ = {
        StatusCode::kIoError,
        n == 0 ? "peer closed the link" : std::string("read failed: ") + std::strerror(errno),
        description_};
    close();
    return -1;
  }
  if (p.revents & (POLLHUP | POLLERR | POLLNVAL)) {
    last_error_ = {StatusCode::kIoError, "link hung up", description_};
    close();
    return -1;
  }
  return 0;
}

Status FdStream::setBaud(int baud) {
  if (is_socket_) return {StatusCode::kUnsupported, "a socket has no baud rate"};
  const int fd = fd_.load();
  if (fd < 0) return {StatusCode::kIoError, "link closed", description_};
  return makeRaw(fd, baud);
}

}  // namespace waymark::dev
