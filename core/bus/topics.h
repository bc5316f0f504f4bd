// The streams that cross threads in Waymark, as bus topics and their payloads. Topic names are
// the ROS names a recording uses (core/record/session_writer.h).
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "loc/camera_model.h"
#include "loc/pose_from_codes.h"
#include "map/occupancy_grid.h"
#include "vision/qr_pipeline.h"

namespace waymark::bus {

/// "/<camera>/image_raw": a camera's frame with its calibration. The image is shared, not copied.
struct CameraFrame {
  std::string camera;  // ceiling_camera, front_camera
  cv::Mat image;       // CV_8UC1 or BGR CV_8UC3
  loc::CameraInfo info;
};

/// "/<camera>/codes": what the camera's pipeline decoded in a frame, with the settings' name.
struct DecodedCodes {
  std::string camera;
  double pipeline_ms = 0;
  std::vector<vision::DecodedSymbol> decoded;
  std::string settings;
};

/// "/<camera>/code_pose": the pose a frame's codes give on their own.
struct CodePose {
  std::string camera;
  loc::PoseEstimate estimate;
};

/// "/scan": a laser scan in the sensor frame.
struct LaserScan {
  map::Scan scan;
  double range_min_m = 0, range_max_m = 0, scan_time_s = 0.1;
};

/// "/odom": the robot's odometry (one per SIP).
struct Odometry {
  loc::Pose2D pose;
  double v_mps = 0, w_radps = 0;
};

/// "/pose": the fused pose in the map frame, with the odometry it was fused at.
struct FusedPose {
  loc::Pose2D pose, odom;
  cv::Matx33d covariance = cv::Matx33d::eye();
};

/// "/sim/ground_truth": the simulator's true pose.
struct GroundTruth {
  loc::Pose2D pose;
};

inline std::string imageTopic(const std::string& camera) { return "/" + camera + "/image_raw"; }
inline std::string codesTopic(const std::string& camera) { return "/" + camera + "/codes"; }
inline std::string codePoseTopic(const std::string& camera) { return "/" + camera + "/code_pose"; }
constexpr const char* kScanTopic = "/scan";
constexpr const char* kOdomTopic = "/odom";
constexpr const char* kPoseTopic = "/pose";
constexpr const char* kGroundTruthTopic = "/sim/ground_truth";

}  // namespace waymark::bus
