// Pinhole camera with plumb_bob (radial–tangential) distortion, read from and written to ROS
// camera_info YAML; and the camera mount (pose of the optical frame in the robot base frame).
#pragma once

#include <array>
#include <string>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "common/status.h"

namespace waymark::loc {

struct CameraInfo {
  int width = 640, height = 480;
  std::string name = "camera";
  double fx = 500, fy = 500, cx = 320, cy = 240;
  std::array<double, 5> dist{};  // k1 k2 p1 p2 k3 (plumb_bob)

  cv::Matx33d K() const { return {fx, 0, cx, 0, fy, cy, 0, 0, 1}; }
  /// Projects a point in the optical frame (z forward) to distorted pixel coordinates.
  /// Returns false behind the camera.
  bool project(const Eigen::Vector3d& p, cv::Point2d& px) const;
  /// Normalised undistorted ray (x/z, y/z) of a distorted pixel (iterative inverse).
  cv::Point2d undistort(const cv::Point2d& px) const;
};

/// Reads ROS camera_info YAML (image_width, image_height, camera_name, camera_matrix,
/// distortion_model, distortion_coefficients, …). Only plumb_bob (or no distortion) is accepted.
Status loadCameraInfo(const std::string& path, CameraInfo& out);
Status saveCameraInfo(const std::string& path, const CameraInfo& info);

/// Pose of the camera optical frame (z along the optical axis, x right, y down) in the robot base
/// frame: x, y, z in metres; roll, pitch, yaw in degrees (REP-103, applied as R = Rz·Ry·Rx).
struct Mount {
  double x = 0, y = 0, z = 0, roll_deg = 0, pitch_deg = 0, yaw_deg = 0;
  Eigen::Isometry3d transform() const;  // optical frame → base frame
};

/// Parses "x,y,z,roll,pitch,yaw".
Status parseMount(const std::string& text, Mount& out);

}  // namespace waymark::loc
