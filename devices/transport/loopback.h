// In-memory byte pipes for tests: two connected ends, thread-safe, with scripted faults
// (close one end; stall; inject bytes), like a mock serial port.
#pragma once

#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <utility>

#include "transport/byte_stream.h"

namespace waymark::dev {

struct LoopbackChannel;

class LoopbackEnd : public ByteStream {
 public:
  LoopbackEnd(std::shared_ptr<LoopbackChannel> ch, int side) : ch_(std::move(ch)), side_(side) {}
  ~LoopbackEnd() override { close(); }
  using ByteStream::write;
  Status write(const uint8_t* data, size_t n) override;
  int read(uint8_t* buf, size_t max, int timeout_ms) override;
  bool isOpen() const override;
  void close() override;
  std::string describe() const override { return side_ == 0 ? "loopback A" : "loopback B"; }
  Status setBaud(int) override { return Status::ok(); }

 private:
  std::shared_ptr<LoopbackChannel> ch_;
  int side_;
};

/// Two connected ends: bytes written to one are read from the other.
std::pair<std::unique_ptr<LoopbackEnd>, std::unique_ptr<LoopbackEnd>> makeLoopback();

}  // namespace waymark::dev
