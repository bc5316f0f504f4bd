// Byte-stream decorators the console puts between a device client and its link:
// LinkTap decodes the ARCOS packets the client sends (what went on the wire, with times, for the
// connection panel and the tests). Pulling or spoiling the simulated cable is dev::FaultyLink.
#pragma once

#include <deque>
#include <functional>
#include <mutex>

#include "arcos/packet.h"
#include "transport/byte_stream.h"

namespace waymark::console {

struct SentCommand {
  double t = 0;     // steady seconds
  int cmd = 0;      // ARCOS command number
  int arg = 0;      // integer argument (0 when none)
  bool has_arg = false;
};

class LinkTap : public dev::ByteStream {
 public:
  /// Every byte that crosses the link, each way (to_device: written by the client).
  using BytesFn = std::function<void(bool to_device, const uint8_t* data, size_t n)>;
  explicit LinkTap(dev::ByteStream& inner, BytesFn on_bytes = {}, size_t keep = 4096)
      : inner_(inner), on_bytes_(std::move(on_bytes)), keep_(keep) {}
  Status write(const uint8_t* data, size_t n) override;
  int read(uint8_t* buf, size_t max, int timeout_ms) override {
    const int n = inner_.read(buf, max, timeout_ms);
    if (n > 0 && on_bytes_) on_bytes_(false, buf, static_cast<size_t>(n));
    return n;
  }
  bool isOpen() const override { return inner_.isOpen(); }
  void close() override { inner_.close(); }
  std::string describe() const override { return inner_.describe(); }
  Status setBaud(int baud) override { return inner_.setBaud(baud); }

  /// Commands sent since `since` (steady seconds), oldest first.
  std::vector<SentCommand> sentSince(double since) const;
  uint64_t commandsSent() const;

 private:
  dev::ByteStream& inner_;
  BytesFn on_bytes_;
  size_t keep_;
  mutable std::mutex mu_;
  dev::arcos::PacketDecoder decoder_;
  std::deque<SentCommand> sent_;
  uint64_t total_ = 0;
};

}  // namespace waymark::console
