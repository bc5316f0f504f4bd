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
  cv::Mat image;            // BGR or gray, 8-bit
  double stamp_s = 0;       // capture (mid-exposure where known) on the source's clock
  uint64_t seq = 0;
  double exposure_ms = 0;   // 0 when unknown
};

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  /// Next frame; kNotFound at the end of a file or folder, kIoError when a camera is lost.
  virtual Status read(CameraFrame& out) = 0;
  virtual std::string describe() const = 0;
  /// Sets the exposure time (ms); kUnsupported when the source cannot.
  virtual Status setExposure(double /*ms*/) { return {StatusCode::kUnsupported, "no exposure control"}; }
  virtual double exposure() const { return 0; }
};

/// "/dev/videoN" or a number → V4L2 camera; anything else → a video file.
std::unique_ptr<FrameSource> openVideoSource(const std::string& name, Status& status,
                                             int width = 640, int height = 480, double fps = 30);

/// Every image in `dir` (png, jpg, jpeg, bmp, pgm, ppm, webp, tif), sorted by name, stamped at
/// `fps`. Unreadable files are skipped and counted, not fatal.
std::unique_ptr<FrameSource> openImageFolder(const std::string& dir, Status& status, double fps = 30);

/// Runs the exposure controller on one frame and applies the result to the source.
/// Returns the exposure now set (ms).
double regulateExposure(FrameSource& src, const CameraFrame& frame,
                        const vision::ExposureParams& params);

}  // namespace waymark::dev
