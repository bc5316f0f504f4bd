// A simulated camera as a FrameSource: each read() renders the next frame of one of the
// simulation's cameras (the caller keeps the simulation stepping); exposure control acts on the
// rendered brightness like a real sensor's.
#pragma once

#include <functional>

#include "camera/capture.h"
#include "sim/simulation.h"

namespace waymark::sim {

class SimCameraSource : public dev::FrameSource {
 public:
  /// `render` produces a frame (on whatever thread owns the simulation).
  SimCameraSource(CameraSim& camera, std::function<SimFrame()> render, std::string name)
      : camera_(camera), render_(std::move(render)), name_(std::move(name)) {}
  Status read(dev::CameraFrame& out) override {
    SimFrame f = render_();
    out.image = f.image;
    out.stamp_s = f.stamp_s;
    out.seq = seq_++;
    out.exposure_ms = f.exposure_ms;
    last_ = f;
    return Status::ok();
  }
  std::string describe() const override { return name_ + " (simulated)"; }
  Status setExposure(double ms) override {
    camera_.setExposure(ms);
    return Status::ok();
  }
  double exposure() const override { return camera_.exposure(); }
  /// The ground truth of the last frame read.
  const SimFrame& lastFrame() const { return last_; }

 private:
  CameraSim& camera_;
  std::function<SimFrame()> render_;
  std::string name_;
  uint64_t seq_ = 0;
  SimFrame last_;
};

}  // namespace waymark::sim
