// A link with faults put in on purpose, between a device (or the simulator) and its wire: bit
// errors, lost bytes and delay in both directions, and a pulled cable (both directions silent,
// the far end still running). The simulator's --line-noise / --drop / --delay-ms and the
// console's "Pull robot cable" and "Noisy cable" tools are this one decorator.
#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <mutex>
#include <random>
#include <vector>

#include "transport/byte_stream.h"

namespace waymark::dev {

struct LinkFaults {
  /// Probability per byte that one of its bits is flipped (each direction). 1e-3 is a bad cable.
  double bit_error_rate = 0;
  /// Probability per byte that it is lost (each direction).
  double drop_rate = 0;
  /// Every byte arrives this much later, ms (each direction).
  int delay_ms = 0;
  /// A pulled cable: nothing passes either way.
  bool cut = false;

  bool any() const { return bit_error_rate > 0 || drop_rate > 0 || delay_ms > 0 || cut; }
};

/// Counts of what the faults did, per direction (tx = written through this link).
struct LinkFaultCounts {
  uint64_t tx_flipped = 0, rx_flipped = 0, tx_dropped = 0, rx_dropped = 0;
};

class FaultyLink : public ByteStream {
 public:
  /// clock: the time delays are counted in (steady seconds by default; a test moves it by hand).
  explicit FaultyLink(ByteStream& inner, uint64_t seed = 1, std::function<double()> clock = {});
  void setFaults(const LinkFaults& f);
  LinkFaults faults() const;
  LinkFaultCounts counts() const;

  using ByteStream::write;
  Status write(const uint8_t* data, size_t n) override;
  int read(uint8_t* buf, size_t max, int timeout_ms) override;
  bool isOpen() const override { return inner_.isOpen(); }
  void close() override { inner_.close(); }
  std::string describe() const override { return inner_.describe(); }
  Status setBaud(int baud) override { return inner_.setBaud(baud); }
  double secondsPerByte() const override { return inner_.secondsPerByte(); }

 private:
  struct Timed {
    double due;
    uint8_t byte;
  };
  // Applies noise and loss to bytes crossing in one direction (mu_ held).
  void damage(const uint8_t* in, size_t n, std::vector<uint8_t>& out, uint64_t& flipped,
              uint64_t& dropped);
  void flushDueWrites(double now);  // mu_ held

  ByteStream& inner_;
  std::function<double()> clock_;
  mutable std::mutex mu_;
  LinkFaults faults_;
  LinkFaultCounts counts_;
  std::mt19937_64 rng_;
  std::deque<Timed> tx_, rx_;  // delayed bytes, oldest first
};

}  // namespace waymark::dev
