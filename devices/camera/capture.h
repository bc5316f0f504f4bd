// Frame sources with time stamps: a V4L2 camera or a video file through OpenCV, a folder of
// images, or a simulated camera. Exposure: fixed, or the mean-intensity controller of
// vision/exposure.h, applied through the source's exposure control where it has one.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "common/status.h"
#include "vision/exposure.h"

namespace waymark::dev {

struct CameraFrame {
  cv::Mat image;       // BGR or gray, 8-bit
  double stamp_s = 0;  // capture (mid-exposure where known) on the source's clock
  uint64_t seq = 0;
  double exposure_ms = 0;  // 0 when unknown
  /// stamp_s is the capture time on this machine's steady clock (a live camera); otherwise the
  /// console stamps the frame when it arrives (a file's stamp is its position in the file).
  bool steady_stamp = false;
};

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  /// Next frame; kNotFound at the end of a file or folder, kIoError when a camera is lost.
  virtual Status read(CameraFrame& out) = 0;
  virtual std::string describe() const = 0;
  /// Sets the exposure time (ms); kUnsupported when the source cannot.
  virtual Status setExposure(double /*ms*/) {
    return {StatusCode::kUnsupported, "no exposure control"};
  }
  virtual double exposure() const { return 0; }
  /// What the device did with the controls asked of it at open (cameras only).
  struct ControlReport {
    std::vector<std::string> applied;  // "exposure 4 ms", "size 1280x960", …
    std::vector<std::string> refused;  // what the driver would not do, with what it kept
  };
  virtual ControlReport controlReport() const { return {}; }
};

/// The V4L2 controls a lab sets on its cameras, through OpenCV's capture properties where the
/// driver offers them. "leave" keeps the driver's own setting.
struct CameraControls {
  int width = 640, height = 480;  // requested frame size, px
  double fps = 30;
  enum class Mode { kLeave, kAuto, kManual };
  Mode exposure = Mode::kLeave;
  double exposure_ms = 0;  // with kManual
  double gain = -1;        // < 0: leave
  Mode focus = Mode::kLeave;
  double focus_value = 0;  // with kManual, in the driver's units
};

/// Parses "size=1280x960,fps=30,exposure=auto|MS,gain=G,focus=auto|VALUE" (any subset, any
/// order) over `out`; kInvalidArgument naming the item it cannot read.
Status parseCameraControls(const std::string& spec, CameraControls& out);

/// "/dev/videoN" or a number → V4L2 camera; anything else → a video file.
std::unique_ptr<FrameSource> openVideoSource(const std::string& name, Status& status,
                                             int width = 640, int height = 480, double fps = 30);
/// The same with every control of `controls`; each one is read back after it is set, and what
/// the driver refused or changed is in the source's controlReport(). A video file refuses them
/// all (it plays as recorded).
std::unique_ptr<FrameSource> openVideoSource(const std::string& name, Status& status,
                                             const CameraControls& controls);

/// Every image in `dir` (png, jpg, jpeg, bmp, pgm, ppm, webp, tif), sorted by name, stamped at
/// `fps`. Unreadable files are skipped and counted, not fatal.
std::unique_ptr<FrameSource> openImageFolder(const std::string& dir, Status& status,
                                             double fps = 30);

/// Runs the exposure controller on one frame and applies the result to the source.
/// Returns the exposure now set (ms).
double regulateExposure(FrameSource& src, const CameraFrame& frame,
                        const vision::ExposureParams& params);

}  // namespace waymark::dev
