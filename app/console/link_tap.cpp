#include "console/link_tap.h"

#include <thread>

#include "arcos/messages.h"
#include "common/stats.h"

namespace waymark::console {

Status LinkTap::write(const uint8_t* data, size_t n) {
  const Status st = inner_.write(data, n);
  if (!st) return st;
  std::lock_guard<std::mutex> lk(mu_);
  const double t = steadySeconds();
  for (const auto& p : decoder_.feed(data, n)) {
    SentCommand c;
    c.t = t;
    c.cmd = p.id;
    if (const auto v = dev::arcos::intArgument(p.data)) {
      c.arg = *v;
      c.has_arg = true;
    }
    sent_.push_back(c);
    ++total_;
    if (sent_.size() > keep_) sent_.pop_front();
  }
  return st;
}

std::vector<SentCommand> LinkTap::sentSince(double since) const {
  std::lock_guard<std::mutex> lk(mu_);
  std::vector<SentCommand> out;
  for (const auto& c : sent_)
    if (c.t >= since) out.push_back(c);
  return out;
}

uint64_t LinkTap::commandsSent() const {
  std::lock_guard<std::mutex> lk(mu_);
  return total_;
}

int CuttableLink::read(uint8_t* buf, size_t max, int timeout_ms) {
  if (!cut_) return inner_.read(buf, max, timeout_ms);
  // Nothing arrives through a pulled cable; what the far end sends is lost.
  uint8_t sink[256];
  inner_.read(sink, sizeof sink, 0);
  if (timeout_ms > 0) std::this_thread::sleep_for(std::chrono::milliseconds(timeout_ms));
  return 0;
}

}  // namespace waymark::console
