// A Waymark session as ROS 2 topics in an MCAP file: what each stream is called, its message
// type and its frame, in one place, for the headless recorder and the console's recorder alike.
//
//   /ceiling_camera/image_raw, /front_camera/image_raw   sensor_msgs/Image (mono8 / bgr8), or
//   /<camera>/image_raw/compressed                        sensor_msgs/CompressedImage (png, jpeg)
//   /ceiling_camera/camera_info, /front_camera/camera_info  sensor_msgs/CameraInfo
//   /scan                                                 sensor_msgs/LaserScan (frame laser)
//   /odom                                                 nav_msgs/Odometry (odom → base_link)
//   /pose                                                 geometry_msgs/PoseWithCovarianceStamped
//   (map) /sim/ground_truth                                     geometry_msgs/PoseStamped (map)
//   /ceiling_camera/codes                                 waymark_msgs/DecodedCodes
//   /ceiling_camera/code_pose                             geometry_msgs/PoseWithCovarianceStamped
//   (map) /tf, /tf_static                                       tf2_msgs/TFMessage /map
//   nav_msgs/OccupancyGrid /plan                                                 nav_msgs/Path
//   /cmd_vel                                              geometry_msgs/Twist (navigation, mission)
//   /mission/events                                       waymark_msgs/MissionEvent
//   /operator/commands                                    waymark_msgs/OperatorCommand
//   /parameters                                           waymark_msgs/ParameterChange
//   /robot/link                                           waymark_msgs/LinkBytes
//   /rosout                                               rcl_interfaces/Log
//
// Every channel carries rosbag2's whole offered QoS profile; /tf_static is transient local
// (latched) and a recording starts with it and with every camera's camera_info.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "bus/bus.h"

#include "loc/camera_model.h"
#include "map/occupancy_grid.h"
#include "record/mcap_writer.h"
#include "record/ros_msgs.h"

namespace waymark::rec {

/// Where a session's ROS messages go: an MCAP file (McapSink), or the clients of a live bridge.
class RosSink {
 public:
  virtual ~RosSink() = default;
  /// A channel's first message comes with its type and metadata (rosbag2's QoS, settings).
  virtual Status put(const std::string& topic, const RosType& type, uint64_t stamp_ns,
                     std::vector<uint8_t> data,
                     const std::map<std::string, std::string>& metadata) = 0;
};

/// ROS 2 messages into an MCAP file: a schema and a channel for each topic, the first time.
class McapSink : public RosSink {
 public:
  explicit McapSink(McapWriter& out) : out_(out) {}
  Status put(const std::string& topic, const RosType& type, uint64_t stamp_ns,
             std::vector<uint8_t> data,
             const std::map<std::string, std::string>& metadata) override;

 private:
  McapWriter& out_;
  std::map<std::string, uint16_t> channels_;
};

/// rosbag2's `offered_qos_profiles` for a channel, written as rosbag2 writes it (a YAML list of
/// one profile: history, depth, reliability, durability, deadline, lifespan, liveliness,
/// liveliness_lease_duration, avoid_ros_namespace_conventions; durations as sec/nsec, infinite
/// as rmw's INT64_MAX ns). `latched`: reliable and transient local (/tf_static); otherwise
/// reliable and volatile.
std::string rosbagQosProfile(bool latched);

/// What a ROS recorder receives from latched publishers when it subscribes: a recording starts
/// with these, so that frames and scans are tied to base_link from the first message.
struct LatchedTopics {
  std::vector<Transform> static_tf;                              // base_link → sensor mounts
  std::vector<std::pair<std::string, loc::CameraInfo>> cameras;  // camera name → calibration
};

/// The camera a frame topic belongs to: /<camera>/image_raw (raw) or
/// /<camera>/image_raw/compressed; false for any other topic.
bool cameraOfImageTopic(const std::string& topic, std::string& camera, bool& compressed);

class SessionWriter {
 public:
  explicit SessionWriter(McapWriter& out) : own_(std::make_unique<McapSink>(out)), sink_(*own_) {}
  explicit SessionWriter(RosSink& sink) : sink_(sink) {}

  /// How frames are written from now on (raw unless set: a live bridge sends the pixels).
  void setImages(const ImageRecording& r) { images_ = r; }
  const ImageRecording& images() const { return images_; }
  /// /tf_static, then each camera's camera_info, all stamped `stamp_ns`.
  Status latched(uint64_t stamp_ns, const LatchedTopics& l);

  /// A camera frame and its calibration; `camera` is "ceiling_camera" or "front_camera". With
  /// png or jpeg, the frame goes to /<camera>/image_raw/compressed; an image the encoder
  /// refuses is an error.
  Status frame(const std::string& camera, uint64_t stamp_ns, const cv::Mat& image,
               const loc::CameraInfo& info);
  /// What frame() writes for a png or jpeg frame, encoded on another thread (the recorder's
  /// pool); empty when the encoder refuses the image.
  static std::vector<uint8_t> encodeFrame(const std::string& camera, uint64_t stamp_ns,
                                          const cv::Mat& image, const ImageRecording& r);
  /// A frame encoded by encodeFrame(), with its calibration; an empty message is an error.
  Status encodedFrame(const std::string& camera, uint64_t stamp_ns, const loc::CameraInfo& info,
                      std::vector<uint8_t> message);
  Status scan(uint64_t stamp_ns, const map::Scan& scan, double range_min, double range_max,
              double scan_time_s);
  /// Wheel odometry, with odom → base_link on /tf.
  Status odometry(uint64_t stamp_ns, const Pose2D& odom, double v, double w);
  /// The fused pose in the map frame (variances in m² and rad²), with map → odom on /tf.
  Status pose(uint64_t stamp_ns, const Pose2D& map_pose, const Pose2D& odom, double var_x,
              double var_y, double var_yaw);
  Status groundTruth(uint64_t stamp_ns, const Pose2D& truth);
  /// What a camera's pipeline decoded in a frame (/<camera>/codes), and the pose those codes give
  /// on their own (/<camera>/code_pose; nothing when they give none). `settings` names the
  /// pipeline settings, kept in the channel's metadata.
  Status codes(const std::string& camera, uint64_t stamp_ns, double pipeline_ms,
               const std::vector<vision::DecodedSymbol>& decoded, const std::string& settings);
  Status codePose(const std::string& camera, uint64_t stamp_ns, const loc::PoseEstimate& e);
  Status missionEvent(uint64_t stamp_ns, const bus::MissionEvent& e);
  Status command(uint64_t stamp_ns, const bus::OperatorCommand& c);
  Status parameters(uint64_t stamp_ns, const bus::ParameterChange& c);
  Status linkBytes(uint64_t stamp_ns, const bus::LinkBytes& b);
  Status log(uint64_t stamp_ns, const bus::LogLine& l);
  /// base_link → sensor mounts, once.
  Status staticTransforms(uint64_t stamp_ns, const std::vector<Transform>& mounts);
  Status map(uint64_t stamp_ns, const map::OccupancyGrid& grid);
  Status path(uint64_t stamp_ns, const std::vector<cv::Point2d>& points);
  /// The velocity navigation (DWA) or the mission commanded (/cmd_vel).
  Status cmdVel(uint64_t stamp_ns, double v_mps, double w_radps);

 private:
  Status put(const std::string& topic, const RosType& type, uint64_t stamp_ns,
             std::vector<uint8_t> data, const std::map<std::string, std::string>& metadata = {}) {
    return sink_.put(topic, type, stamp_ns, std::move(data), metadata);
  }
  std::unique_ptr<McapSink> own_;
  RosSink& sink_;
  ImageRecording images_{ImageCoding::kRaw};
};

/// A bus message (bus/topics.h) as the session's ROS messages, by the encoder of its payload's
/// registered topic. A payload of a type no topic registers is refused (kInvalidArgument, the
/// type named), as is one whose topic the session has no encoder for (kUnsupported): nothing is
/// written.
Status writeBusMessage(SessionWriter& session, const bus::Message& m);
/// Whether writeBusMessage writes payloads of this type.
bool writesPayload(const std::type_info& payload);

/// A transform from a sensor mount (x, y, z, roll, pitch, yaw in degrees).
Transform mountTransform(uint64_t stamp_ns, const std::string& child, const loc::Mount& m);

}  // namespace waymark::rec
