#include "console/camera_service.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>

#include <opencv2/imgproc.hpp>

#include "bus/topics.h"
#include "common/stats.h"
#include "console/view_topics.h"

namespace waymark::console {

namespace {
/// Frames this late (arrival less capture) are reported to the operator, s.
constexpr double kLateWarnS = CameraStatus::kLateMs / 1000;
}  // namespace

// ---------------------------------------------------------------------------------------------
// The settings

PipelineSettings::Taken PipelineSettings::take(bool displayed) {
  std::lock_guard<std::mutex> lk(mu_);
  if (displayed) last_frame_ = pipeline_;
  return {pipeline_, pose_, generation_};
}

vision::QrPipelineParams PipelineSettings::pipeline() const {
  std::lock_guard<std::mutex> lk(mu_);
  return pipeline_;
}

void PipelineSettings::setPipeline(const vision::QrPipelineParams& p) {
  std::lock_guard<std::mutex> lk(mu_);
  pipeline_ = p;
  ++generation_;
}

loc::PoseParams PipelineSettings::pose() const {
  std::lock_guard<std::mutex> lk(mu_);
  return pose_;
}

void PipelineSettings::setPose(const loc::PoseParams& p) {
  std::lock_guard<std::mutex> lk(mu_);
  pose_ = p;
  ++generation_;  // a replay's score starts again: the poses may differ
}

vision::QrPipelineParams PipelineSettings::lastFrameParams() const {
  std::lock_guard<std::mutex> lk(mu_);
  return last_frame_;
}

// ---------------------------------------------------------------------------------------------
// The camera

CameraService::CameraService(bus::Bus& bus, PipelineSettings& settings, std::string name,
                             CameraRole role)
    : bus_(bus), settings_(settings), name_(std::move(name)), role_(role) {}

void CameraService::setCalibration(const loc::CameraInfo& info, const loc::Mount& mount) {
  std::lock_guard<std::mutex> lk(mu_);
  info_ = info;
  mount_ = mount;
  has_calibration_ = true;
}

void CameraService::setSource(std::unique_ptr<dev::FrameSource> source) {
  source_ = std::move(source);
  dev::FrameSource* src = source_.get();
  grab_ = [src](dev::CameraFrame& out, std::optional<TruthAt>&) { return src->read(out); };
}

void CameraService::useReplayFeed(const std::string& bus_name) {
  replay_ = true;
  bus_name_ = bus_name;
  grab_ = [this](dev::CameraFrame& out, std::optional<TruthAt>&) { return grabReplay(out); };
}

void CameraService::start(Hooks hooks, int fps) {
  if (running_) return;
  hooks_ = std::move(hooks);
  running_ = true;
  thread_ = std::thread([this, fps] { loop(fps); });
}

void CameraService::stop() {
  running_ = false;
  replay_cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

std::string CameraService::busName() const {
  if (!bus_name_.empty()) return bus_name_;
  if (role_ == CameraRole::kCeiling) return "ceiling_camera";
  if (role_ == CameraRole::kFront) return "front_camera";
  std::string n = "camera_";
  for (char c : name_) n += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  return n;
}

loc::CameraInfo CameraService::info() const {
  std::lock_guard<std::mutex> lk(mu_);
  return info_;
}

loc::Mount CameraService::mount() const {
  std::lock_guard<std::mutex> lk(mu_);
  return mount_;
}

CameraStatus CameraService::status() const {
  CameraStatus s;
  s.frozen = frozen_;
  s.late_ms = late_s_ * 1000;
  s.out_of_order = out_of_order_;
  s.name = name_;
  s.role = role_ == CameraRole::kCeiling ? "ceiling"
           : role_ == CameraRole::kFront ? "front"
                                         : "camera";
  s.calibrated = has_calibration_;
  if (source_) {
    const auto rep = source_->controlReport();
    for (const auto& x : rep.applied) s.applied += (s.applied.empty() ? "" : ", ") + x;
    for (const auto& x : rep.refused) s.refused += (s.refused.empty() ? "" : "; ") + x;
  }
  std::lock_guard<std::mutex> lk(mu_);
  s.fps = snap_.fps;
  s.error = snap_.error;
  s.width = snap_.image.cols;
  s.height = snap_.image.rows;
  return s;
}

CameraSnapshot CameraService::snapshot() const {
  std::lock_guard<std::mutex> lk(mu_);
  return snap_;
}

cv::Mat CameraService::latestGray() const {
  std::lock_guard<std::mutex> lk(mu_);
  return last_gray_.clone();
}

// ---------------------------------------------------------------------------------------------
// Replay

void CameraService::feedReplay(uint64_t stamp_ns, const cv::Mat& image,
                               const loc::CameraInfo& info) {
  std::lock_guard<std::mutex> lk(replay_mu_);
  // A camera thread that is behind (or idle: a forward camera not shown) keeps the newest.
  if (replay_queue_.size() >= 2) replay_queue_.pop_front();
  replay_queue_.push_back({stamp_ns, image, info});
  replay_cv_.notify_one();
}

Status CameraService::grabReplay(dev::CameraFrame& out) {
  std::unique_lock<std::mutex> lk(replay_mu_);
  if (!replay_cv_.wait_for(lk, std::chrono::milliseconds(100),
                           [&] { return !replay_queue_.empty() || !running_; }) ||
      replay_queue_.empty())
    return Status::ok();  // nothing played meanwhile (paused): no frame, not an error
  ReplayFrame f = std::move(replay_queue_.front());
  replay_queue_.pop_front();
  lk.unlock();
  out.image = f.image;
  out.stamp_s = steadySeconds();
  out.steady_stamp = true;
  replay_ns_ = f.stamp_ns;
  std::lock_guard<std::mutex> ilk(mu_);
  info_ = f.info;
  return Status::ok();
}

// ---------------------------------------------------------------------------------------------
// The loop

void CameraService::loop(int fps_wanted) {
  const auto period = std::chrono::microseconds(1000000 / std::max(1, fps_wanted));
  auto next = std::chrono::steady_clock::now();
  int failures = 0;
  while (running_) {
    next += period;
    const bool display = displayed_;
    // A paused display still localizes (the ceiling camera) but does not replace the frame.
    const bool stepping = display && paused_ && steps_ > 0;
    if (stepping) --steps_;
    const bool show = display && (!paused_ || stepping);
    if (role_ != CameraRole::kCeiling && !show && !streamed_ &&
        !(hooks_.wanted && hooks_.wanted())) {
      std::this_thread::sleep_until(next);
      continue;
    }
    dev::CameraFrame frame;
    std::optional<TruthAt> truth;
    const Status st = grab_(frame, truth);
    if (st && frame.image.empty()) {  // a replay that played nothing meanwhile
      next = std::chrono::steady_clock::now();
      continue;
    }
    if (!st) {
      if (failures++ % 30 == 0) log(LogLine::kError, "camera " + name_ + ": " + st.text());
      CameraSnapshot view;
      {
        std::lock_guard<std::mutex> lk(mu_);
        snap_.error = st.text();
        view = snap_;
      }
      if (display)
        bus_.publish(kCameraViewTopic, bus::wallNs(steadySeconds()), std::move(view),
                     bus::Delivery::kState);
      std::this_thread::sleep_until(next + std::chrono::milliseconds(200));
      next = std::chrono::steady_clock::now();
      continue;
    }
    if (failures > 0) log(LogLine::kInfo, "camera " + name_ + ": frames again");
    failures = 0;
    const double arrived = steadySeconds();
    if (!frame.steady_stamp) frame.stamp_s = arrived - frame.exposure_ms / 2000.0;
    // Late frames are used at their capture time (the filter carries their pose forward with
    // the odometry since); a frame older than one already used would pull the pose back, and
    // is shown but not used.
    const bool in_order = frame.stamp_s > last_stamp_;
    last_stamp_ = std::max(last_stamp_, frame.stamp_s);
    noteTiming(arrived, frame.stamp_s, in_order);
    // A frozen camera (a driver or a cable that repeats its last frame) shows an old pose as if
    // it were now: three identical frames in a row and its codes are no longer trusted.
    // (A replay shows a frame again after a seek or a step: that is not a frozen camera.)
    const uint64_t h = replay_ ? last_hash_ + 1 : frameHash(frame.image);
    repeats_ = h == last_hash_ ? repeats_ + 1 : 0;
    last_hash_ = h;
    const bool frozen = repeats_ >= 3;
    if (frozen != frozen_) {
      frozen_ = frozen;
      log(frozen ? LogLine::kError : LogLine::kInfo,
          "camera " + name_ +
              (frozen ? ": frozen (the same frame over and over): its codes are not trusted"
                      : ": live again"));
    }
    if (truth && role_ == CameraRole::kCeiling) {
      if (hooks_.truth) hooks_.truth(truth->pose);
      bus_.publish(bus::kGroundTruthTopic, bus::wallNs(truth->stamp_s),
                   bus::GroundTruth{truth->pose});
    }
    process(frame, show, in_order);
    const auto now = std::chrono::steady_clock::now();
    if (next < now || replay_) next = now;  // a replay's pace is the player's
    std::this_thread::sleep_until(next);
  }
}

// FNV-1a over the pixels, 8 bytes at a time (a 640×480 frame in about 0.05 ms).
uint64_t frameHash(const cv::Mat& m) {
  uint64_t h = 1469598103934665603ull;
  for (int y = 0; y < m.rows; ++y) {
    const uint8_t* p = m.ptr<uint8_t>(y);
    const size_t n = static_cast<size_t>(m.cols) * m.elemSize();
    size_t i = 0;
    for (; i + 8 <= n; i += 8) {
      uint64_t w;
      std::memcpy(&w, p + i, 8);
      h = (h ^ w) * 1099511628211ull;
    }
    for (; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
  }
  return h;
}

void CameraService::noteTiming(double arrived, double stamp, bool in_order) {
  lateness_.push_back({arrived, arrived - stamp});
  while (lateness_.size() > 1 && lateness_.front().first < arrived - 1.0) lateness_.pop_front();
  double worst = 0;
  for (const auto& l : lateness_) worst = std::max(worst, l.second);
  late_s_ = worst;
  noteLateness(arrived, arrived - stamp);
  if (!in_order) {
    ++out_of_order_;
    if (arrived - out_of_order_logged_ > 5) {
      out_of_order_logged_ = arrived;
      log(LogLine::kWarning, "camera " + name_ +
                                 ": frames out of order (one older than a frame already used): "
                                 "shown, not used for the pose (" +
                                 std::to_string(out_of_order_.load()) + " so far)");
    }
  }
}

void CameraService::noteLateness(double arrived, double late_s) {
  // The first late frame is told with its cause; while more come, one line every window sums
  // them up; a whole window without one says they are on time again. (One line per crossing of
  // the threshold made a pair of lines every few seconds on a machine near it.)
  const bool late = late_s > kLateWarnS;
  if (late && !late_logged_) {
    late_logged_ = true;
    late_window_start_ = arrived;
    late_in_window_ = 0;
    late_worst_in_window_ = 0;
    log(LogLine::kWarning,
        "camera " + name_ + ": frames arrive " + std::to_string(static_cast<int>(late_s * 1000)) +
            " ms after they were taken (the machine is busy, or the camera's driver queues "
            "frames): their poses are applied at the time they were taken");
    return;
  }
  if (!late_logged_) return;
  if (late) {
    ++late_in_window_;
    late_worst_in_window_ = std::max(late_worst_in_window_, late_s);
  }
  if (arrived - late_window_start_ < kLateWindowS) return;
  if (late_in_window_ == 0) {
    late_logged_ = false;
    log(LogLine::kInfo, "camera " + name_ + ": frames on time again");
  } else {
    log(LogLine::kWarning,
        "camera " + name_ + ": late frames: " + std::to_string(late_in_window_) + " in the last " +
            std::to_string(static_cast<int>(kLateWindowS)) + " s, worst " +
            std::to_string(static_cast<int>(late_worst_in_window_ * 1000)) + " ms");
  }
  late_window_start_ = arrived;
  late_in_window_ = 0;
  late_worst_in_window_ = 0;
}

void CameraService::process(const dev::CameraFrame& frame, bool display, bool for_pose) {
  cv::Mat gray;
  if (frame.image.channels() == 3)
    cv::cvtColor(frame.image, gray, cv::COLOR_BGR2GRAY);
  else
    gray = frame.image;
  const PipelineSettings::Taken set = settings_.take(display);
  const loc::CameraInfo info = this->info();
  const double t0 = steadySeconds();
  // The ceiling camera's codes give the pose: it reads every frame at full size.
  auto trace = std::make_shared<vision::PipelineTrace>(vision::runQrPipeline(
      gray, role_ == CameraRole::kCeiling ? vision::forPose(set.pipeline) : set.pipeline, display));
  // The frame, and what the pipeline made of it, on the bus (the recorder takes them there).
  const std::string camera = busName();
  const uint64_t stamp = bus::wallNs(frame.stamp_s);
  bus_.publish(bus::imageTopic(camera), stamp, bus::CameraFrame{camera, frame.image, info});
  bus_.publish(bus::codesTopic(camera), stamp,
               bus::DecodedCodes{camera, (steadySeconds() - t0) * 1000, trace->decoded, "console"});
  // A replay's filter runs on the recording's clock (its odometry's).
  const double t_frame = replay_ ? replay_ns_ * 1e-9 : frame.stamp_s;
  std::optional<loc::PoseEstimate> e;
  if (role_ == CameraRole::kCeiling && has_calibration_ && !frozen_ && for_pose &&
      !trace->decoded.empty()) {
    const std::vector<loc::CodeObservation> obs = loc::observationsFrom(trace->decoded);
    const std::shared_ptr<const loc::LandmarkMap> map = landmarks_ ? landmarks_() : nullptr;
    e = loc::poseFromCodesFull(obs, info, mount_, map.get(), set.pose);
    if (hooks_.ceiling_codes) hooks_.ceiling_codes(t_frame, obs, info, mount_);
    if (e->status) bus_.publish(bus::codePoseTopic(camera), stamp, bus::CodePose{camera, *e});
  }
  if (replay_ && role_ == CameraRole::kCeiling && hooks_.replayed)
    hooks_.replayed(replay_ns_, *trace, e ? &*e : nullptr, (steadySeconds() - t0) * 1000,
                    set.generation);
  if (e && hooks_.pose) hooks_.pose(t_frame, *e);
  std::optional<marker::MarkerResult> mk;
  if (frame.image.channels() == 3 && (display || role_ == CameraRole::kFront)) {
    mk = marker::findPinkBorder(frame.image,
                                hooks_.marker ? hooks_.marker() : marker::MarkerParams{});
    if (role_ == CameraRole::kFront && hooks_.front) hooks_.front(gray, *mk);
  }
  const double done = steadySeconds();
  CameraSnapshot view;
  {
    std::lock_guard<std::mutex> lk(mu_);
    last_gray_ = gray;
    const double fps = fpsOver(done_times_, done);
    if (!display) return;
    CameraSnapshot& s = snap_;
    s.seq = ++seq_;
    s.camera = name_;
    s.image = frame.image;
    s.gray = gray;
    s.trace = std::move(trace);
    s.pipeline_ms = (done - t0) * 1000;
    s.latency_ms = (done - frame.stamp_s) * 1000;
    s.marker = std::move(mk);
    auto keep = [](std::deque<double>& d, double v, double& med, double& mx) {
      d.push_back(v);
      if (d.size() > 300) d.pop_front();
      const std::vector<double> all(d.begin(), d.end());
      med = median(all);
      mx = percentile(all, 100);
    };
    keep(pipeline_ms_, s.pipeline_ms, s.pipeline_median_ms, s.pipeline_max_ms);
    keep(latency_ms_, s.latency_ms, s.latency_median_ms, s.latency_max_ms);
    s.fps = fps;
    s.error.clear();
    view = s;
  }
  // The window follows the displayed camera on the bus.
  bus_.publish(kCameraViewTopic, bus::wallNs(frame.stamp_s), std::move(view),
               bus::Delivery::kState);
}

}  // namespace waymark::console
