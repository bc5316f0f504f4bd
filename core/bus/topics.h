// The streams that cross threads in Waymark, as bus topics and their payloads. Topic names are
// the ROS names a recording uses (core/record/session_writer.h).
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "common/params.h"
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

/// "/map": the laser's occupancy grid, every 2 s while scans come.
struct MapUpdate {
  map::OccupancyGrid grid;
};

/// "/plan": navigation's path (Dijkstra's, map frame), each time it plans anew.
struct PlanUpdate {
  std::vector<cv::Point2d> path;
};

/// "/cmd_vel": a velocity that navigation (its DWA choice) or the mission commanded, as sent to
/// the robot (reliable). The operator's teleop is an OperatorCommand.
struct VelocityCommand {
  double v_mps = 0, w_radps = 0;
};

/// "/sim/ground_truth": the simulator's true pose.
struct GroundTruth {
  loc::Pose2D pose;
};

/// "/mission/events": a mission's state change or refusal (reliable).
struct MissionEvent {
  double mission_time_s = 0;
  std::string state;  // the state entered (servo::missionStateName)
  std::string text;
};

/// "/operator/commands": what the operator, or a mission on the operator's behalf, asked of the
/// robot (reliable): teleop, stop, estop, motors, gripper, grasp, goal, cancel, mission_start, …
struct OperatorCommand {
  std::string kind;
  double v = 0, w = 0;  // teleop velocities, m/s and rad/s
  double x = 0, y = 0;  // a goal, m (map frame)
  std::string text;     // what else the command says (the gripper command, the reason)
};

/// "/parameters": a parameter table after an edit, every row's key and value (reliable).
struct ParameterChange {
  std::string table;  // "pipeline", "mission", "localization", "navigation"
  std::vector<std::string> names;  // group.key
  std::vector<double> values;

  /// Adds every row of a parameter group with its value in p.
  template <class P>
  ParameterChange& add(const ParamGroup<P>& g, const P& p) {
    for (const auto& s : g.specs) {
      names.push_back(g.key + "." + s.info.key);
      values.push_back(s.get(p));
    }
    return *this;
  }
};

/// "/robot/link": the raw bytes on the robot link, each way (reliable).
struct LinkBytes {
  bool to_device = false;  // false: from the robot
  std::vector<uint8_t> data;
};

/// "/rosout": a line of the console's log (reliable), with ROS's levels (rcl_interfaces/msg/Log).
struct LogLine {
  static constexpr uint8_t kInfo = 20, kWarn = 30, kError = 40;
  uint64_t seq = 0;  // counts the console's lines from 1
  uint8_t level = kInfo;
  std::string name = "waymark";
  std::string text;
};

inline std::string imageTopic(const std::string& camera) { return "/" + camera + "/image_raw"; }
inline std::string codesTopic(const std::string& camera) { return "/" + camera + "/codes"; }
inline std::string codePoseTopic(const std::string& camera) { return "/" + camera + "/code_pose"; }
constexpr const char* kScanTopic = "/scan";
constexpr const char* kOdomTopic = "/odom";
constexpr const char* kPoseTopic = "/pose";
constexpr const char* kMapTopic = "/map";
constexpr const char* kPlanTopic = "/plan";
constexpr const char* kCmdVelTopic = "/cmd_vel";
constexpr const char* kGroundTruthTopic = "/sim/ground_truth";
constexpr const char* kMissionEventsTopic = "/mission/events";
constexpr const char* kCommandsTopic = "/operator/commands";
constexpr const char* kParametersTopic = "/parameters";
constexpr const char* kRobotLinkTopic = "/robot/link";
constexpr const char* kLogTopic = "/rosout";

}  // namespace waymark::bus
