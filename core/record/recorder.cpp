#include "record/recorder.h"

#include <algorithm>
#include <ctime>

#include <sys/statvfs.h>

#include "bus/topics.h"
#include "common/stats.h"

namespace waymark::rec {

bool freeDiskBytes(const std::string& path, uint64_t& free_bytes) {
  struct statvfs fs {};
  if (::statvfs(path.c_str(), &fs) != 0) {
    const auto slash = path.find_last_of('/');
    const std::string dir = slash == std::string::npos ? "."
                            : slash == 0               ? "/"
                                                       : path.substr(0, slash);
    if (::statvfs(dir.c_str(), &fs) != 0) return false;
  }
  free_bytes = static_cast<uint64_t>(fs.f_bavail) * fs.f_frsize;
  return true;
}

namespace {

std::string mb(uint64_t bytes) {
  return std::to_string(bytes / 1000000) + " MB";
}

}  // namespace

Status DiskGuard::check(const std::string& path, uint64_t bytes_written, bool now) {
  const double t = steadySeconds();
  const bool due = t - last_s_ >= period_s_ || bytes_written < last_bytes_ ||
                   bytes_written - last_bytes_ >= min_free_ / 4;
  if (!now && !due) return Status::ok();
  last_s_ = t;
  last_bytes_ = bytes_written;
  known_ = freeDiskBytes(path, free_);
  if (!known_ || free_ >= min_free_) return Status::ok();
  return {StatusCode::kIoError,
          mb(free_) + " free on the disk, below the margin of " + mb(min_free_), path};
}

Status Recorder::start(const std::string& path, const RecorderOptions& options) {
  // A recording still open ends here; its error, if any, was its own and is in its stats.
  static_cast<void>(stop());
  opt_ = options;
  disk_ = DiskGuard(opt_.min_free_bytes, opt_.disk_check_period_s);
  Status st = disk_.check(path, 0, true);
  if (!st) st = {st.code(), "not recording: " + st.message(), path};
  free_known_ = disk_.known();
  free_ = disk_.freeBytes();
  if (st) st = writer_.open(path, opt_.mcap);
  session_ = std::make_unique<SessionWriter>(writer_);
  session_->setImages(opt_.images);
  latched_due_ = true;
  latched_ns_ = 0;
  before_start_ = 0;
  pending_.clear();
  pool_ = opt_.images.coding == ImageCoding::kRaw
              ? nullptr
              : std::make_unique<EncoderPool>(opt_.encoder_threads);
  {
    std::lock_guard<std::mutex> lk(mu_);
    path_ = path;
    error_ = st ? "" : st.text();
  }
  if (!st) return st;
  bytes_ = writer_.bytesWritten();
  messages_ = writer_.messageCount();
  started_ = steadySeconds();
  ended_ = 0;
  rate_ = 0;
  cpu_s_ = 0;
  pool_cpu_s_ = 0;
  {
    std::lock_guard<std::mutex> lk(mu_);
    // The streams; a topic's latest value (a panel's view) is not one.
    sub_ = bus_.subscribe({"/"}, opt_.queue, false);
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
  pool_.reset();
  if (latched_ns_ == 0) latched_ns_ = bus::wallNs(steadySeconds());  // nothing came
  Status st = writer_.isOpen() ? writeLatched() : Status::ok();
  const Status closed = writer_.close();
  if (st) st = closed;
  bytes_ = writer_.bytesWritten();
  messages_ = writer_.messageCount();
  if (ended_ == 0) ended_ = steadySeconds();
  std::lock_guard<std::mutex> lk(mu_);
  if (!st && error_.empty()) error_ = st.text();
  return st;
}

Status Recorder::writeLatched() {
  if (!latched_due_) return Status::ok();
  latched_due_ = false;
  return session_->latched(latched_ns_, opt_.latched);
}

Status Recorder::write(const bus::Message& m) {
  // The latched topics go first in the file and in time (queue() keeps nothing older).
  Status st = writeLatched();
  return st ? writeBusMessage(*session_, m) : st;
}

void Recorder::queue(const bus::Message& m) {
  // A message captured before the latched topics' stamp (a frame that was on its way when the
  // recording began, overtaken by a newer message) is not part of the recording: kept, it would
  // come before /tf_static and camera_info in time order. Counted, not silent.
  // The latched topics are stamped no later than the first message (a frame captured just
  // before the start arrives just after it).
  if (latched_ns_ == 0) {
    latched_ns_ = std::min(bus::wallNs(steadySeconds()), m.stamp_ns);
  } else if (m.stamp_ns < latched_ns_) {
    ++before_start_;
    return;
  }
  Pending p{m, {}};
  const auto* f = pool_ ? m.as<bus::CameraFrame>() : nullptr;
  if (f) {
    // The job holds the message (its image is shared, not copied) until it is encoded.
    const ImageRecording images = opt_.images;
    p.encoded = pool_->submit([m, f, images] {
      return SessionWriter::encodeFrame(f->camera, m.stamp_ns, f->image, images);
    });
  }
  pending_.push_back(std::move(p));
}

Status Recorder::writeReady(bool all) {
  // Enough held to keep every encoder busy, and no more: beyond it the recorder waits, and the
  // bus's bounded queue (which drops and counts frames) takes the strain.
  const size_t bound = 4 * static_cast<size_t>(std::max(1, opt_.encoder_threads)) + 4;
  while (!pending_.empty()) {
    Pending& p = pending_.front();
    if (p.encoded.valid() && !all && pending_.size() <= bound &&
        p.encoded.wait_for(std::chrono::seconds(0)) != std::future_status::ready)
      break;
    Status st;
    if (p.encoded.valid()) {
      const auto* f = p.m.as<bus::CameraFrame>();
      st = writeLatched();
      if (st) st = session_->encodedFrame(f->camera, p.m.stamp_ns, f->info, p.encoded.get());
    } else {
      st = write(p.m);
    }
    pending_.pop_front();
    if (!st) return st;
  }
  return Status::ok();
}

Status Recorder::checkDisk(bool now) {
  const Status st = disk_.check(writer_.path(), writer_.bytesWritten(), now);
  free_known_ = disk_.known();
  free_ = disk_.freeBytes();
  return st ? st : Status{st.code(), "recording stopped: " + st.message(), writer_.path()};
}

void Recorder::fail(const Status& st) {
  // The file is closed now (its open chunk, the summary, the footer), not when the operator
  // presses Stop: a disk that is running out must not take the index with it.
  (void)writer_.close();
  bytes_ = writer_.bytesWritten();
  messages_ = writer_.messageCount();
  ended_ = steadySeconds();
  std::lock_guard<std::mutex> lk(mu_);
  error_ = st.text();
}

void Recorder::loop() {
  double rate_t = steadySeconds();
  uint64_t rate_bytes = bytes_;
  bool failed = false;
  bus::Message m;
  // Runs until stopped, then writes what is still queued.
  while (true) {
    // While frames are being encoded, look back soon to write them as they finish.
    const bool got = sub_->wait(m, pending_.empty() ? 0.1 : 0.005);
    if (!got && !running_ && pending_.empty()) break;
    if (failed) continue;  // stopped by an error: the queue is drained and dropped
    if (got) queue(m);
    Status st = writeReady(!got && !running_);
    if (st) st = writer_.poll();
    if (st) st = checkDisk(false);
    if (!st) {
      failed = true;
      pending_.clear();
      fail(st);
      continue;
    }
    bytes_ = writer_.bytesWritten();
    messages_ = writer_.messageCount();
    timespec cpu{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &cpu);
    cpu_s_ = static_cast<double>(cpu.tv_sec) + cpu.tv_nsec * 1e-9;
    pool_cpu_s_ = pool_ ? pool_->cpuSeconds() : 0.0;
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
    s.before_start = before_start_;
  }
  if (!s.error.empty()) s.active = false;
  s.bytes = bytes_;
  s.messages = messages_;
  s.seconds = started_ > 0 ? (ended_ > 0 ? ended_.load() : steadySeconds()) - started_ : 0;
  s.mb_per_s = rate_;
  s.cpu_s = cpu_s_ + pool_cpu_s_;
  s.free_known = free_known_;
  s.free_bytes = free_;
  if (s.free_known && s.active && s.mb_per_s > 0)
    s.seconds_left = (s.free_bytes > opt_.min_free_bytes ? s.free_bytes - opt_.min_free_bytes : 0) /
                     (s.mb_per_s * 1e6);
  s.images = imageRecordingName(opt_.images);
  return s;
}

}  // namespace waymark::rec
