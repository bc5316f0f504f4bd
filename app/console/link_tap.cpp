#include "console/link_tap.h"

#include "arcos/messages.h"
#include "common/stats.h"

namespace waymark::console {

Status LinkTap::write(const uint8_t* data, size_t n) {
  const Status st = inner_.write(data, n);
  if (!st) return st;
  keepBytes(true, data, n);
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

void LinkTap::keepBytes(bool to_device, const uint8_t* data, size_t n) {
  if (!keep_bytes_) return;
  const double t = steadySeconds();
  std::lock_guard<std::mutex> lk(mu_);
  bytes_.push_back({to_device, t, std::vector<uint8_t>(data, data + n)});
  bytes_kept_ += n;
  while (bytes_kept_ > max_kept_ && bytes_.size() > 1) {
    bytes_kept_ -= bytes_.front().data.size();
    bytes_dropped_ += bytes_.front().data.size();
    bytes_.pop_front();
  }
}

std::vector<LinkTap::Bytes> LinkTap::takeBytes() {
  std::lock_guard<std::mutex> lk(mu_);
  std::vector<Bytes> out(std::make_move_iterator(bytes_.begin()),
                         std::make_move_iterator(bytes_.end()));
  bytes_.clear();
  bytes_kept_ = 0;
  return out;
}

uint64_t LinkTap::bytesDropped() const {
  std::lock_guard<std::mutex> lk(mu_);
  return bytes_dropped_;
}

}  // namespace waymark::console
