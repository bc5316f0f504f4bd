#include "record/recorder.h"

#include <ctime>

#include "bus/topics.h"
#include "common/stats.h"

namespace waymark::rec {

Status Recorder::start(const std::string& path, const McapWriterOptions& options, size_t queue) {
  stop();
  Status st = writer_.open(path, options);
  {
    std::lock_guard<std::mutex> lk(mu_);
    path_ = path;
    error_ = st ? "" : st.text();
  }
  if (!st) return st;
  session_ = std::make_unique<SessionWriter>(writer_);
  bytes_ = writer_.bytesWritten();
  messages_ = 0;
  started_ = steadySeconds();
  rate_ = 0;
  cpu_s_ = 0;
  {
    std::lock_guard<std::mutex> lk(mu_);
    // The streams; a topic's latest value (a panel's view) is not one.
    sub_ = bus_.subscribe({"/"}, queue, false);
  }
  running_ = true;
  thread_ = std::thread([this] { loop(); });
  return Status::ok();
}

Status Recorder::stop() {
  if (!thread_.joinable()) return Status::ok();
  // Closed first: nothing new is queued, and the thread writes what was, then ends.
  running_ = false;
  bus_.unsubscribe(sub_);
  thread_.join();
  const Status st = writer_.close();
  bytes_ = writer_.bytesWritten();
  std::lock_guard<std::mutex> lk(mu_);
  if (!st && error_.empty()) error_ = st.text();
  return st;
}

Status Recorder::write(const bus::Message& m) { return writeBusMessage(*session_, m); }

void Recorder::loop() {
  double rate_t = steadySeconds();
  uint64_t rate_bytes = bytes_;
  bool failed = false;
  bus::Message m;
  // Runs until stopped, then writes what is still queued.
  while (true) {
    const bool got = sub_->wait(m, 0.1);
    if (!got && !running_) break;
    if (failed) continue;  // stopped by an error: the queue is drained and dropped
    Status st = got ? write(m) : Status::ok();
    if (st) st = writer_.poll();
    if (!st) {
      failed = true;
      std::lock_guard<std::mutex> lk(mu_);
      error_ = st.text();
      continue;
    }
    if (got) ++messages_;
    bytes_ = writer_.bytesWritten();
    timespec cpu{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &cpu);
    cpu_s_ = static_cast<double>(cpu.tv_sec) + cpu.tv_nsec * 1e-9;
    const double now = steadySeconds();
    if (now - rate_t >= 1.0) {
      rate_ = (bytes_ - rate_bytes) / 1e6 / (now - rate_t);
      rate_t = now;
      rate_bytes = bytes_;
    }
  }
}

RecorderStats Recorder::stats() const {
  RecorderStats s;
  s.active = running_ && thread_.joinable();
  {
    std::lock_guard<std::mutex> lk(mu_);
    s.path = path_;
    s.error = error_;
    s.dropped = sub_ ? sub_->dropped() : 0;
  }
  if (!s.error.empty()) s.active = false;
  s.bytes = bytes_;
  s.messages = messages_;
  s.seconds = started_ > 0 ? steadySeconds() - started_ : 0;
  s.mb_per_s = rate_;
  s.cpu_s = cpu_s_;
  return s;
}

}  // namespace waymark::rec
