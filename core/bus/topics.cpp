#include "bus/topics.h"

#include <type_traits>

namespace waymark::bus {

namespace {

template <class T>
TopicInfo info(const Topic<T>& t, const char* payload_name) {
  constexpr bool on_bus = !std::is_same_v<T, WireOnly> && !std::is_same_v<T, ConsoleView>;
  return {t.name,       t.delivery, t.ros_type,
          t.per_camera, t.latched,  on_bus ? &typeid(T) : nullptr,
          payload_name};
}

}  // namespace

const char* commandKindName(CommandKind k) {
  switch (k) {
    case CommandKind::kTeleop:
      return "teleop";
    case CommandKind::kStop:
      return "stop";
    case CommandKind::kEstop:
      return "estop";
    case CommandKind::kMotorsOn:
      return "motors_on";
    case CommandKind::kMotorsOff:
      return "motors_off";
    case CommandKind::kGripper:
      return "gripper";
    case CommandKind::kGrasp:
      return "grasp";
    case CommandKind::kGoal:
      return "goal";
    case CommandKind::kCancelGoal:
      return "cancel_goal";
    case CommandKind::kMissionStart:
      return "mission_start";
    case CommandKind::kMissionDrive:
      return "mission_drive";
  }
  return "unknown";
}

bool commandKindFromName(const std::string& name, CommandKind& out) {
  for (int i = 0; i <= static_cast<int>(CommandKind::kMissionDrive); ++i)
    if (name == commandKindName(static_cast<CommandKind>(i))) {
      out = static_cast<CommandKind>(i);
      return true;
    }
  return false;
}

const std::vector<TopicInfo>& registeredTopics() {
  static const std::vector<TopicInfo> all = {
      info(kImage, "CameraFrame"),
      info(kCodes, "DecodedCodes"),
      info(kCodePose, "CodePose"),
      info(kScan, "LaserScan"),
      info(kOdom, "Odometry"),
      info(kPose, "FusedPose"),
      info(kMap, "MapUpdate"),
      info(kPlan, "PlanUpdate"),
      info(kCmdVel, "VelocityCommand"),
      info(kGroundTruth, "GroundTruth"),
      info(kMissionEvents, "MissionEvent"),
      info(kCommands, "OperatorCommand"),
      info(kParameters, "ParameterChange"),
      info(kRobotLink, "LinkBytes"),
      info(kLog, "LogLine"),
      info(kCompressedImage, "WireOnly"),
      info(kCameraInfo, "WireOnly"),
      info(kTf, "WireOnly"),
      info(kTfStatic, "WireOnly"),
      info(kPreviewImage, "WireOnly"),
      info(kPreviewCameraInfo, "WireOnly"),
      info(kEstop, "WireOnly"),
      info(kGoalPose, "WireOnly"),
      info(kGripper, "WireOnly"),
      info(kAgentControl, "WireOnly"),
      info(kCameraView, "ConsoleView"),
      info(kRobotView, "ConsoleView"),
      info(kLaserView, "ConsoleView"),
      info(kMissionView, "ConsoleView"),
      info(kMapView, "ConsoleView"),
  };
  return all;
}

const TopicInfo* topicOfPayload(const std::type_info& t) {
  for (const TopicInfo& i : registeredTopics())
    if (i.payload && *i.payload == t) return &i;
  return nullptr;
}

const TopicInfo* findTopic(const std::string& name) {
  for (const TopicInfo& i : registeredTopics()) {
    if (!i.per_camera) {
      if (name == i.name) return &i;
      continue;
    }
    // "/<camera>" then the suffix, the camera one path element.
    const std::string suffix = i.name;
    const auto slash = name.find('/', 1);
    if (name.size() > 1 && name[0] == '/' && slash != std::string::npos && slash > 1 &&
        name.compare(slash, std::string::npos, suffix) == 0)
      return &i;
  }
  return nullptr;
}

}  // namespace waymark::bus
