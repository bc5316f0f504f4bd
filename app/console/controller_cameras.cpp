// The console controller, part 4: the cameras, a camera-and-pipeline service each
// (camera_service.h). Hardware cameras opened with their calibration, mount and V4L2 controls (and
// replaced while the console runs); what the services hand the rest of the console (the pose to
// localization, forward frames to the mission, replayed frames to the score). The window picks
// among them through the camera deck (camera_deck.h).
#include <algorithm>
#include <cmath>

#include "bus/topics.h"
#include "common/stats.h"
#include "console/controller_internal.h"
#include "vision/pipeline_profile.h"

namespace waymark::console {

CameraService& ConsoleController::addCamera(const std::string& name, CameraRole role) {
  cameras_.push_back(std::make_unique<CameraService>(bus_, settings_, name, role));
  cameras_.back()->setLandmarks([this] { return loc_.landmarkMap(); });
  return *cameras_.back();
}

void ConsoleController::startCameras() {
  bool ceiling = false;
  for (const auto& c : cameras_)
    ceiling = ceiling || (c->role() == CameraRole::kCeiling && c->calibrated());
  loc_.setHasCeilingCamera(ceiling);
  loc_.freezeLandmarks();
  for (size_t k = 0; k < cameras_.size(); ++k) {
    CameraService& c = *cameras_[k];
    c.setDisplayed(static_cast<int>(k) == deck_->selectedCamera());
    c.setPaused(deck_->paused());
    if (c.running()) continue;
    CameraService::Hooks h;
    h.log = [this](LogLine::Level l, const std::string& text) { log(l, text); };
    // A forward camera not shown runs for a mission and for a recording.
    h.wanted = [this, &c] {
      return recorder_->active() || (c.role() == CameraRole::kFront && missionActive());
    };
    h.truth = [this](const loc::Pose2D& p) { loc_.setTruth(p); };
    h.pose = [this](double t, const loc::PoseEstimate& e) { loc_.measurement(t, e); };
    h.ceiling_codes = [this](double t, const std::vector<loc::CodeObservation>& codes,
                             const loc::CameraInfo& info, const loc::Mount& mount) {
      survey_->frame(t, codes, info, mount, opt_.ceiling_height_m);
    };
    h.front = [this](const cv::Mat& gray, const marker::MarkerResult& m) {
      mission_.tick(gray, m);
    };
    h.marker = [this] { return mission_.tuning().marker; };
    // A replayed frame is scored (nothing is scored without a replay).
    h.replayed = [this](uint64_t ns, const vision::PipelineTrace& t, const loc::PoseEstimate* e,
                        double ms, uint64_t gen) { scoreReplayFrame(ns, t, e, ms, gen); };
    c.start(std::move(h), opt_.camera_fps);
  }
}

bool ConsoleController::replaceHardwareCameras(const CameraOptions& ceiling,
                                               const CameraOptions& front) {
  if (opt_.simulate) return false;
  for (auto& c : cameras_) c->stop();
  cameras_.clear();
  opt_.ceiling_camera = ceiling;
  opt_.front_camera = front;
  opt_.camera.clear();
  if (!ceiling.source.empty()) addHardwareCamera("ceiling", ceiling, CameraRole::kCeiling);
  if (!front.source.empty()) addHardwareCamera("front", front, CameraRole::kFront);
  return true;
}

void ConsoleController::addHardwareCamera(const std::string& label, const CameraOptions& o,
                                          CameraRole role) {
  Status cst;
  dev::CameraControls controls;
  controls.fps = opt_.camera_fps;
  if (!o.controls.empty() && !(cst = dev::parseCameraControls(o.controls, controls))) {
    log(LogLine::kError, label + " camera: " + cst.text());
    return;
  }
  const bool device =
      o.source.find("/dev/") == 0 || std::isdigit(static_cast<unsigned char>(o.source[0]));
  std::unique_ptr<dev::FrameSource> source =
      device ? dev::openVideoSource(o.source, cst, controls)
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
    if (role == CameraRole::kGeneric && calibrated &&
        mount.transform().linear()(2, 2) > std::cos(M_PI / 6))
      role = CameraRole::kCeiling;
  } else if (role == CameraRole::kCeiling) {
    log(LogLine::kWarning,
        label + " camera has no calibration (--ceiling-camera-info): it cannot localize");
  }
  // The role and the file's own name: a full path would crowd the panels.
  const size_t slash = o.source.find_last_of('/');
  CameraService& c =
      addCamera(label + " " + o.source.substr(slash == std::string::npos ? 0 : slash + 1), role);
  if (calibrated) c.setCalibration(info, mount);
  c.setSource(std::move(source));
  log(LogLine::kInfo, label + " camera: " + c.source()->describe());
  for (const auto& r : c.source()->controlReport().refused)
    log(LogLine::kWarning, label + " camera refused: " + r);
}

}  // namespace waymark::console
