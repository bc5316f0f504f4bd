#include "transport/loopback.h"

#include <chrono>

namespace waymark::dev {

struct LoopbackChannel {
  std::mutex mu;
  std::condition_variable cv;
  std::deque<uint8_t> q[2];  // q[i]: bytes waiting to be read by side i
  bool closed = false;
};

std::pair<std::unique_ptr<LoopbackEnd>, std::unique_ptr<LoopbackEnd>> makeLoopback() {
  auto ch = std::make_shared<LoopbackChannel>();
  return {std::make_unique<LoopbackEnd>(ch, 0), std::make_unique<LoopbackEnd>(ch, 1)};
}

Status LoopbackEnd::write(const uint8_t* data, size_t n) {
  std::lock_guard<std::mutex> lk(ch_->mu);
  if (ch_->closed) return last_error_ = {StatusCode::kIoError, "link closed", describe()};
  ch_->q[1 - side_].insert(ch_->q[1 - side_].end(), data, data + n);
  ch_->cv.notify_all();
  return Status::ok();
}

int LoopbackEnd::read(uint8_t* buf, size_t max, int timeout_ms) {
  std::unique_lock<std::mutex> lk(ch_->mu);
  auto& q = ch_->q[side_];
  ch_->cv.wait_for(lk, std::chrono::milliseconds(timeout_ms),
                   [&] { return !q.empty() || ch_->closed; });
  if (q.empty()) {
    if (ch_->closed) {
      last_error_ = {StatusCode::kIoError, "peer closed the link", describe()};
      return -1;
    }
    return 0;
  }
  size_t n = 0;
  while (n < max && !q.empty()) {
    buf[n++] = q.front();
    q.pop_front();
  }
  return static_cast<int>(n);
}

bool LoopbackEnd::isOpen() const {
  std::lock_guard<std::mutex> lk(ch_->mu);
  return !ch_->closed;
}

void LoopbackEnd::close() {
  std::lock_guard<std::mutex> lk(ch_->mu);
  ch_->closed = true;
  ch_->cv.notify_all();
}

}  // namespace waymark::dev
