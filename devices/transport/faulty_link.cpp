#include "transport/faulty_link.h"

#include <algorithm>
#include <chrono>
#include <limits>
#include <thread>

#include "common/stats.h"

namespace waymark::dev {

void FaultyLink::setFaults(const LinkFaults& f) {
  std::lock_guard<std::mutex> lk(mu_);
  faults_ = f;
  if (f.cut) tx_.clear(), rx_.clear();  // what was on the wire is gone with the cable
}

LinkFaults FaultyLink::faults() const {
  std::lock_guard<std::mutex> lk(mu_);
  return faults_;
}

LinkFaultCounts FaultyLink::counts() const {
  std::lock_guard<std::mutex> lk(mu_);
  return counts_;
}

void FaultyLink::damage(const uint8_t* in, size_t n, std::vector<uint8_t>& out, uint64_t& flipped,
                        uint64_t& dropped) {
  std::uniform_real_distribution<double> u(0, 1);
  out.reserve(out.size() + n);
  for (size_t i = 0; i < n; ++i) {
    if (faults_.drop_rate > 0 && u(rng_) < faults_.drop_rate) {
      ++dropped;
      continue;
    }
    uint8_t b = in[i];
    if (faults_.bit_error_rate > 0 && u(rng_) < faults_.bit_error_rate) {
      b ^= static_cast<uint8_t>(1u << (rng_() % 8));
      ++flipped;
    }
    out.push_back(b);
  }
}

void FaultyLink::flushDueWrites(double now) {
  std::vector<uint8_t> due;
  while (!tx_.empty() && tx_.front().due <= now) {
    due.push_back(tx_.front().byte);
    tx_.pop_front();
  }
  // A write the inner link refuses is its own error: its reads then say so.
  if (!due.empty()) static_cast<void>(inner_.write(due));
}

FaultyLink::FaultyLink(ByteStream& inner, uint64_t seed, std::function<double()> clock)
    : inner_(inner), clock_(clock ? std::move(clock) : steadySeconds), rng_(seed) {}

Status FaultyLink::write(const uint8_t* data, size_t n) {
  std::lock_guard<std::mutex> lk(mu_);
  if (faults_.cut) return Status::ok();  // bytes into a dangling cable vanish
  if (!faults_.any()) return inner_.write(data, n);
  std::vector<uint8_t> out;
  damage(data, n, out, counts_.tx_flipped, counts_.tx_dropped);
  if (faults_.delay_ms <= 0) return out.empty() ? Status::ok() : inner_.write(out);
  const double now = clock_(), due = now + faults_.delay_ms / 1000.0;
  for (uint8_t b : out) tx_.push_back({due, b});
  flushDueWrites(now);
  return Status::ok();
}

int FaultyLink::read(uint8_t* buf, size_t max, int timeout_ms) {
  std::unique_lock<std::mutex> lk(mu_);
  const LinkFaults f = faults_;
  if (!f.any()) {
    // Faults off: deliver what was still delayed, then straight through.
    flushDueWrites(std::numeric_limits<double>::infinity());
    if (rx_.empty()) {
      lk.unlock();
      return inner_.read(buf, max, timeout_ms);
    }
    size_t n = 0;
    while (n < max && !rx_.empty()) buf[n++] = rx_.front().byte, rx_.pop_front();
    return static_cast<int>(n);
  }
  lk.unlock();
  uint8_t tmp[1024];
  if (f.cut) {
    // Nothing arrives through a pulled cable; what the far end sends is lost.
    inner_.read(tmp, sizeof tmp, 0);
    if (timeout_ms > 0) std::this_thread::sleep_for(std::chrono::milliseconds(timeout_ms));
    return 0;
  }
  const int got = inner_.read(tmp, std::min(max, sizeof tmp), f.delay_ms > 0 ? 0 : timeout_ms);
  lk.lock();
  const double now = clock_();
  flushDueWrites(now);
  if (got < 0 && rx_.empty()) return -1;
  std::vector<uint8_t> clean;
  damage(tmp, static_cast<size_t>(std::max(0, got)), clean, counts_.rx_flipped, counts_.rx_dropped);
  if (faults_.delay_ms <= 0) {
    std::copy(clean.begin(), clean.end(), buf);
    return static_cast<int>(clean.size());
  }
  for (uint8_t b : clean) rx_.push_back({now + faults_.delay_ms / 1000.0, b});
  size_t n = 0;
  while (n < max && !rx_.empty() && rx_.front().due <= now)
    buf[n++] = rx_.front().byte, rx_.pop_front();
  return static_cast<int>(n);
}

}  // namespace waymark::dev
