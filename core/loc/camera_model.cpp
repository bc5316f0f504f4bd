#include "loc/camera_model.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "common/yaml_io.h"

namespace waymark::loc {

bool CameraInfo::project(const Eigen::Vector3d& p, cv::Point2d& px) const {
  if (p.z() <= 1e-9) return false;
  const double x = p.x() / p.z(), y = p.y() / p.z();
  const double r2 = x * x + y * y;
  const double radial = 1 + dist[0] * r2 + dist[1] * r2 * r2 + dist[4] * r2 * r2 * r2;
  const double xd = x * radial + 2 * dist[2] * x * y + dist[3] * (r2 + 2 * x * x);
  const double yd = y * radial + dist[2] * (r2 + 2 * y * y) + 2 * dist[3] * x * y;
  px = {fx * xd + cx, fy * yd + cy};
  return true;
}

cv::Point2d CameraInfo::undistort(const cv::Point2d& px) const {
  const double xd = (px.x - cx) / fx, yd = (px.y - cy) / fy;
  double x = xd, y = yd;
  for (int i = 0; i < 20; ++i) {
    const double r2 = x * x + y * y;
    const double radial = 1 + dist[0] * r2 + dist[1] * r2 * r2 + dist[4] * r2 * r2 * r2;
    const double dx = 2 * dist[2] * x * y + dist[3] * (r2 + 2 * x * x);
    const double dy = dist[2] * (r2 + 2 * y * y) + 2 * dist[3] * x * y;
    x = (xd - dx) / radial;
    y = (yd - dy) / radial;
  }
  return {x, y};
}

Status loadCameraInfo(const std::string& path, CameraInfo& out) {
  YamlFile f;
  Status st = YamlFile::load(path, f);
  if (!st) return st;
  // ROS camera_calibration's format (image_pipeline's camera_calibration_parsers): matrices as
  // {rows, cols, data}; OpenCV's !!opencv-matrix reads the same way.
  CameraInfo c;
  c.width = static_cast<int>(f["image_width"].integer(1, 20000));
  c.height = static_cast<int>(f["image_height"].integer(1, 20000));
  c.name = f["camera_name"].text(c.name);
  const YamlNode km = f["camera_matrix"];
  const std::vector<double> k = km.requiredNumbers(9, 9);
  const std::string model = f["distortion_model"].text("plumb_bob");
  const YamlNode dn = f["distortion_coefficients"];
  const std::vector<double> d = dn.numbers(0, 5);
  if (!(st = f.status())) return st;
  if (model != "plumb_bob" && model != "none")
    return f["distortion_model"].fail(
        "distortion model '" + model + "' is not supported (need plumb_bob)",
        StatusCode::kUnsupported);
  for (size_t i = 0; i < d.size(); ++i) c.dist[i] = d[i];
  c.fx = k[0];
  c.cx = k[2];
  c.fy = k[4];
  c.cy = k[5];
  if (!(c.fx > 0) || !(c.fy > 0)) return km.fail("focal lengths fx and fy must be positive");
  out = c;
  return Status::ok();
}

Status saveCameraInfo(const std::string& path, const CameraInfo& c) {
  std::ofstream f(path);
  if (!f) return {StatusCode::kIoError, "cannot write", path};
  char buf[2048];
  std::snprintf(
      buf, sizeof buf,
      "image_width: %d\nimage_height: %d\ncamera_name: %s\n"
      "camera_matrix:\n  rows: 3\n  cols: 3\n  data: [%.6f, 0, %.6f, 0, %.6f, %.6f, 0, 0, 1]\n"
      "distortion_model: plumb_bob\n"
      "distortion_coefficients:\n  rows: 1\n  cols: 5\n  data: [%.8f, %.8f, %.8f, %.8f, %.8f]\n"
      "rectification_matrix:\n  rows: 3\n  cols: 3\n  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]\n"
      "projection_matrix:\n  rows: 3\n  cols: 4\n  data: [%.6f, 0, %.6f, 0, 0, %.6f, %.6f, 0, 0, "
      "0, 1, 0]\n",
      c.width, c.height, c.name.c_str(), c.fx, c.cx, c.fy, c.cy, c.dist[0], c.dist[1], c.dist[2],
      c.dist[3], c.dist[4], c.fx, c.cx, c.fy, c.cy);
  f << buf;
  return f ? Status::ok() : Status{StatusCode::kIoError, "write failed", path};
}

Eigen::Isometry3d Mount::transform() const {
  const double d2r = M_PI / 180;
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = (Eigen::AngleAxisd(yaw_deg * d2r, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(pitch_deg * d2r, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(roll_deg * d2r, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  t.translation() = Eigen::Vector3d(x, y, z);
  return t;
}

Status parseMount(const std::string& text, Mount& out) {
  double v[6];
  char tail = 0;
  if (std::sscanf(text.c_str(), "%lf,%lf,%lf,%lf,%lf,%lf%c", &v[0], &v[1], &v[2], &v[3], &v[4],
                  &v[5], &tail) != 6)
    return {StatusCode::kInvalidArgument, "mount must be x,y,z,roll,pitch,yaw (m, deg)", text};
  for (double d : v)
    if (!std::isfinite(d))
      return {StatusCode::kInvalidArgument, "mount values must be finite", text};
  out = {v[0], v[1], v[2], v[3], v[4], v[5]};
  return Status::ok();
}

}  // namespace waymark::loc
