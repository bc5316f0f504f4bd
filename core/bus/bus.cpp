#include "bus/bus.h"

#include <algorithm>
#include <cmath>

namespace waymark::bus {

bool Subscription::matches(const std::string& topic) const {
  for (const std::string& p : prefixes_)
    if (topic.compare(0, p.size(), p) == 0) return true;
  return false;
}

void Subscription::push(const Message& m) {
  {
    std::lock_guard<std::mutex> lk(mu_);
    if (closed_ || (m.delivery == Delivery::kState && !states_)) return;
    if (m.delivery == Delivery::kState) {
      // A topic's latest value: the one it replaces goes, and the new one queues behind the rest.
      const auto it = std::find_if(queue_.begin(), queue_.end(), [&](const Message& q) {
        return q.delivery == Delivery::kState && q.topic == m.topic;
      });
      if (it != queue_.end()) queue_.erase(it);
    } else if (m.delivery == Delivery::kLatest) {
      // The capacity bounds the droppable messages; when they fill it, the oldest one makes room.
      if (latest_ >= capacity_) {
        const auto it = std::find_if(queue_.begin(), queue_.end(), [](const Message& q) {
          return q.delivery == Delivery::kLatest;
        });
        ++dropped_[it->topic];
        queue_.erase(it);
        --latest_;
      }
      ++latest_;
    }
    queue_.push_back(m);
  }
  cv_.notify_one();
}

bool Subscription::wait(Message& out, double timeout_s) {
  std::unique_lock<std::mutex> lk(mu_);
  cv_.wait_for(lk, std::chrono::duration<double>(timeout_s),
               [&] { return !queue_.empty() || closed_; });
  if (queue_.empty()) return false;
  out = std::move(queue_.front());
  queue_.pop_front();
  if (out.delivery == Delivery::kLatest) --latest_;
  return true;
}

void Subscription::close() {
  {
    std::lock_guard<std::mutex> lk(mu_);
    closed_ = true;
  }
  cv_.notify_all();
}

uint64_t Subscription::dropped() const {
  std::lock_guard<std::mutex> lk(mu_);
  uint64_t n = 0;
  for (const auto& [t, k] : dropped_) n += k;
  return n;
}

std::map<std::string, uint64_t> Subscription::droppedByTopic() const {
  std::lock_guard<std::mutex> lk(mu_);
  return dropped_;
}

size_t Subscription::depth() const {
  std::lock_guard<std::mutex> lk(mu_);
  return queue_.size();
}

std::shared_ptr<Subscription> Bus::subscribe(std::vector<std::string> prefixes, size_t capacity,
                                             bool states) {
  auto s =
      std::make_shared<Subscription>(std::move(prefixes), std::max<size_t>(1, capacity), states);
  std::lock_guard<std::mutex> lk(mu_);
  subs_.push_back(s);
  return s;
}

void Bus::unsubscribe(const std::shared_ptr<Subscription>& s) {
  if (!s) return;
  s->close();
  std::lock_guard<std::mutex> lk(mu_);
  subs_.erase(std::remove(subs_.begin(), subs_.end(), s), subs_.end());
}

bool Bus::wanted(const std::string& topic, Delivery d) const {
  std::lock_guard<std::mutex> lk(mu_);
  for (const auto& s : subs_)
    if (s->matches(topic) && (d != Delivery::kState || s->takesStates())) return true;
  return false;
}

void Bus::deliver(const Message& m) {
  std::vector<std::shared_ptr<Subscription>> to;
  {
    std::lock_guard<std::mutex> lk(mu_);
    for (const auto& s : subs_)
      if (s->matches(m.topic)) to.push_back(s);
  }
  for (const auto& s : to) s->push(m);
}

uint64_t wallNs(double steady_s) {
  static const double offset_s = [] {
    const double wall =
        std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
    const double steady =
        std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
    return wall - steady;
  }();
  const double t = steady_s + offset_s;
  return t > 0 ? static_cast<uint64_t>(std::llround(t * 1e9)) : 0;
}

}  // namespace waymark::bus
