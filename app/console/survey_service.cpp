#include "console/survey_service.h"

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "common/stats.h"

namespace waymark::console {

SurveyService::SurveyService(Localization& loc,
                             std::function<void(LogLine::Level, const std::string&)> log)
    : loc_(loc), log_(std::move(log)) {
  thread_ = std::thread([this] { run(); });
}

SurveyService::~SurveyService() {
  {
    std::lock_guard<std::mutex> lk(mu_);
    quit_ = true;
  }
  cv_.notify_all();
  thread_.join();
}

void SurveyService::start() {
  std::lock_guard<std::mutex> lk(mu_);
  active_ = true;
  frames_.clear();
  code_frames_ = 0;
  last_odometry_t_ = -1e300;
  no_odometry_ = 0;
  params_ = survey::SurveyParams{};
  anchor_.clear();
  result_.reset();
  solved_at_ = -1;
  solved_frames_ = 0;
  ++generation_;
}

void SurveyService::stop() {
  std::lock_guard<std::mutex> lk(mu_);
  active_ = false;
  dirty_ = true;  // one last solve with every frame
  cv_.notify_all();
}

bool SurveyService::active() const {
  std::lock_guard<std::mutex> lk(mu_);
  return active_;
}

void SurveyService::frame(double t, const std::vector<loc::CodeObservation>& codes,
                          const loc::CameraInfo& cam, const loc::Mount& mount,
                          double ceiling_height_m) {
  {
    // Ten frames a second at most: the others (a camera at 30 fps) are not worked on.
    std::lock_guard<std::mutex> lk(mu_);
    if (!active_ || (code_frames_ > 0 && t - last_code_t_ < 0.1)) return;
  }
  const std::shared_ptr<const loc::LandmarkMap> map = loc_.landmarkMap();
  survey::Frame f;
  f.t = t;
  f.codes = survey::sightingsFrom(codes, cam, mount, ceiling_height_m, map.get());
  if (f.codes.empty()) return;  // a frame without codes adds nothing the odometry does not
  const bool have_odom = loc_.odometryAt(t, f.odom);
  std::lock_guard<std::mutex> lk(mu_);
  if (!active_) return;
  if (!have_odom) {
    ++no_odometry_;
    return;
  }
  if (code_frames_ > 0 && t - last_code_t_ < 0.1) return;  // another camera thread came first
  if (code_frames_ == 0) {
    // The frame: the first code seen, where the map puts it (else where its payload does).
    const survey::Sighting& s = f.codes.front();
    if (const loc::Landmark* l = map->find(s.id)) {
      params_.anchors = {{s.id, {l->x, l->y, l->yaw_rad}}};
      anchor_ = "code " + std::to_string(s.id) + ", where the map puts it";
    } else {
      anchor_ = "code " + std::to_string(s.id) +
                (s.payload ? ", where its payload puts it" : ", at the origin");
    }
  }
  frames_.push_back(std::move(f));
  ++code_frames_;
  last_code_t_ = t;
  dirty_ = true;
}

void SurveyService::odometry(double t, const loc::Pose2D& odom) {
  std::lock_guard<std::mutex> lk(mu_);
  if (!active_ || t - last_odometry_t_ < 0.1) return;
  last_odometry_t_ = t;
  frames_.push_back({t, odom, {}});
}

void SurveyService::run() {
  std::unique_lock<std::mutex> lk(mu_);
  while (!quit_) {
    cv_.wait_for(lk, std::chrono::seconds(2));
    if (quit_) break;
    if (!dirty_ || frames_.empty()) continue;
    dirty_ = false;
    std::vector<survey::Frame> frames = frames_;
    const size_t n = frames.size();
    const survey::SurveyParams params = params_;
    const uint64_t gen = generation_;
    lk.unlock();
    // The codes' frames come after their exposure (the pipeline's time): in time order.
    std::stable_sort(frames.begin(), frames.end(),
                     [](const survey::Frame& a, const survey::Frame& b) { return a.t < b.t; });
    survey::SurveyResult r = survey::solveSurvey(frames, params);
    lk.lock();
    if (gen != generation_) continue;
    if (!r.status && log_) log_(LogLine::kWarning, "survey: " + r.status.message());
    result_ = std::move(r);
    solved_at_ = steadySeconds();
    solved_frames_ = n;
  }
}

SurveyService::View SurveyService::view() const {
  std::lock_guard<std::mutex> lk(mu_);
  View v;
  v.active = active_;
  v.frames = code_frames_;
  v.frames_without_odometry = no_odometry_;
  v.span_s = frames_.empty()
                 ? 0
                 : std::max(0.0, std::max(last_odometry_t_, last_code_t_) - frames_.front().t);
  v.solved_ago_s = solved_at_ < 0 ? -1 : steadySeconds() - solved_at_;
  v.result = result_;
  v.settled = !active_ && result_ && solved_frames_ == frames_.size();
  v.anchor = anchor_;
  return v;
}

Status SurveyService::save(const std::string& path) const {
  std::lock_guard<std::mutex> lk(mu_);
  if (!result_ || !result_->status)
    return {StatusCode::kNotFound, "no survey to save yet: drive under the codes", "survey"};
  const Status st = result_->map().save(path);
  if (st && log_)
    log_(LogLine::kInfo, "survey: the map of " + std::to_string(result_->codes.size()) +
                             " codes written to " + path);
  return st;
}

Status SurveyService::use() {
  loc::LandmarkMap m;
  {
    std::lock_guard<std::mutex> lk(mu_);
    if (!result_ || !result_->status)
      return {StatusCode::kNotFound, "no survey to use yet: drive under the codes", "survey"};
    m = result_->map();
  }
  loc_.useLandmarks(m);
  if (log_)
    log_(LogLine::kInfo, "survey: localization runs on the surveyed map (" +
                             std::to_string(m.all().size()) + " codes) from now on");
  return Status::ok();
}

}  // namespace waymark::console
