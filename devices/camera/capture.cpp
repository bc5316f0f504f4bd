#include "camera/capture.h"

#include <dirent.h>

#include <algorithm>
#include <cctype>
#include <cstring>

#include <opencv2/videoio.hpp>

#include "camera/image_file.h"
#include "common/stats.h"

namespace waymark::dev {
namespace {

class OpenCvSource : public FrameSource {
 public:
  OpenCvSource(std::unique_ptr<cv::VideoCapture> cap, std::string desc, bool camera)
      : cap_(std::move(cap)), desc_(std::move(desc)), camera_(camera) {}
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
  uint64_t seq_ = 0;
  double exposure_ms_ = 0;
};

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
    return {StatusCode::kNotFound, "no more images (" + std::to_string(skipped_) + " unreadable skipped)",
            dir_};
  }
  std::string describe() const override { return dir_ + " (" + std::to_string(files_.size()) + " images)"; }

 private:
  std::vector<std::string> files_;
  std::string dir_;
  double period_;
  size_t next_ = 0;
  uint64_t seq_ = 0;
  int skipped_ = 0;
};

}  // namespace

std::unique_ptr<FrameSource> openVideoSource(const std::string& name, Status& status, int width,
                                             int height, double fps) {
  auto cap = std::make_unique<cv::VideoCapture>();
  const bool digits = !name.empty() && std::all_of(name.begin(), name.end(), ::isdigit);
  const bool camera = digits || name.rfind("/dev/video", 0) == 0;
  try {
    if (digits) cap->open(std::stoi(name), cv::CAP_V4L2);
    else if (camera) cap->open(name, cv::CAP_V4L2);
    else cap->open(name);
  } catch (const cv::Exception& e) {
    status = {StatusCode::kIoError, e.err, name};
    return nullptr;
  }
  if (!cap->isOpened()) {
    status = {StatusCode::kNotFound, camera ? "cannot open camera" : "cannot open video file", name};
    return nullptr;
  }
  if (camera) {
    cap->set(cv::CAP_PROP_FRAME_WIDTH, width);
    cap->set(cv::CAP_PROP_FRAME_HEIGHT, height);
    cap->set(cv::CAP_PROP_FPS, fps);
  }
  status = Status::ok();
  return std::make_unique<OpenCvSource>(std::move(cap), name, camera);
}

std::unique_ptr<FrameSource> openImageFolder(const std::string& dir, Status& status, double fps) {
  DIR* d = opendir(dir.c_str());
  if (!d) {
    status = {StatusCode::kNotFound, "cannot open folder", dir};
    return nullptr;
  }
  std::vector<std::string> files;
  static const char* kExt[] = {".png", ".jpg", ".jpeg", ".bmp", ".pgm", ".ppm", ".webp", ".tif", ".tiff"};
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

double regulateExposure(FrameSource& src, const CameraFrame& frame, const vision::ExposureParams& p) {
  const double cur = frame.exposure_ms > 0 ? frame.exposure_ms : src.exposure();
  const double next = vision::nextExposure(vision::meanGray(frame.image), cur, p);
  if (next != cur) src.setExposure(next);
  return next;
}

}  // namespace waymark::dev
