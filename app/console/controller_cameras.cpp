// The console controller, part 4: the cameras, a camera-and-pipeline service each
// (camera_service.h). Hardware cameras opened with their calibration, mount and V4L2 controls (and
// replaced while the console runs); what the services hand the rest of the console (the pose to
// localization, forward frames to the mission, replayed frames to the score); the settings every
// camera's frames are processed with.
#include <algorithm>
#include <cmath>

#include "bus/topics.h"
#include "common/stats.h"
#include "console/controller_internal.h"
#include "vision/pipeline_profile.h"

namespace waymark::console {

CameraService& ConsoleController::addCamera(const std::string& name, CameraRole role) {
  cameras_.push_back(std::make_unique<CameraService>(bus_, settings_, name, role));
  cameras_.back()->setLandmarks(&loc_.landmarks());
  return *cameras_.back();
}

void ConsoleController::startCameras() {
  bool ceiling = false;
  for (const auto& c : cameras_) ceiling = ceiling || (c->role() == CameraRole::kCeiling && c->calibrated());
  loc_.setHasCeilingCamera(ceiling);
  for (size_t k = 0; k < cameras_.size(); ++k) {
    CameraService& c = *cameras_[k];
    c.setDisplayed(static_cast<int>(k) == selected_camera_);
    c.setPaused(paused_);
    if (c.running()) continue;
    CameraService::Hooks h;
    h.log = [this](LogLine::Level l, const std::string& text) { log(l, text); };
    // A forward camera not shown runs for a mission and for a recording.
    h.wanted = [this, &c] { return recording_ || (c.role() == CameraRole::kFront && missionActive()); };
    h.truth = [this](const loc::Pose2D& p) { loc_.setTruth(p); };
    h.pose = [this](double t, const loc::PoseEstimate& e) { loc_.measurement(t, e); };
    h.front = [this](const cv::Mat& gray, const marker::MarkerResult& m) { mission_.tick(gray, m); };
    h.marker = [this] { return mission_.tuning().marker; };
    // A replayed frame is scored (nothing is scored without a replay).
    h.replayed = [this](uint64_t ns, const vision::PipelineTrace& t, const loc::PoseEstimate* e, double ms,
                        uint64_t gen) { scoreReplayFrame(ns, t, e, ms, gen); };
    c.start(std::move(h), opt_.camera_fps);
  }
}

bool ConsoleController::setHardwareCameras(const CameraOptions& ceiling, const CameraOptions& front) {
  if (opt_.simulate) return false;
  for (auto& c : cameras_) c->stop();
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
  Status cst;
  dev::CameraControls controls;
  controls.fps = opt_.camera_fps;
  if (!o.controls.empty() && !(cst = dev::parseCameraControls(o.controls, controls))) {
    log(LogLine::kError, label + " camera: " + cst.text());
    return;
  }
  const bool device = o.source.find("/dev/") == 0 || std::isdigit(static_cast<unsigned char>(o.source[0]));
  std::unique_ptr<dev::FrameSource> source = device ? dev::openVideoSource(o.source, cst, controls)
                                                    : dev::openImageFolder(o.source, cst, opt_.camera_fps);
  if (!source) source = dev::openVideoSource(o.source, cst, controls);
  if (!source) {
    log(LogLine::kError, label + " camera " + o.source + ": " + cst.text());
    return;
  }
  loc::CameraInfo info;
  loc::Mount mount;
  bool calibrated = false;
  if (!o.info_path.empty()) {
    const bool ist = loadFile(label + " camera info", o.info_path,
                              [&](const std::string& p) { return loc::loadCameraInfo(p, info); });
    const Status mst = parseMount(o.mount, mount);
    if (!mst) log(LogLine::kError, label + " camera mount: " + mst.text());
    calibrated = ist && mst;
    // A camera of no stated role: upward (optical axis within 30° of vertical) localizes from
    // the ceiling.
    if (role == CameraRole::kGeneric && calibrated && mount.transform().linear()(2, 2) > std::cos(M_PI / 6))
      role = CameraRole::kCeiling;
  } else if (role == CameraRole::kCeiling) {
    log(LogLine::kWarning, label + " camera has no calibration (--ceiling-camera-info): it cannot localize");
  }
  // The role and the file's own name: a full path would crowd the panels.
  const size_t slash = o.source.find_last_of('/');
  CameraService& c = addCamera(label + " " + o.source.substr(slash == std::string::npos ? 0 : slash + 1), role);
  if (calibrated) c.setCalibration(info, mount);
  c.setSource(std::move(source));
  log(LogLine::kInfo, label + " camera: " + c.source()->describe());
  for (const auto& r : c.source()->controlReport().refused) log(LogLine::kWarning, label + " camera refused: " + r);
}

// ---------------------------------------------------------------------------------------------
// Cameras

std::vector<std::string> ConsoleController::cameraNames() const {
  std::vector<std::string> n;
  for (const auto& c : cameras_) n.push_back(c->name());
  return n;
}

void ConsoleController::selectCamera(int index) {
  if (index < 0 || index >= static_cast<int>(cameras_.size())) return;
  selected_camera_ = index;
  for (size_t k = 0; k < cameras_.size(); ++k) cameras_[k]->setDisplayed(static_cast<int>(k) == index);
}

void ConsoleController::setPaused(bool paused) {
  paused_ = paused;
  for (auto& c : cameras_) c->setPaused(paused);
}

void ConsoleController::stepOnce() {
  const int i = selected_camera_;
  if (i < static_cast<int>(cameras_.size())) cameras_[i]->step();
}

std::vector<ConsoleController::CameraStatus> ConsoleController::cameraStatus() const {
  std::vector<CameraStatus> out;
  const bool mission = missionActive();
  for (const auto& c : cameras_) {
    CameraStatus s = c->status();
    s.idle = c->role() != CameraRole::kCeiling && !mission && !recording_ &&
             static_cast<int>(out.size()) != selected_camera_;
    out.push_back(s);
  }
  return out;
}

std::vector<std::string> ConsoleController::cameraBusNames() const {
  std::vector<std::string> n;
  for (const auto& c : cameras_) n.push_back(c->busName());
  return n;
}

void ConsoleController::setCameraStreamed(const std::string& bus_name, bool on) {
  for (auto& c : cameras_)
    if (c->busName() == bus_name) c->setStreamed(on);
}

CameraSnapshot ConsoleController::camera() const {
  const int i = selected_camera_;
  return i < static_cast<int>(cameras_.size()) ? cameras_[i]->snapshot() : CameraSnapshot{};
}

cv::Mat ConsoleController::latestGray() const {
  const int i = selected_camera_;
  return i < static_cast<int>(cameras_.size()) ? cameras_[i]->latestGray() : cv::Mat{};
}

std::optional<loc::CameraInfo> ConsoleController::simulatedCameraInfo() const {
  const int i = selected_camera_;
  if (!sim_.running() || i >= static_cast<int>(cameras_.size())) return std::nullopt;
  return cameras_[i]->info();
}

vision::QrPipelineParams ConsoleController::params() const { return settings_.pipeline(); }

void ConsoleController::setParams(const vision::QrPipelineParams& p) {
  settings_.setPipeline(p);
  bus::ParameterChange c{"pipeline", {}, {}};
  for (const auto& row : vision::pipelineParamTable()) {
    c.names.push_back(row.group + "." + row.spec.info.key);
    c.values.push_back(row.spec.get(p));
  }
  bus_.publish(bus::kParametersTopic, bus::wallNs(steadySeconds()), std::move(c), bus::Delivery::kReliable);
  robot_->parametersChanged();
}

ConsoleController::LocNavTuning ConsoleController::locNavTuning() const {
  LocNavTuning t;
  t.pose = settings_.pose();
  t.filter = loc_.filterParams();
  t.nav = nav_.params();
  return t;
}

void ConsoleController::setLocNavTuning(const LocNavTuning& t) {
  settings_.setPose(t.pose);
  loc_.setFilterParams(t.filter);
  nav_.setParams(t.nav);
  const uint64_t now = bus::wallNs(steadySeconds());
  bus::ParameterChange loc{"localization", {}, {}}, nav{"navigation", {}, {}};
  loc.add(loc::poseParamGroup(), t.pose).add(loc::poseFilterParamGroup(), t.filter);
  nav.add(map::gridParamGroup(), t.nav.grid).add(map::costmapParamGroup(), t.nav.costmap);
  nav.add(plan::plannerParamGroup(), t.nav.planner).add(plan::dwaParamGroup(), t.nav.dwa);
  bus_.publish(bus::kParametersTopic, now, std::move(loc), bus::Delivery::kReliable);
  bus_.publish(bus::kParametersTopic, now, std::move(nav), bus::Delivery::kReliable);
  robot_->parametersChanged();
}

vision::QrPipelineParams ConsoleController::lastFrameParams() const { return settings_.lastFrameParams(); }

void ConsoleController::setSimCameraFault(CameraRole role, int fault) {
  for (auto& c : cameras_)
    if (c->role() == role && !c->source()) c->setSimFault(fault);
  static const char* what[] = {"working again", "frozen", "disconnected", "late (every frame 300 ms after it was taken)",
                               "delivering frames out of order"};
  log(LogLine::kWarning, std::string("simulator: ") + (role == CameraRole::kCeiling ? "ceiling" : "front") +
                             " camera " + what[std::clamp(fault, 0, 4)]);
}

}  // namespace waymark::console
