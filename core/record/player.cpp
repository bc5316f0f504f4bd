#include "record/player.h"

#include <algorithm>
#include <chrono>

#include "bus/topics.h"
#include "common/stats.h"
#include "record/session_writer.h"

namespace waymark::rec {

Status Player::open(const std::string& path) {
  path_ = path;
  Status st = reader_.open(path);
  if (!st) return st;
  for (const auto& [id, ch] : reader_.channels()) {
    const std::string& t = ch.topic;
    const auto slash = t.find('/', 1);
    std::string camera;
    bool compressed = false;
    if (cameraOfImageTopic(t, camera, compressed)) {
      image_ch_[id] = camera;
      if (compressed) compressed_ch_.insert(id);
      if (std::find(cameras_.begin(), cameras_.end(), camera) == cameras_.end())
        cameras_.push_back(camera);
    } else if (slash != std::string::npos &&
               t.compare(slash, std::string::npos, bus::kCameraInfo.name) == 0) {
      info_ch_[id] = t.substr(1, slash - 1);
    }
  }
  if (cameras_.empty())
    return {StatusCode::kNotFound,
            path + ": no camera frames (/<camera>/image_raw or its /compressed) to replay"};
  std::sort(cameras_.begin(), cameras_.end());  // ceiling_camera before front_camera
  odom_ch_ = reader_.channelOf(bus::kOdomTopic);
  scan_ch_ = reader_.channelOf(bus::kScanTopic);
  truth_ch_ = reader_.channelOf(bus::kGroundTruthTopic);
  for (const auto& m : {image_ch_, info_ch_})
    for (const auto& e : m) channels_.insert(e.first);
  for (uint16_t c : {odom_ch_, scan_ch_, truth_ch_})
    if (c) channels_.insert(c);
  for (const auto& [id, camera] : image_ch_)
    if (camera == cameras_.front() && !step_ch_) step_ch_ = id;
  frame_times_ = reader_.messageTimes(step_ch_);
  st = loadRecordedResults(reader_, cameras_.front(), recorded_);
  if (!st) return st;
  // Markers: the mission's events, and the frames where the recording lost its codes (a frame
  // that decoded nothing after one that decoded something).
  for (const auto& [t, e] : recorded_.events)
    markers_.push_back({TimelineMarker::kMissionEvent, t, e.state + ": " + e.text});
  bool had = false;
  for (const auto& [t, set] : recorded_.codes) {
    if (had && set.empty() && markers_.size() < 5000)
      markers_.push_back({TimelineMarker::kDecodeLost, t, "no code decoded"});
    had = !set.empty();
  }
  std::sort(markers_.begin(), markers_.end(),
            [](const auto& a, const auto& b) { return a.t_ns < b.t_ns; });
  st_.start_ns = reader_.statistics().start_time;
  st_.end_ns = reader_.statistics().end_time;
  if (!frame_times_.empty()) {
    st_.start_ns =
        std::min(st_.start_ns ? st_.start_ns : frame_times_.front(), frame_times_.front());
    st_.end_ns = std::max(st_.end_ns, frame_times_.back());
  }
  problems_ = reader_.problems();
  st_.position_ns = st_.start_ns;
  st_.loop_a_ns = st_.start_ns;
  st_.loop_b_ns = st_.end_ns;
  position_ = st_.start_ns;
  return Status::ok();
}

std::vector<std::string> Player::problems() const {
  std::lock_guard<std::mutex> lk(mu_);
  return problems_;
}

void Player::start(PlayerSink& sink) {
  stop();
  sink_ = &sink;
  {
    std::lock_guard<std::mutex> lk(mu_);
    running_ = true;
    show_pending_ = true;
  }
  thread_ = std::thread([this] { loop(); });
}

void Player::stop() {
  {
    std::lock_guard<std::mutex> lk(mu_);
    running_ = false;
    ++gen_;
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void Player::play() {
  std::lock_guard<std::mutex> lk(mu_);
  if (st_.at_end) jumpTo(st_.loop ? st_.loop_a_ns : st_.start_ns);
  st_.playing = true;
  ++gen_;
  cv_.notify_all();
}

void Player::pause() {
  std::lock_guard<std::mutex> lk(mu_);
  st_.playing = false;
  ++gen_;
  cv_.notify_all();
}

void Player::setSpeed(double speed) {
  std::lock_guard<std::mutex> lk(mu_);
  st_.speed = std::clamp(speed, kMinSpeed, kMaxSpeed);
  ++gen_;  // the pace restarts from here
  cv_.notify_all();
}

void Player::jumpTo(uint64_t t) {
  t = std::clamp(t, st_.start_ns, st_.end_ns);
  st_.position_ns = t;
  position_ = t;
  st_.at_end = false;
  show_pending_ = !st_.playing;
  ++gen_;
  cv_.notify_all();
}

void Player::seek(uint64_t t_ns) {
  std::lock_guard<std::mutex> lk(mu_);
  jumpTo(t_ns);
}

void Player::step(int direction) {
  std::lock_guard<std::mutex> lk(mu_);
  st_.playing = false;
  const uint64_t at = position_;
  uint64_t to = at;
  if (direction > 0) {
    const auto it = std::upper_bound(frame_times_.begin(), frame_times_.end(), at);
    if (it != frame_times_.end()) to = *it;
  } else {
    const auto it = std::lower_bound(frame_times_.begin(), frame_times_.end(), at);
    if (it != frame_times_.begin()) to = *std::prev(it);
  }
  jumpTo(to);
}

void Player::setLoop(bool on, uint64_t a_ns, uint64_t b_ns) {
  std::lock_guard<std::mutex> lk(mu_);
  st_.loop = on;
  st_.loop_a_ns = std::clamp(std::min(a_ns, b_ns), st_.start_ns, st_.end_ns);
  st_.loop_b_ns = std::clamp(std::max(a_ns, b_ns), st_.start_ns, st_.end_ns);
  ++gen_;
  cv_.notify_all();
}

PlayerState Player::state() const {
  std::lock_guard<std::mutex> lk(mu_);
  PlayerState s = st_;
  s.position_ns = position_;
  return s;
}

void Player::loop() {
  std::unique_lock<std::mutex> lk(mu_);
  while (running_) {
    if (show_pending_) {
      show_pending_ = false;
      const uint64_t t = position_;
      lk.unlock();
      showAt(t);
      lk.lock();
      problems_ = reader_.problems();
      continue;
    }
    if (!st_.playing) {
      cv_.wait_for(lk, std::chrono::milliseconds(100));
      continue;
    }
    // A loop starts over at its beginning when the position is outside it.
    if (st_.loop && (position_ < st_.loop_a_ns || position_ >= st_.loop_b_ns)) {
      position_ = st_.loop_a_ns;
      lk.unlock();
      sink_->jumped(st_.loop_a_ns);
      lk.lock();
    }
    const uint64_t from = position_, to = st_.loop ? st_.loop_b_ns : st_.end_ns, gen = gen_;
    lk.unlock();
    const bool reached = playRange(from, to, gen);
    lk.lock();
    problems_ = reader_.problems();
    if (reached && gen == gen_) {
      if (st_.loop) {
        position_ = st_.loop_a_ns;
        lk.unlock();
        sink_->jumped(st_.loop_a_ns);
        lk.lock();
      } else {
        st_.playing = false;
        st_.at_end = true;
      }
    }
  }
}

bool Player::playRange(uint64_t from, uint64_t to, uint64_t gen) {
  double speed;
  {
    std::lock_guard<std::mutex> lk(mu_);
    speed = st_.speed;
  }
  const double wall0 = steadySeconds();
  bool interrupted = false;
  // Resuming where it paused, the message played last is not played again.
  const uint64_t start = from == last_played_ ? from + 1 : from;
  const Status st = reader_.readMessages(
      [&](const McapMessage& m) {
        const double due = wall0 + (m.log_time - from) * 1e-9 / speed;
        {
          // Until the message is due, or at once when a control changes (cv_ is notified).
          std::unique_lock<std::mutex> lk(mu_);
          const double wait = std::max(0.0, due - steadySeconds());
          if (cv_.wait_for(lk, std::chrono::duration<double>(wait),
                           [&] { return gen != gen_ || !running_; })) {
            interrupted = true;
            return false;
          }
        }
        const bool frame = image_ch_.count(m.channel_id) > 0;
        if (frame && steadySeconds() - due > 0.25) {
          std::lock_guard<std::mutex> lk(mu_);
          ++st_.skipped;
        } else {
          dispatch(m);
        }
        position_ = last_played_ = m.log_time;
        return true;
      },
      start, to, channels_);
  (void)st;
  return !interrupted;
}

bool deliverStream(StreamKind kind, const std::string& camera, uint64_t stamp_ns, const uint8_t* p,
                   size_t n, std::map<std::string, loc::CameraInfo>& infos, PlayerSink& sink) {
  Header h;
  switch (kind) {
    case StreamKind::kCameraInfo: {
      loc::CameraInfo info;
      if (!decodeCameraInfo(p, n, h, info)) return false;
      infos[camera] = info;
      return true;
    }
    case StreamKind::kImage:
    case StreamKind::kCompressedImage: {
      cv::Mat image;
      if (!(kind == StreamKind::kImage ? decodeImage(p, n, h, image)
                                       : decodeCompressedImage(p, n, h, image)))
        return false;
      sink.frame(camera, stamp_ns, image, infos[camera]);
      return true;
    }
    case StreamKind::kOdometry: {
      Pose2D pose;
      double v = 0, w = 0;
      if (!decodeOdometry(p, n, h, pose, v, w)) return false;
      sink.odometry(stamp_ns, pose, v, w);
      return true;
    }
    case StreamKind::kScan: {
      LaserScan s;
      if (!decodeLaserScan(p, n, s)) return false;
      sink.scan(stamp_ns, s);
      return true;
    }
    case StreamKind::kTruth: {
      Pose2D pose;
      if (!decodePose(p, n, false, h, pose)) return false;
      sink.truth(stamp_ns, pose);
      return true;
    }
    case StreamKind::kNone:
      break;
  }
  return false;
}

void Player::dispatch(const McapMessage& m) {
  const uint8_t* p = m.data.data();
  const size_t n = m.data.size();
  if (const auto it = info_ch_.find(m.channel_id); it != info_ch_.end()) {
    deliverStream(StreamKind::kCameraInfo, it->second, m.log_time, p, n, infos_, *sink_);
  } else if (const auto ic = image_ch_.find(m.channel_id); ic != image_ch_.end()) {
    const StreamKind kind =
        compressed_ch_.count(m.channel_id) ? StreamKind::kCompressedImage : StreamKind::kImage;
    if (!deliverStream(kind, ic->second, m.log_time, p, n, infos_, *sink_)) return;
    std::lock_guard<std::mutex> lk(mu_);
    ++st_.frames;
  } else if (m.channel_id == odom_ch_) {
    deliverStream(StreamKind::kOdometry, {}, m.log_time, p, n, infos_, *sink_);
  } else if (m.channel_id == scan_ch_) {
    deliverStream(StreamKind::kScan, {}, m.log_time, p, n, infos_, *sink_);
  } else if (m.channel_id == truth_ch_) {
    deliverStream(StreamKind::kTruth, {}, m.log_time, p, n, infos_, *sink_);
  }
}

void Player::showAt(uint64_t t) {
  sink_->jumped(t);
  // Each camera's frame at (or just after) t, with its calibration, and the truth there.
  for (const auto& [img, camera] : image_ch_) {
    McapMessage m;
    for (const auto& [info_id, cam] : info_ch_)
      if (cam == camera && reader_.seek(info_id, t, m)) dispatch(m);
    if (reader_.seek(img, t, m)) dispatch(m);
  }
  McapMessage m;
  if (truth_ch_ && reader_.seek(truth_ch_, t, m)) dispatch(m);
}

}  // namespace waymark::rec
