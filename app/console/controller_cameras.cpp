// The console controller, part 4: the cameras. Hardware cameras opened with their calibration,
// mount and V4L2 controls (and replaced while the console runs), the per-camera capture loop,
// and each frame through the pipeline, the ceiling localization and the wall mission.
#include <algorithm>
#include <cstring>

#include "bus/topics.h"
#include "console/controller_internal.h"

#include <chrono>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "common/stats.h"
#include "vision/pipeline_profile.h"

namespace waymark::console {

void ConsoleController::startCameras() {
  bool ceiling = false;
  for (const auto& ch : cameras_) ceiling = ceiling || (ch->role == CameraRole::kCeiling && ch->has_calibration);
  loc_.setHasCeilingCamera(ceiling);
  for (auto& ch : cameras_) {
    if (ch->running) continue;
    ch->running = true;
    CameraChannel* c = ch.get();
    ch->thread = std::thread([this, c] { cameraLoop(*c); });
  }
}

bool ConsoleController::setHardwareCameras(const CameraOptions& ceiling, const CameraOptions& front) {
  if (opt_.simulate) return false;
  for (auto& ch : cameras_) {
    ch->running = false;
    if (ch->thread.joinable()) ch->thread.join();
  }
  cameras_.clear();
  opt_.ceiling_camera = ceiling;
  opt_.front_camera = front;
  opt_.camera.clear();
  if (!ceiling.source.empty()) addHardwareCamera("ceiling", ceiling, CameraRole::kCeiling);
  if (!front.source.empty()) addHardwareCamera("front", front, CameraRole::kFront);
  if (selected_camera_ >= static_cast<int>(cameras_.size())) selected_camera_ = 0;
  startCameras();
  return true;
}

void ConsoleController::addHardwareCamera(const std::string& label, const CameraOptions& o, CameraRole role) {
  auto ch = std::make_unique<CameraChannel>();
  // The role and the file's own name: a full path would crowd the panels.
  ch->name = label + " " + o.source.substr(o.source.find_last_of('/') == std::string::npos ? 0 : o.source.find_last_of('/') + 1);
  ch->role = role;
  Status cst;
  dev::CameraControls controls;
  controls.fps = opt_.camera_fps;
  if (!o.controls.empty() && !(cst = dev::parseCameraControls(o.controls, controls))) {
    log(LogLine::kError, label + " camera: " + cst.text());
    return;
  }
  const bool device = o.source.find("/dev/") == 0 || std::isdigit(static_cast<unsigned char>(o.source[0]));
  ch->source = device ? dev::openVideoSource(o.source, cst, controls)
                      : dev::openImageFolder(o.source, cst, opt_.camera_fps);
  if (!ch->source) ch->source = dev::openVideoSource(o.source, cst, controls);
  if (!ch->source) {
    log(LogLine::kError, label + " camera " + o.source + ": " + cst.text());
    return;
  }
  if (!o.info_path.empty()) {
    const bool ist = loadFile(label + " camera info", o.info_path,
                              [&](const std::string& p) { return loc::loadCameraInfo(p, ch->info); });
    const Status mst = parseMount(o.mount, ch->mount);
    ch->has_calibration = ist && mst;
    if (!mst) log(LogLine::kError, label + " camera mount: " + mst.text());
    // A camera of no stated role: upward (optical axis within 30° of vertical) localizes from
    // the ceiling.
    if (role == CameraRole::kGeneric && ch->has_calibration &&
        ch->mount.transform().linear()(2, 2) > std::cos(M_PI / 6))
      ch->role = CameraRole::kCeiling;
  } else if (role == CameraRole::kCeiling) {
    log(LogLine::kWarning, label + " camera has no calibration (--ceiling-camera-info): it cannot localize");
  }
  dev::FrameSource* src = ch->source.get();
  ch->grab = [src](dev::CameraFrame& out, std::optional<TruthAt>&) { return src->read(out); };
  log(LogLine::kInfo, label + " camera: " + src->describe());
  for (const auto& r : src->controlReport().refused) log(LogLine::kWarning, label + " camera refused: " + r);
  cameras_.push_back(std::move(ch));
}

// ---------------------------------------------------------------------------------------------
// Cameras

std::vector<std::string> ConsoleController::cameraNames() const {
  std::vector<std::string> n;
  for (const auto& c : cameras_) n.push_back(c->name);
  return n;
}

void ConsoleController::selectCamera(int index) {
  if (index >= 0 && index < static_cast<int>(cameras_.size())) selected_camera_ = index;
}

std::vector<ConsoleController::CameraStatus> ConsoleController::cameraStatus() const {
  std::vector<CameraStatus> out;
  const bool mission = missionActive();
  for (const auto& c : cameras_) {
    CameraStatus s;
    s.frozen = c->frozen;
    s.late_ms = c->late_s * 1000;
    s.out_of_order = c->out_of_order;
    s.idle = c->role != CameraRole::kCeiling && !mission && !recording_ &&
             static_cast<int>(out.size()) != selected_camera_;
    s.name = c->name;
    s.role = c->role == CameraRole::kCeiling ? "ceiling" : c->role == CameraRole::kFront ? "front" : "camera";
    s.calibrated = c->has_calibration;
    if (c->source) {
      const auto rep = c->source->controlReport();
      for (const auto& x : rep.applied) s.applied += (s.applied.empty() ? "" : ", ") + x;
      for (const auto& x : rep.refused) s.refused += (s.refused.empty() ? "" : "; ") + x;
    }
    std::lock_guard<std::mutex> lk(c->mu);
    s.fps = c->snap.fps;
    s.error = c->snap.error;
    out.push_back(s);
  }
  return out;
}

CameraSnapshot ConsoleController::camera() const {
  const int i = selected_camera_;
  if (i >= static_cast<int>(cameras_.size())) return {};
  std::lock_guard<std::mutex> lk(cameras_[i]->mu);
  return cameras_[i]->snap;
}

cv::Mat ConsoleController::latestGray() const {
  const int i = selected_camera_;
  if (i >= static_cast<int>(cameras_.size())) return {};
  std::lock_guard<std::mutex> lk(cameras_[i]->mu);
  return cameras_[i]->last_gray.clone();
}

std::optional<loc::CameraInfo> ConsoleController::simulatedCameraInfo() const {
  const int i = selected_camera_;
  if (!sim_.running() || i >= static_cast<int>(cameras_.size())) return std::nullopt;
  return cameras_[i]->info;
}

vision::QrPipelineParams ConsoleController::params() const {
  std::lock_guard<std::mutex> lk(params_mu_);
  return params_;
}

void ConsoleController::setParams(const vision::QrPipelineParams& p) {
  {
    std::lock_guard<std::mutex> lk(params_mu_);
    params_ = p;
    ++params_gen_;
  }
  bus::ParameterChange c{"pipeline", {}, {}};
  for (const auto& row : vision::pipelineParamTable()) {
    c.names.push_back(row.group + "." + row.spec.info.key);
    c.values.push_back(row.spec.get(p));
  }
  bus_.publish(bus::kParametersTopic, bus::wallNs(steadySeconds()), std::move(c), bus::Delivery::kReliable);
}

ConsoleController::LocNavTuning ConsoleController::locNavTuning() const {
  LocNavTuning t;
  {
    std::lock_guard<std::mutex> lk(params_mu_);
    t.pose = pose_params_;
  }
  t.filter = loc_.filterParams();
  t.nav = nav_.params();
  return t;
}

void ConsoleController::setLocNavTuning(const LocNavTuning& t) {
  {
    std::lock_guard<std::mutex> lk(params_mu_);
    pose_params_ = t.pose;
    ++params_gen_;  // a replay's score starts again: the poses may differ
  }
  loc_.setFilterParams(t.filter);
  nav_.setParams(t.nav);
  const uint64_t now = bus::wallNs(steadySeconds());
  bus::ParameterChange loc{"localization", {}, {}}, nav{"navigation", {}, {}};
  loc.add(loc::poseParamGroup(), t.pose).add(loc::poseFilterParamGroup(), t.filter);
  nav.add(map::gridParamGroup(), t.nav.grid).add(map::costmapParamGroup(), t.nav.costmap);
  nav.add(plan::plannerParamGroup(), t.nav.planner).add(plan::dwaParamGroup(), t.nav.dwa);
  bus_.publish(bus::kParametersTopic, now, std::move(loc), bus::Delivery::kReliable);
  bus_.publish(bus::kParametersTopic, now, std::move(nav), bus::Delivery::kReliable);
}

vision::QrPipelineParams ConsoleController::lastFrameParams() const {
  std::lock_guard<std::mutex> lk(params_mu_);
  return last_frame_params_;
}

void ConsoleController::cameraLoop(CameraChannel& ch) {
  const auto period = std::chrono::microseconds(1000000 / std::max(1, opt_.camera_fps));
  auto next = std::chrono::steady_clock::now();
  int failures = 0;
  while (ch.running) {
    next += period;
    bool display = false;
    for (size_t k = 0; k < cameras_.size(); ++k)
      if (cameras_[k].get() == &ch) display = static_cast<int>(k) == selected_camera_;
    // A paused display still localizes (the ceiling camera) but does not replace the frame.
    const bool stepping = display && paused_ && step_requests_ > 0;
    if (stepping) --step_requests_;
    const bool show = display && (!paused_ || stepping);
    const bool mission_frame = ch.role == CameraRole::kFront && missionActive();
    if (ch.role != CameraRole::kCeiling && !show && !mission_frame && !recording_) {
      std::this_thread::sleep_until(next);
      continue;
    }
    dev::CameraFrame frame;
    std::optional<TruthAt> truth;
    const Status st = ch.grab(frame, truth);
    if (st && frame.image.empty()) {  // a replay that played nothing meanwhile
      next = std::chrono::steady_clock::now();
      continue;
    }
    if (!st) {
      if (failures++ % 30 == 0) log(LogLine::kError, "camera " + ch.name + ": " + st.text());
      std::lock_guard<std::mutex> lk(ch.mu);
      ch.snap.error = st.text();
      std::this_thread::sleep_until(next + std::chrono::milliseconds(200));
      next = std::chrono::steady_clock::now();
      continue;
    }
    if (failures > 0) log(LogLine::kInfo, "camera " + ch.name + ": frames again");
    failures = 0;
    const double arrived = steadySeconds();
    if (!frame.steady_stamp) frame.stamp_s = arrived - frame.exposure_ms / 2000.0;
    // Late frames are used at their capture time (the filter carries their pose forward with
    // the odometry since); a frame older than one already used would pull the pose back, and
    // is shown but not used.
    const bool in_order = frame.stamp_s > ch.last_stamp;
    ch.last_stamp = std::max(ch.last_stamp, frame.stamp_s);
    noteTiming(ch, arrived, frame.stamp_s, in_order);
    // A frozen camera (a driver or a cable that repeats its last frame) shows an old pose as if
    // it were now: three identical frames in a row and its codes are no longer trusted.
    // (A replay shows a frame again after a seek or a step: that is not a frozen camera.)
    const uint64_t h = replaying() ? ch.last_hash + 1 : frameHash(frame.image);
    ch.repeats = h == ch.last_hash ? ch.repeats + 1 : 0;
    ch.last_hash = h;
    const bool frozen = ch.repeats >= 3;
    if (frozen != ch.frozen) {
      ch.frozen = frozen;
      log(frozen ? LogLine::kError : LogLine::kInfo,
          "camera " + ch.name + (frozen ? ": frozen (the same frame over and over): its codes are not trusted"
                                        : ": live again"));
    }
    if (truth && ch.role == CameraRole::kCeiling) {
      loc_.setTruth(truth->pose);
      bus_.publish(bus::kGroundTruthTopic, bus::wallNs(truth->stamp_s), bus::GroundTruth{truth->pose});
    }
    processFrame(ch, frame, show, in_order);
    const auto now = std::chrono::steady_clock::now();
    if (next < now || replaying()) next = now;  // a replay's pace is the player's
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

void ConsoleController::setSimCameraFault(CameraRole role, int fault) {
  for (auto& c : cameras_)
    if (c->role == role && !c->source) c->sim_fault = fault;
  static const char* what[] = {"working again", "frozen", "disconnected", "late (every frame 300 ms after it was taken)",
                               "delivering frames out of order"};
  log(LogLine::kWarning, std::string("simulator: ") + (role == CameraRole::kCeiling ? "ceiling" : "front") +
                             " camera " + what[std::clamp(fault, 0, 4)]);
}

void ConsoleController::noteTiming(CameraChannel& ch, double arrived, double stamp, bool in_order) {
  ch.lateness.push_back({arrived, arrived - stamp});
  while (ch.lateness.size() > 1 && ch.lateness.front().first < arrived - 1.0) ch.lateness.pop_front();
  double worst = 0;
  for (const auto& l : ch.lateness) worst = std::max(worst, l.second);
  ch.late_s = worst;
  if (worst > kLateWarnS && !ch.late_logged) {
    ch.late_logged = true;
    log(LogLine::kWarning, "camera " + ch.name + ": frames arrive " + std::to_string(static_cast<int>(worst * 1000)) +
                               " ms after they were taken: their poses are applied at the time they were taken");
  } else if (worst < kLateWarnS / 2 && ch.late_logged) {
    ch.late_logged = false;
    log(LogLine::kInfo, "camera " + ch.name + ": frames on time again");
  }
  if (!in_order) {
    ++ch.out_of_order;
    if (arrived - ch.out_of_order_logged > 5) {
      ch.out_of_order_logged = arrived;
      log(LogLine::kWarning, "camera " + ch.name + ": frames out of order (one older than a frame already used): "
                                 "shown, not used for the pose (" + std::to_string(ch.out_of_order.load()) + " so far)");
    }
  }
}

void ConsoleController::processFrame(CameraChannel& ch, const dev::CameraFrame& frame, bool display, bool for_pose) {
  cv::Mat gray;
  if (frame.image.channels() == 3) cv::cvtColor(frame.image, gray, cv::COLOR_BGR2GRAY);
  else gray = frame.image;
  vision::QrPipelineParams p;
  loc::PoseParams pp;
  uint64_t gen;  // the settings' generation, for a replay's score
  {
    std::lock_guard<std::mutex> lk(params_mu_);
    p = params_;
    pp = pose_params_;
    gen = params_gen_;
    if (display) last_frame_params_ = p;
  }
  const double t0 = steadySeconds();
  auto trace = std::make_shared<vision::PipelineTrace>(vision::runQrPipeline(gray, p, display));
  // The frame, and what the pipeline made of it, on the bus (the recorder takes them there).
  const std::string camera = busName(ch);
  const uint64_t stamp = bus::wallNs(frame.stamp_s);
  bus_.publish(bus::imageTopic(camera), stamp, bus::CameraFrame{camera, frame.image, ch.info});
  bus_.publish(bus::codesTopic(camera), stamp,
               bus::DecodedCodes{camera, (steadySeconds() - t0) * 1000, trace->decoded, "console"});
  if (ch.role == CameraRole::kCeiling && ch.has_calibration && !ch.frozen && for_pose && !trace->decoded.empty()) {
    const auto obs = loc::observationsFrom(trace->decoded);
    const loc::PoseEstimate e = loc::poseFromCodesFull(obs, ch.info, ch.mount, &loc_.landmarks(), pp);
    if (e.status) bus_.publish(bus::codePoseTopic(camera), stamp, bus::CodePose{camera, e});
    if (replaying()) scoreReplayFrame(ch, *trace, &e, (steadySeconds() - t0) * 1000, gen);
    // A replay's filter runs on the recording's clock (its odometry's).
    loc_.measurement(replaying() ? ch.replay_ns * 1e-9 : frame.stamp_s, e);
  }
  else if (replaying()) scoreReplayFrame(ch, *trace, nullptr, (steadySeconds() - t0) * 1000, gen);
  std::optional<marker::MarkerResult> mk;
  if (frame.image.channels() == 3 && (display || ch.role == CameraRole::kFront)) {
    mk = marker::findPinkBorder(frame.image, mission_.tuning().marker);
    if (ch.role == CameraRole::kFront) mission_.tick(gray, *mk);
  }
  const double done = steadySeconds();
  std::lock_guard<std::mutex> lk(ch.mu);
  ch.last_gray = gray;
  const double fps = fpsOver(ch.done_times, done);
  if (!display) return;
  CameraSnapshot& s = ch.snap;
  s.seq = ++ch.seq;
  s.camera = ch.name;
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
  keep(ch.pipeline_ms, s.pipeline_ms, s.pipeline_median_ms, s.pipeline_max_ms);
  keep(ch.latency_ms, s.latency_ms, s.latency_median_ms, s.latency_max_ms);
  s.fps = fps;
  s.error.clear();
}


}  // namespace waymark::console
