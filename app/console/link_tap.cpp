#include "console/link_tap.h"

#include "arcos/messages.h"
#include "common/stats.h"

namespace waymark::console {

Status LinkTap::write(const uint8_t* data, size_t n) {
  const Status st = inner_.write(data, n);
  if (!st) return st;
  if (on_bytes_) on_bytes_(true, data, n);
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

}  // namespace waymark::console
