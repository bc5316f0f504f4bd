// The streams that cross threads in Waymark, as bus topics and their payloads, and the registry
// of every topic Waymark names: the bus's, the recording's and the agent's. Topic names are the
// ROS names a recording uses (core/record/session_writer.h). No other file in app/ or core/
// spells a topic name (tests/core/topics_test.cpp checks): they take it from here.
#pragma once

#include <string>
#include <typeinfo>
#include <vector>

#include <opencv2/core.hpp>

#include "bus/bus.h"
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

/// What an OperatorCommand asks. Recordings and the agent's clients carry it as its name
/// (commandKindName): those names are part of the recording format and do not change.
enum class CommandKind {
  kTeleop,        // "teleop": v, w
  kStop,          // "stop": text says why
  kEstop,         // "estop"
  kMotorsOn,      // "motors_on"
  kMotorsOff,     // "motors_off"
  kGripper,       // "gripper": text is the gripper command's number
  kGrasp,         // "grasp"
  kGoal,          // "goal": x, y
  kCancelGoal,    // "cancel_goal": text says why
  kMissionStart,  // "mission_start": text is the controller's name
  kMissionDrive,  // "mission_drive": v, w (a headless recording's mission driving)
};

/// The kind's name in a recording and on the wire ("teleop", "cancel_goal", …).
const char* commandKindName(CommandKind k);
/// The kind of a recorded name; false for a name no kind has.
bool commandKindFromName(const std::string& name, CommandKind& out);

/// "/operator/commands": what the operator, or a mission on the operator's behalf, asked of the
/// robot (reliable).
struct OperatorCommand {
  CommandKind kind = CommandKind::kStop;
  double v = 0, w = 0;  // teleop velocities, m/s and rad/s
  double x = 0, y = 0;  // a goal, m (map frame)
  std::string text;     // what else the command says (the gripper command, the reason)
};

/// "/parameters": a parameter table after an edit, every row's key and value (reliable).
struct ParameterChange {
  std::string table;               // "pipeline", "mission", "localization", "navigation"
  std::vector<std::string> names;  // group.key
  std::vector<double> values;

  /// Every row of a table with its value in p.
  template <class P>
  static ParameterChange of(const ParamTable<P>& t, const P& p) {
    ParameterChange c{t.name(), {}, {}};
    for (auto& [name, value] : t.values(p)) {
      c.names.push_back(std::move(name));
      c.values.push_back(value);
    }
    return c;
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

/// The payload of a topic that never crosses the bus: one a recording or the agent's clients see
/// (/tf, camera_info, the agent's inputs).
struct WireOnly {};
/// The payload of a console panel's view (kState): the console's own snapshot type
/// (app/console/view_topics.h says which).
struct ConsoleView {};

// ---- The bus's streams (recorded) ---------------------------------------------------------------
inline constexpr Topic<CameraFrame> kImage{"/image_raw", Delivery::kLatest, "sensor_msgs/msg/Image",
                                           true};
inline constexpr Topic<DecodedCodes> kCodes{"/codes", Delivery::kLatest,
                                            "waymark_msgs/msg/DecodedCodes", true};
inline constexpr Topic<CodePose> kCodePose{"/code_pose", Delivery::kLatest,
                                           "geometry_msgs/msg/PoseWithCovarianceStamped", true};
inline constexpr Topic<LaserScan> kScan{"/scan", Delivery::kLatest, "sensor_msgs/msg/LaserScan"};
inline constexpr Topic<Odometry> kOdom{"/odom", Delivery::kLatest, "nav_msgs/msg/Odometry"};
inline constexpr Topic<FusedPose> kPose{"/pose", Delivery::kLatest,
                                        "geometry_msgs/msg/PoseWithCovarianceStamped"};
inline constexpr Topic<MapUpdate> kMap{"/map", Delivery::kLatest, "nav_msgs/msg/OccupancyGrid"};
inline constexpr Topic<PlanUpdate> kPlan{"/plan", Delivery::kLatest, "nav_msgs/msg/Path"};
inline constexpr Topic<VelocityCommand> kCmdVel{"/cmd_vel", Delivery::kReliable,
                                                "geometry_msgs/msg/Twist"};
inline constexpr Topic<GroundTruth> kGroundTruth{"/sim/ground_truth", Delivery::kLatest,
                                                 "geometry_msgs/msg/PoseStamped"};
inline constexpr Topic<MissionEvent> kMissionEvents{"/mission/events", Delivery::kReliable,
                                                    "waymark_msgs/msg/MissionEvent"};
inline constexpr Topic<OperatorCommand> kCommands{"/operator/commands", Delivery::kReliable,
                                                  "waymark_msgs/msg/OperatorCommand"};
inline constexpr Topic<ParameterChange> kParameters{"/parameters", Delivery::kReliable,
                                                    "waymark_msgs/msg/ParameterChange"};
inline constexpr Topic<LinkBytes> kRobotLink{"/robot/link", Delivery::kReliable,
                                             "waymark_msgs/msg/LinkBytes"};
inline constexpr Topic<LogLine> kLog{"/rosout", Delivery::kReliable, "rcl_interfaces/msg/Log"};

// ---- What only a recording and the agent's clients see ------------------------------------------
/// A frame compressed (png, jpeg) instead of kImage.
inline constexpr Topic<WireOnly> kCompressedImage{"/image_raw/compressed", Delivery::kLatest,
                                                  "sensor_msgs/msg/CompressedImage", true};
/// A camera's calibration, beside each of its frames and at the start of a recording.
inline constexpr Topic<WireOnly> kCameraInfo{"/camera_info", Delivery::kLatest,
                                             "sensor_msgs/msg/CameraInfo", true};
inline constexpr Topic<WireOnly> kTf{"/tf", Delivery::kLatest, "tf2_msgs/msg/TFMessage"};
inline constexpr Topic<WireOnly> kTfStatic{"/tf_static", Delivery::kReliable,
                                           "tf2_msgs/msg/TFMessage", false, true};
/// The agent's half-size preview of a camera for a slow network, and its calibration.
inline constexpr Topic<WireOnly> kPreviewImage{"/preview/image_raw", Delivery::kLatest,
                                               "sensor_msgs/msg/Image", true};
inline constexpr Topic<WireOnly> kPreviewCameraInfo{"/preview/camera_info", Delivery::kLatest,
                                                    "sensor_msgs/msg/CameraInfo", true};
/// What the agent's clients publish (besides kCmdVel, the teleop Twist): E-STOP (any type; the
/// console sends std_msgs/msg/Empty), a goal, a gripper command.
inline constexpr Topic<WireOnly> kEstop{"/estop", Delivery::kReliable, "std_msgs/msg/Empty"};
inline constexpr Topic<WireOnly> kGoalPose{"/goal_pose", Delivery::kReliable,
                                           "geometry_msgs/msg/PoseStamped"};
inline constexpr Topic<WireOnly> kGripper{"/gripper", Delivery::kReliable, "std_msgs/msg/String"};
/// Who holds the agent's control: the console's id, or "" when nobody does.
inline constexpr Topic<WireOnly> kAgentControl{"/agent/control", Delivery::kReliable,
                                               "std_msgs/msg/String"};

// ---- The console's views (kState, never recorded) -----------------------------------------------
constexpr const char* kViewPrefix = "/console/";
inline constexpr Topic<ConsoleView> kCameraView{"/console/camera", Delivery::kState, ""};
inline constexpr Topic<ConsoleView> kRobotView{"/console/robot", Delivery::kState, ""};
inline constexpr Topic<ConsoleView> kLaserView{"/console/laser", Delivery::kState, ""};
inline constexpr Topic<ConsoleView> kMissionView{"/console/mission", Delivery::kState, ""};
inline constexpr Topic<ConsoleView> kMapView{"/console/map", Delivery::kState, ""};

// ---- The agent's services (Foxglove services of type std_srvs/srv/Trigger)
// -------------------------
inline constexpr const char* kServiceType = "std_srvs/srv/Trigger";
inline constexpr const char* kTakeControl = "/control/take";
inline constexpr const char* kReleaseControl = "/control/release";
inline constexpr const char* kMissionStart = "/mission/start";
inline constexpr const char* kMissionAbort = "/mission/abort";
inline constexpr const char* kRecordStart = "/record/start";
inline constexpr const char* kRecordStop = "/record/stop";
inline constexpr const char* kMotorsEnable = "/motors/enable";
inline constexpr const char* kMotorsDisable = "/motors/disable";
inline constexpr const char* kGoalCancel = "/goal/cancel";
/// Every service above, in the order the agent advertises them.
inline constexpr const char* kServices[] = {kTakeControl,  kReleaseControl, kMissionStart,
                                            kMissionAbort, kRecordStart,    kRecordStop,
                                            kMotorsEnable, kMotorsDisable,  kGoalCancel};

/// A registered topic with its payload type erased: for the recorder, the agent and the checks.
struct TopicInfo {
  const char* name;
  Delivery delivery;
  const char* ros_type;
  bool per_camera;
  bool latched;
  const std::type_info* payload;  // nullptr: WireOnly, ConsoleView
  const char* payload_name;       // "LaserScan", "WireOnly", …
};

/// Every topic above, in the order declared.
const std::vector<TopicInfo>& registeredTopics();
/// The topic whose payload (on the bus) is of type `t`; nullptr when none is.
const TopicInfo* topicOfPayload(const std::type_info& t);
/// The registered topic `name` is (a per-camera one on any camera); nullptr when none.
const TopicInfo* findTopic(const std::string& name);

// The names as they were spelled before the registry, for the code that takes a plain name.
inline std::string imageTopic(const std::string& camera) {
  return kImage.on(camera);
}
inline std::string codesTopic(const std::string& camera) {
  return kCodes.on(camera);
}
inline std::string codePoseTopic(const std::string& camera) {
  return kCodePose.on(camera);
}
constexpr const char* kScanTopic = kScan.name;
constexpr const char* kOdomTopic = kOdom.name;
constexpr const char* kPoseTopic = kPose.name;
constexpr const char* kMapTopic = kMap.name;
constexpr const char* kPlanTopic = kPlan.name;
constexpr const char* kCmdVelTopic = kCmdVel.name;
constexpr const char* kGroundTruthTopic = kGroundTruth.name;
constexpr const char* kMissionEventsTopic = kMissionEvents.name;
constexpr const char* kCommandsTopic = kCommands.name;
constexpr const char* kParametersTopic = kParameters.name;
constexpr const char* kRobotLinkTopic = kRobotLink.name;
constexpr const char* kLogTopic = kLog.name;

}  // namespace waymark::bus
