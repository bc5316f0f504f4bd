// A ByteStream over a POSIX file descriptor (pty, socket), with poll() timeouts.
#pragma once

#include <atomic>
#include <string>

#include "transport/byte_stream.h"

namespace waymark::dev {

class FdStream : public ByteStream {
 public:
  /// Takes ownership of fd.
  FdStream(int fd, std::string description, bool is_socket);
  ~FdStream() override;
  using ByteStream::write;
  Status write(const uint8_t* data, size_t n) override;
  int read(uint8_t* buf, size_t max, int timeout_ms) override;
  bool isOpen() const override { return fd_.load() >= 0; }
  void close() override;
  std::string describe() const override { return description_; }
  Status setBaud(int baud) override;
  int fd() const { return fd_.load(); }

 private:
  std::atomic<int> fd_;
  std::string description_;
  bool is_socket_;
};

/// Puts a terminal fd into raw 8N1 mode at `baud` (ignored by ptys, kept for real ttys).
Status makeRaw(int fd, int baud);

}  // namespace waymark::dev
