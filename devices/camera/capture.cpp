#include "camera/capture.h"

#include <dirent.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include <opencv2/videoio.hpp>

#include "camera/image_file.h"
#include "common/stats.h"

namespace waymark::dev {
namespace {

class OpenCvSource : public FrameSource {
 public:
  OpenCvSource(std::unique_ptr<cv::VideoCapture> cap, std::string desc, bool camera,
               ControlReport report)
      : cap_(std::move(cap)), desc_(std::move(desc)), camera_(camera), report_(std::move(report)) {}
  ControlReport controlReport() const override { return report_; }
  Status read(CameraFrame& out) override {
    cv::Mat img;
    try {
      if (!cap_->read(img) || img.empty())
        return camera_ ? Status{StatusCode::kIoError, "camera stopped delivering frames", desc_}
                       : Status{StatusCode::kNotFound, "end of video", desc_};
    } catch (const cv::Exception& e) {
      return {StatusCode::kIoError, e.err, desc_};
    }
    out.image = img;
    // A camera frame is stamped on arrival less half the exposure; a file by its position.
    out.stamp_s = camera_ ? steadySeconds() - exposure_ms_ / 2000.0
                          : cap_->get(cv::CAP_PROP_POS_MSEC) / 1000.0;
    out.steady_stamp = camera_;
    out.seq = seq_++;
    out.exposure_ms = exposure_ms_;
    return Status::ok();
  }
  std::string describe() const override { return desc_; }
  Status setExposure(double ms) override {
    if (!camera_) return {StatusCode::kUnsupported, "a video file has no exposure", desc_};
    // V4L2 through OpenCV: manual mode (1), exposure_absolute in 100 µs units.
    cap_->set(cv::CAP_PROP_AUTO_EXPOSURE, 1);
    if (!cap_->set(cv::CAP_PROP_EXPOSURE, ms * 10))
      return {StatusCode::kUnsupported, "camera refused the exposure setting", desc_};
    exposure_ms_ = ms;
    return Status::ok();
  }
  double exposure() const override { return exposure_ms_; }

 private:
  std::unique_ptr<cv::VideoCapture> cap_;
  std::string desc_;
  bool camera_;
  ControlReport report_;
  uint64_t seq_ = 0;
  double exposure_ms_ = 0;
};

// Sets one capture property and reads it back: applied when the driver took it (within
// `tolerance`), refused otherwise, with what the driver kept.
void setControl(cv::VideoCapture& cap, int prop, double value, const std::string& what,
                double tolerance, FrameSource::ControlReport& r) {
  bool ok = false;
  try {
    ok = cap.set(prop, value);
  } catch (const cv::Exception&) {
    ok = false;
  }
  const double back = cap.get(prop);
  char buf[160];
  if (ok && std::abs(back - value) <= tolerance) {
    r.applied.push_back(what);
  } else {
    std::snprintf(buf, sizeof buf, "%s (the driver kept %g)", what.c_str(), back);
    r.refused.push_back(buf);
  }
}

class FolderSource : public FrameSource {
 public:
  FolderSource(std::vector<std::string> files, std::string dir, double fps)
      : files_(std::move(files)), dir_(std::move(dir)), period_(1.0 / fps) {}
  Status read(CameraFrame& out) override {
    while (next_ < files_.size()) {
      const std::string& f = files_[next_++];
      cv::Mat img;
      const Status st = loadColorImage(f, img);
      if (!st) {
        ++skipped_;
        continue;
      }
      out.image = img;
      out.seq = seq_++;
      out.stamp_s = static_cast<double>(out.seq) * period_;
      return Status::ok();
    }
    return {StatusCode::kNotFound,
            "no more images (" + std::to_string(skipped_) + " unreadable skipped)", dir_};
  }
  std::string describe() const override {
    return dir_ + " (" + std::to_string(files_.size()) + " images)";
  }

 private:
  std::vector<std::string> files_;
  std::string dir_;
  double period_;
  size_t next_ = 0;
  uint64_t seq_ = 0;
  int skipped_ = 0;
};

}  // namespace

Status parseCameraControls(const std::string& spec, CameraControls& out) {
  CameraControls c = out;
  size_t pos = 0;
  while (pos <= spec.size()) {
    const size_t comma = std::min(spec.find(',', pos), spec.size());
    const std::string item = spec.substr(pos, comma - pos);
    pos = comma + 1;
    if (item.empty()) continue;
    const size_t eq = item.find('=');
    const std::string key = item.substr(0, eq),
                      value = eq == std::string::npos ? "" : item.substr(eq + 1);
    char* end = nullptr;
    const double v = std::strtod(value.c_str(), &end);
    const bool number = !value.empty() && *end == '\0' && std::isfinite(v);
    auto bad = [&](const char* want) {
      return Status{StatusCode::kInvalidArgument, "camera control '" + item + "': " + want};
    };
    if (key == "size") {
      if (std::sscanf(value.c_str(), "%dx%d", &c.width, &c.height) != 2 || c.width < 16 ||
          c.height < 16 || c.width > 8192 || c.height > 8192)
        return bad("expected WIDTHxHEIGHT");
    } else if (key == "fps") {
      if (!number || !(v > 0 && v <= 1000)) return bad("expected a frame rate");
      c.fps = v;
    } else if (key == "exposure" || key == "focus") {
      CameraControls::Mode& mode = key == "exposure" ? c.exposure : c.focus;
      if (value == "auto")
        mode = CameraControls::Mode::kAuto;
      else if (number && v >= 0) {
        mode = CameraControls::Mode::kManual;
        (key == "exposure" ? c.exposure_ms : c.focus_value) = v;
      } else {
        return bad("expected auto or a number");
      }
    } else if (key == "gain") {
      if (!number || v < 0) return bad("expected a non-negative number");
      c.gain = v;
    } else {
      return bad("unknown control (size, fps, exposure, gain, focus)");
    }
  }
  out = c;
  return Status::ok();
}

std::unique_ptr<FrameSource> openVideoSource(const std::string& name, Status& status, int width,
                                             int height, double fps) {
  CameraControls c;
  c.width = width;
  c.height = height;
  c.fps = fps;
  return openVideoSource(name, status, c);
}

std::unique_ptr<FrameSource> openVideoSource(const std::string& name, Status& status,
                                             const CameraControls& c) {
  auto cap = std::make_unique<cv::VideoCapture>();
  const bool digits = !name.empty() && std::all_of(name.begin(), name.end(), ::isdigit);
  const bool camera = digits || name.rfind("/dev/video", 0) == 0;
  try {
    if (digits)
      cap->open(std::stoi(name), cv::CAP_V4L2);
    else if (camera)
      cap->open(name, cv::CAP_V4L2);
    else
      cap->open(name);
  } catch (const cv::Exception& e) {
    status = {StatusCode::kIoError, e.err, name};
    return nullptr;
  }
  if (!cap->isOpened()) {
    status = {StatusCode::kNotFound, camera ? "cannot open camera" : "cannot open video file",
              name};
    return nullptr;
  }
  FrameSource::ControlReport report;
  auto g = [](double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", v);
    return std::string(b);
  };
  if (camera) {
    setControl(*cap, cv::CAP_PROP_FRAME_WIDTH, c.width, "width " + std::to_string(c.width), 0.5,
               report);
    setControl(*cap, cv::CAP_PROP_FRAME_HEIGHT, c.height, "height " + std::to_string(c.height), 0.5,
               report);
    setControl(*cap, cv::CAP_PROP_FPS, c.fps, "fps " + g(c.fps), 0.5, report);
    // V4L2 through OpenCV: auto exposure 3 (aperture priority) or 1 (manual); exposure_absolute
    // in 100 µs units.
    using Mode = CameraControls::Mode;
    if (c.exposure == Mode::kAuto)
      setControl(*cap, cv::CAP_PROP_AUTO_EXPOSURE, 3, "auto exposure", 0.5, report);
    if (c.exposure == Mode::kManual) {
      setControl(*cap, cv::CAP_PROP_AUTO_EXPOSURE, 1, "manual exposure", 0.5, report);
      setControl(*cap, cv::CAP_PROP_EXPOSURE, c.exposure_ms * 10,
                 "exposure " + g(c.exposure_ms) + " ms", 1, report);
    }
    if (c.gain >= 0) setControl(*cap, cv::CAP_PROP_GAIN, c.gain, "gain " + g(c.gain), 0.5, report);
    if (c.focus == Mode::kAuto)
      setControl(*cap, cv::CAP_PROP_AUTOFOCUS, 1, "autofocus", 0.5, report);
    if (c.focus == Mode::kManual) {
      setControl(*cap, cv::CAP_PROP_AUTOFOCUS, 0, "manual focus", 0.5, report);
      setControl(*cap, cv::CAP_PROP_FOCUS, c.focus_value, "focus " + g(c.focus_value), 0.5, report);
    }
  } else if (c.exposure != CameraControls::Mode::kLeave || c.gain >= 0 ||
             c.focus != CameraControls::Mode::kLeave) {
    report.refused.push_back("exposure, gain and focus: a video file plays as recorded");
  }
  status = Status::ok();
  auto src = std::make_unique<OpenCvSource>(std::move(cap), name, camera, report);
  // The source learns the exposure it runs at; whether the device took it is in the report above.
  if (camera && c.exposure == CameraControls::Mode::kManual)
    static_cast<void>(src->setExposure(c.exposure_ms));
  return src;
}

std::unique_ptr<FrameSource> openImageFolder(const std::string& dir, Status& status, double fps) {
  DIR* d = opendir(dir.c_str());
  if (!d) {
    status = {StatusCode::kNotFound, "cannot open folder", dir};
    return nullptr;
  }
  std::vector<std::string> files;
  static const char* kExt[] = {".png", ".jpg",  ".jpeg", ".bmp", ".pgm",
                               ".ppm", ".webp", ".tif",  ".tiff"};
  while (dirent* e = readdir(d)) {
    std::string n = e->d_name, lower = n;
    std::transform(lower.begin(), lower.end(), lower.begin(), ::tolower);
    for (const char* x : kExt)
      if (lower.size() > strlen(x) && lower.compare(lower.size() - strlen(x), strlen(x), x) == 0)
        files.push_back(dir + "/" + n);
  }
  closedir(d);
  std::sort(files.begin(), files.end());
  if (files.empty()) {
    status = {StatusCode::kNotFound, "no images in the folder", dir};
    return nullptr;
  }
  status = Status::ok();
  return std::make_unique<FolderSource>(std::move(files), dir, fps > 0 ? fps : 30);
}

double regulateExposure(FrameSource& src, const CameraFrame& frame,
                        const vision::ExposureParams& p) {
  const double cur = frame.exposure_ms > 0 ? frame.exposure_ms : src.exposure();
  const double next = vision::nextExposure(vision::meanGray(frame.image), cur, p);
  // A camera that refuses keeps its exposure, and the regulator goes on from it.
  if (next != cur && !src.setExposure(next)) return cur;
  return next;
}

}  // namespace waymark::dev
