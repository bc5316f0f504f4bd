// Byte-stream decorators the console puts between a device client and its link:
// LinkTap decodes the ARCOS packets the client sends (what went on the wire, with times, for the
// connection panel and the tests), and keeps the bytes each way, stamped, for whoever drains them
// (the robot link's loop puts them on the bus). Nothing is called out of write(): the client
// writes under its write lock, where an E-STOP must never wait behind a bus subscriber. Pulling
// or spoiling the simulated cable is dev::FaultyLink.
#pragma once

#include <deque>
#include <functional>
#include <mutex>

#include "arcos/packet.h"
#include "transport/byte_stream.h"

namespace waymark::console {

struct SentCommand {
  double t = 0;  // steady seconds
  int cmd = 0;   // ARCOS command number
  int arg = 0;   // integer argument (0 when none)
  bool has_arg = false;
};

class LinkTap : public dev::ByteStream {
 public:
  /// The bytes that crossed the link one way (to_device: written by the client), at steady time t.
  struct Bytes {
    bool to_device = false;
    double t = 0;
    std::vector<uint8_t> data;
  };
  /// keep_bytes: the bytes each way are kept only when true, up to max_kept bytes (the oldest
  /// then go, and are counted).
  explicit LinkTap(dev::ByteStream& inner, bool keep_bytes = false, size_t keep = 4096,
                   size_t max_kept = size_t{1} << 20)
      : inner_(inner), keep_bytes_(keep_bytes), keep_(keep), max_kept_(max_kept) {}
  Status write(const uint8_t* data, size_t n) override;
  int read(uint8_t* buf, size_t max, int timeout_ms) override {
    const int n = inner_.read(buf, max, timeout_ms);
    if (n > 0) keepBytes(false, buf, static_cast<size_t>(n));
    return n;
  }
  bool isOpen() const override { return inner_.isOpen(); }
  void close() override { inner_.close(); }
  std::string describe() const override { return inner_.describe(); }
  Status setBaud(int baud) override { return inner_.setBaud(baud); }

  /// Commands sent since `since` (steady seconds), oldest first.
  std::vector<SentCommand> sentSince(double since) const;
  uint64_t commandsSent() const;
  /// The bytes kept since the last call, in the order they crossed the link.
  std::vector<Bytes> takeBytes();
  /// Bytes dropped because nobody took them in time.
  uint64_t bytesDropped() const;

 private:
  void keepBytes(bool to_device, const uint8_t* data, size_t n);

  dev::ByteStream& inner_;
  const bool keep_bytes_;
  size_t keep_;
  size_t max_kept_;
  mutable std::mutex mu_;
  dev::arcos::PacketDecoder decoder_;
  std::deque<SentCommand> sent_;
  uint64_t total_ = 0;
  std::deque<Bytes> bytes_;
  size_t bytes_kept_ = 0;
  uint64_t bytes_dropped_ = 0;
};

}  // namespace waymark::console
