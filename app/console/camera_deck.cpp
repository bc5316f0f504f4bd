// The camera deck (camera_deck.h).
#include "console/camera_deck.h"

namespace waymark::console {

std::vector<std::string> CameraDeck::cameraNames() const {
  std::vector<std::string> n;
  for (const auto& c : cameras_) n.push_back(c->name());
  return n;
}

void CameraDeck::selectCamera(int index) {
  if (index < 0 || index >= static_cast<int>(cameras_.size())) return;
  selected_ = index;
  for (size_t k = 0; k < cameras_.size(); ++k)
    cameras_[k]->setDisplayed(static_cast<int>(k) == index);
}

void CameraDeck::setPaused(bool paused) {
  paused_ = paused;
  for (auto& c : cameras_) c->setPaused(paused);
}

void CameraDeck::stepOnce() {
  const int i = selected_;
  if (i < static_cast<int>(cameras_.size())) cameras_[i]->step();
}

std::vector<CameraStatus> CameraDeck::cameraStatus() const {
  std::vector<CameraStatus> out;
  const bool busy = hooks_.busy();
  for (const auto& c : cameras_) {
    CameraStatus s = c->status();
    s.idle =
        c->role() != CameraRole::kCeiling && !busy && static_cast<int>(out.size()) != selected_;
    out.push_back(s);
  }
  return out;
}

std::vector<std::string> CameraDeck::cameraBusNames() const {
  std::vector<std::string> n;
  for (const auto& c : cameras_) n.push_back(c->busName());
  return n;
}

void CameraDeck::setCameraStreamed(const std::string& bus_name, bool on) {
  for (auto& c : cameras_)
    if (c->busName() == bus_name) c->setStreamed(on);
}

bool CameraDeck::setHardwareCameras(const CameraOptions& ceiling, const CameraOptions& front) {
  if (!hooks_.replace(ceiling, front)) return false;
  if (selected_ >= static_cast<int>(cameras_.size())) selected_ = 0;
  hooks_.start();
  return true;
}

CameraSnapshot CameraDeck::camera() const {
  const int i = selected_;
  return i < static_cast<int>(cameras_.size()) ? cameras_[i]->snapshot() : CameraSnapshot{};
}

cv::Mat CameraDeck::latestGray() const {
  const int i = selected_;
  return i < static_cast<int>(cameras_.size()) ? cameras_[i]->latestGray() : cv::Mat{};
}

std::optional<loc::CameraInfo> CameraDeck::simulatedCameraInfo() const {
  const int i = selected_;
  if (!sim_.running() || i >= static_cast<int>(cameras_.size())) return std::nullopt;
  return cameras_[i]->info();
}

}  // namespace waymark::console
