// The ROS 2 message types a session is written in: their definitions (the .msg files' field
// lists) and the ros2msg schema of each, as ROS 2 bags store it. The encoders and decoders are in
// ros_msgs.cpp.
#include <map>
#include <set>

#include "record/ros_msgs.h"

namespace waymark::rec {
namespace {

// The ROS 2 interface definitions (field lists of the .msg files; comments left out), and the
// types each one uses.
struct Def {
  const char* text;
  std::vector<const char*> uses;
};

const std::map<std::string, Def>& defs() {
  static const std::map<std::string, Def> d = {
      {"builtin_interfaces/Time", {"int32 sec\nuint32 nanosec\n", {}}},
      {"std_msgs/Header",
       {"builtin_interfaces/Time stamp\nstring frame_id\n", {"builtin_interfaces/Time"}}},
      {"geometry_msgs/Point", {"float64 x\nfloat64 y\nfloat64 z\n", {}}},
      {"geometry_msgs/Vector3", {"float64 x\nfloat64 y\nfloat64 z\n", {}}},
      {"geometry_msgs/Quaternion", {"float64 x\nfloat64 y\nfloat64 z\nfloat64 w\n", {}}},
      {"geometry_msgs/Pose",
       {"geometry_msgs/Point position\ngeometry_msgs/Quaternion orientation\n",
        {"geometry_msgs/Point", "geometry_msgs/Quaternion"}}},
      {"geometry_msgs/PoseWithCovariance",
       {"geometry_msgs/Pose pose\nfloat64[36] covariance\n", {"geometry_msgs/Pose"}}},
      {"geometry_msgs/Twist",
       {"geometry_msgs/Vector3 linear\ngeometry_msgs/Vector3 angular\n",
        {"geometry_msgs/Vector3"}}},
      {"geometry_msgs/TwistWithCovariance",
       {"geometry_msgs/Twist twist\nfloat64[36] covariance\n", {"geometry_msgs/Twist"}}},
      {"geometry_msgs/Transform",
       {"geometry_msgs/Vector3 translation\ngeometry_msgs/Quaternion rotation\n",
        {"geometry_msgs/Vector3", "geometry_msgs/Quaternion"}}},
      {"geometry_msgs/TransformStamped",
       {"std_msgs/Header header\nstring child_frame_id\ngeometry_msgs/Transform transform\n",
        {"std_msgs/Header", "geometry_msgs/Transform"}}},
      {"geometry_msgs/PoseStamped",
       {"std_msgs/Header header\ngeometry_msgs/Pose pose\n",
        {"std_msgs/Header", "geometry_msgs/Pose"}}},
      {"geometry_msgs/PoseWithCovarianceStamped",
       {"std_msgs/Header header\ngeometry_msgs/PoseWithCovariance pose\n",
        {"std_msgs/Header", "geometry_msgs/PoseWithCovariance"}}},
      {"std_msgs/String", {"string data\n", {}}},
      {"sensor_msgs/CompressedImage",
       {"std_msgs/Header header\nstring format\nuint8[] data\n", {"std_msgs/Header"}}},
      {"sensor_msgs/RegionOfInterest",
       {"uint32 x_offset\nuint32 y_offset\nuint32 height\nuint32 width\nbool do_rectify\n", {}}},
      {"sensor_msgs/Image",
       {"std_msgs/Header header\nuint32 height\nuint32 width\nstring encoding\nuint8 is_bigendian\n"
        "uint32 step\nuint8[] data\n",
        {"std_msgs/Header"}}},
      {"sensor_msgs/CameraInfo",
       {"std_msgs/Header header\nuint32 height\nuint32 width\nstring distortion_model\nfloat64[] "
        "d\n"
        "float64[9] k\nfloat64[9] r\nfloat64[12] p\nuint32 binning_x\nuint32 binning_y\n"
        "sensor_msgs/RegionOfInterest roi\n",
        {"std_msgs/Header", "sensor_msgs/RegionOfInterest"}}},
      {"sensor_msgs/LaserScan",
       {"std_msgs/Header header\nfloat32 angle_min\nfloat32 angle_max\nfloat32 angle_increment\n"
        "float32 time_increment\nfloat32 scan_time\nfloat32 range_min\nfloat32 range_max\n"
        "float32[] ranges\nfloat32[] intensities\n",
        {"std_msgs/Header"}}},
      {"nav_msgs/Odometry",
       {"std_msgs/Header header\nstring child_frame_id\ngeometry_msgs/PoseWithCovariance pose\n"
        "geometry_msgs/TwistWithCovariance twist\n",
        {"std_msgs/Header", "geometry_msgs/PoseWithCovariance",
         "geometry_msgs/TwistWithCovariance"}}},
      {"tf2_msgs/TFMessage",
       {"geometry_msgs/TransformStamped[] transforms\n", {"geometry_msgs/TransformStamped"}}},
      {"nav_msgs/MapMetaData",
       {"builtin_interfaces/Time map_load_time\nfloat32 resolution\nuint32 width\nuint32 height\n"
        "geometry_msgs/Pose origin\n",
        {"builtin_interfaces/Time", "geometry_msgs/Pose"}}},
      {"nav_msgs/OccupancyGrid",
       {"std_msgs/Header header\nnav_msgs/MapMetaData info\nint8[] data\n",
        {"std_msgs/Header", "nav_msgs/MapMetaData"}}},
      // Waymark's own: what a camera's pipeline decoded in one frame.
      {"waymark_msgs/Code",
       {"string text\nuint8 version\nstring ec_level\nfloat64[8] corners\nfloat64[6] "
        "finder_centres\n",
        {}}},
      {"waymark_msgs/DecodedCodes",
       {"std_msgs/Header header\nstring camera\nfloat64 pipeline_ms\nwaymark_msgs/Code[] codes\n",
        {"std_msgs/Header", "waymark_msgs/Code"}}},
      // Waymark's own: a mission's event, an operator's command, a parameter table after an
      // edit, and raw link bytes (direction 0: from the device, 1: to it).
      {"waymark_msgs/MissionEvent",
       {"std_msgs/Header header\nfloat64 mission_time\nstring state\nstring text\n",
        {"std_msgs/Header"}}},
      {"waymark_msgs/OperatorCommand",
       {"std_msgs/Header header\nstring kind\nfloat64 v\nfloat64 w\nfloat64 x\nfloat64 y\nstring "
        "text\n",
        {"std_msgs/Header"}}},
      {"waymark_msgs/ParameterChange",
       {"std_msgs/Header header\nstring table\nstring[] names\nfloat64[] values\n",
        {"std_msgs/Header"}}},
      {"waymark_msgs/LinkBytes",
       {"std_msgs/Header header\nuint8 direction\nuint8[] data\n", {"std_msgs/Header"}}},
      // ROS's own log line (what /rosout carries).
      {"rcl_interfaces/Log",
       {"byte DEBUG=10\nbyte INFO=20\nbyte WARN=30\nbyte ERROR=40\nbyte FATAL=50\n"
        "builtin_interfaces/Time stamp\nuint8 level\nstring name\nstring msg\nstring file\nstring "
        "function\n"
        "uint32 line\n",
        {"builtin_interfaces/Time"}}},
      {"nav_msgs/Path",
       {"std_msgs/Header header\ngeometry_msgs/PoseStamped[] poses\n",
        {"std_msgs/Header", "geometry_msgs/PoseStamped"}}},
  };
  return d;
}

void collect(const std::string& name, std::vector<std::string>& order,
             std::set<std::string>& seen) {
  for (const char* u : defs().at(name).uses) {
    if (seen.insert(u).second) {
      order.push_back(u);
      collect(u, order, seen);
    }
  }
}

// The ros2msg schema: the type's definition, then each type it uses (once), after a line of 80
// '=' and "MSG: pkg/Type" — the layout of ROS 2 bags' MCAP schemas.
// full_name is "pkg/msg/Type"; its definition is keyed "pkg/Type".
RosType makeType(const char* full_name) {
  std::string short_name = full_name;
  short_name.erase(short_name.find("/msg/"), 4);
  std::string text = defs().at(short_name).text;
  std::vector<std::string> order;
  std::set<std::string> seen;
  collect(short_name, order, seen);
  for (const std::string& dep : order)
    text += std::string(80, '=') + "\nMSG: " + dep + "\n" + defs().at(dep).text;
  return {full_name, text};
}

}  // namespace

const RosType& rosImage() {
  static const RosType t = makeType("sensor_msgs/msg/Image");
  return t;
}
const RosType& rosCompressedImage() {
  static const RosType t = makeType("sensor_msgs/msg/CompressedImage");
  return t;
}
const RosType& rosCameraInfo() {
  static const RosType t = makeType("sensor_msgs/msg/CameraInfo");
  return t;
}
const RosType& rosLaserScan() {
  static const RosType t = makeType("sensor_msgs/msg/LaserScan");
  return t;
}
const RosType& rosOdometry() {
  static const RosType t = makeType("nav_msgs/msg/Odometry");
  return t;
}
const RosType& rosPoseWithCovarianceStamped() {
  static const RosType t = makeType("geometry_msgs/msg/PoseWithCovarianceStamped");
  return t;
}
const RosType& rosPoseStamped() {
  static const RosType t = makeType("geometry_msgs/msg/PoseStamped");
  return t;
}
const RosType& rosTfMessage() {
  static const RosType t = makeType("tf2_msgs/msg/TFMessage");
  return t;
}
const RosType& rosOccupancyGrid() {
  static const RosType t = makeType("nav_msgs/msg/OccupancyGrid");
  return t;
}
const RosType& rosDecodedCodes() {
  static const RosType t = makeType("waymark_msgs/msg/DecodedCodes");
  return t;
}
const RosType& rosMissionEvent() {
  static const RosType t = makeType("waymark_msgs/msg/MissionEvent");
  return t;
}
const RosType& rosOperatorCommand() {
  static const RosType t = makeType("waymark_msgs/msg/OperatorCommand");
  return t;
}
const RosType& rosParameterChange() {
  static const RosType t = makeType("waymark_msgs/msg/ParameterChange");
  return t;
}
const RosType& rosLinkBytes() {
  static const RosType t = makeType("waymark_msgs/msg/LinkBytes");
  return t;
}
const RosType& rosLog() {
  static const RosType t = makeType("rcl_interfaces/msg/Log");
  return t;
}
const RosType& rosPath() {
  static const RosType t = makeType("nav_msgs/msg/Path");
  return t;
}
const RosType& rosTwist() {
  static const RosType t = makeType("geometry_msgs/msg/Twist");
  return t;
}
const RosType& rosString() {
  static const RosType t = makeType("std_msgs/msg/String");
  return t;
}

}  // namespace waymark::rec
