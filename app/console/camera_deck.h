// The camera deck: the console's cameras as the window sees them (their names, roles, rates and
// calibrations), the one it displays, pausing and stepping their pipelines, and replacing the
// hardware cameras while the console runs. The cameras are the controller's (a camera-and-pipeline
// service each, camera_service.h); the deck picks among them.
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "console/camera_service.h"
#include "console/sim_host.h"

namespace waymark::console {

/// One hardware camera: its source, calibration and mount.
struct CameraOptions {
  std::string source;     // /dev/videoN, a number, a video file or an image folder ("" = none)
  std::string info_path;  // ROS camera_info YAML
  std::string mount;      // x,y,z,roll,pitch,yaw (m, deg) of its optical frame on the robot
  std::string
      controls;  // V4L2 controls: "size=1280x960,fps=30,exposure=auto|MS,gain=G,focus=auto|V"
};

class CameraDeck {
 public:
  using Cameras = std::vector<std::unique_ptr<CameraService>>;
  struct Hooks {
    /// Whether every camera runs (a mission or a recording), not only the displayed one.
    std::function<bool()> busy;
    /// Replaces the hardware cameras (not yet started); false on the simulator.
    std::function<bool(const CameraOptions& ceiling, const CameraOptions& front)> replace;
    /// Starts every camera not yet running.
    std::function<void()> start;
  };
  CameraDeck(const Cameras& cameras, const SimHost& sim, Hooks hooks)
      : cameras_(cameras), sim_(sim), hooks_(std::move(hooks)) {}
  CameraDeck(const CameraDeck&) = delete;
  CameraDeck& operator=(const CameraDeck&) = delete;

  std::vector<std::string> cameraNames() const;
  void selectCamera(int index);
  int selectedCamera() const { return selected_; }
  void setPaused(bool paused);
  bool paused() const { return paused_; }
  /// One frame of the displayed camera while paused.
  void stepOnce();
  /// The displayed camera's last frame and trace.
  CameraSnapshot camera() const;
  /// Every camera's role, calibration and rate (for the Connection panel).
  std::vector<CameraStatus> cameraStatus() const;
  /// Every camera's name on the bus (ceiling_camera, front_camera, …): its topics are
  /// /NAME/image_raw and /NAME/camera_info.
  std::vector<std::string> cameraBusNames() const;
  /// A remote console takes a camera's frames (by its bus name): a forward camera runs for it
  /// as it runs for a mission or a recording.
  void setCameraStreamed(const std::string& bus_name, bool on);
  /// Hardware only: replaces the ceiling and forward cameras (source, calibration, mount,
  /// controls) while the console runs. Call from the window's thread. False on the simulator.
  bool setHardwareCameras(const CameraOptions& ceiling, const CameraOptions& front);
  /// The last captured gray frame of the displayed camera (for calibration capture).
  cv::Mat latestGray() const;
  /// The simulated camera's true calibration (simulator only; for the simulated board).
  std::optional<loc::CameraInfo> simulatedCameraInfo() const;

 private:
  const Cameras& cameras_;
  const SimHost& sim_;
  const Hooks hooks_;
  std::atomic<int> selected_{0};
  std::atomic<bool> paused_{false};
};

}  // namespace waymark::console
