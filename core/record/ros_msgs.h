// The ROS 2 messages Waymark records, as CDR, with their ros2msg schemas (the .msg definitions of
// the ROS 2 interfaces, each followed by the definitions it uses), so that a recording opens in
// the ROS 2 tools and in Foxglove as it is. Frames follow REP-105: map → odom → base_link →
// sensors.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "bus/topics.h"
#include "loc/camera_model.h"
#include "loc/pose_from_codes.h"
#include "vision/qr_pipeline.h"

namespace waymark::rec {

/// A message type: its name (pkg/msg/Type) and its ros2msg schema text.
struct RosType {
  const char* name;
  std::string definition;
};

const RosType& rosImage();                      // sensor_msgs/msg/Image
const RosType& rosCompressedImage();            // sensor_msgs/msg/CompressedImage
const RosType& rosCameraInfo();                 // sensor_msgs/msg/CameraInfo
const RosType& rosLaserScan();                  // sensor_msgs/msg/LaserScan
const RosType& rosOdometry();                   // nav_msgs/msg/Odometry
const RosType& rosPoseWithCovarianceStamped();  // geometry_msgs/msg/PoseWithCovarianceStamped
const RosType& rosPoseStamped();                // geometry_msgs/msg/PoseStamped
const RosType& rosTfMessage();                  // tf2_msgs/msg/TFMessage
const RosType& rosOccupancyGrid();              // nav_msgs/msg/OccupancyGrid
const RosType& rosPath();                       // nav_msgs/msg/Path
const RosType& rosTwist();                      // geometry_msgs/msg/Twist
const RosType& rosDecodedCodes();               // waymark_msgs/msg/DecodedCodes
const RosType& rosMissionEvent();               // waymark_msgs/msg/MissionEvent
const RosType& rosOperatorCommand();            // waymark_msgs/msg/OperatorCommand
const RosType& rosParameterChange();            // waymark_msgs/msg/ParameterChange
const RosType& rosLinkBytes();                  // waymark_msgs/msg/LinkBytes
const RosType& rosLog();                        // rcl_interfaces/msg/Log
const RosType& rosString();                     // std_msgs/msg/String

struct Header {
  uint64_t stamp_ns = 0;
  std::string frame_id;
};

/// A planar pose (x, y, yaw), written as ROS's 3-D pose: z = 0, rotation about z.
using Pose2D = loc::Pose2D;

struct Transform {
  Header header;
  std::string child_frame_id;
  double x = 0, y = 0, z = 0;
  double qx = 0, qy = 0, qz = 0, qw = 1;
};

/// A frame as sensor_msgs/Image, the exact pixels: CV_8UC1 as mono8, CV_8UC3 (BGR) as bgr8.
std::vector<uint8_t> encodeImage(const Header& h, const cv::Mat& image);
std::vector<uint8_t> encodeCameraInfo(const Header& h, const loc::CameraInfo& c);

/// How a recording keeps its frames: the exact pixels (sensor_msgs/Image), or compressed
/// (sensor_msgs/CompressedImage) as lossless png or as jpeg at a quality.
enum class ImageCoding { kRaw, kPng, kJpeg };
struct ImageRecording {
  ImageCoding coding = ImageCoding::kPng;  // png: lossless, a re-tune sees the same pixels
  int jpeg_quality = 90;                   // 1-100; 90 keeps small codes readable
  int png_level = 1;  // zlib level 1-9 (Huffman-only coding: the level barely matters)
  // png is written by libpng with the Average row filter (record/png_encoder.h), jpeg by
  // OpenCV with optimized Huffman tables.
};
/// "raw", "png", "jpeg" or "jpeg:Q" (Q 1-100); false for anything else.
bool parseImageRecording(const std::string& text, ImageRecording& out);
std::string imageRecordingName(const ImageRecording& r);
/// A frame as sensor_msgs/CompressedImage, `format` as image_transport's compressed plugin
/// writes it ("mono8; png compressed mono8", "bgr8; jpeg compressed bgr8"); `r` must not be raw.
/// Empty when the encoder fails or the image is not CV_8UC1 or CV_8UC3.
std::vector<uint8_t> encodeCompressedImage(const Header& h, const cv::Mat& image,
                                           const ImageRecording& r);
struct LaserScan {
  Header header;
  float angle_min = 0, angle_max = 0, angle_increment = 0, time_increment = 0, scan_time = 0;
  float range_min = 0, range_max = 0;
  std::vector<float> ranges;  // NaN where nothing was returned
};
std::vector<uint8_t> encodeLaserScan(const LaserScan& s);
/// Odometry in `header.frame_id` for `child`: pose, and twist (v forward, w about z).
std::vector<uint8_t> encodeOdometry(const Header& h, const std::string& child, const Pose2D& p,
                                    double v, double w);
/// A pose with its covariance over x, y and yaw (the other diagonal terms are 0).
std::vector<uint8_t> encodePoseWithCovariance(const Header& h, const Pose2D& p, double var_x,
                                              double var_y, double var_yaw);
std::vector<uint8_t> encodePoseStamped(const Header& h, const Pose2D& p);
std::vector<uint8_t> encodeTf(const std::vector<Transform>& transforms);
/// An occupancy grid: values 0–100, −1 unknown, row-major from the origin's corner.
std::vector<uint8_t> encodeOccupancyGrid(const Header& h, double resolution, uint32_t width,
                                         uint32_t height, const Pose2D& origin,
                                         const std::vector<int8_t>& cells);
std::vector<uint8_t> encodePath(const Header& h, const std::vector<Pose2D>& poses);
/// A planar robot's velocity command: linear.x (m/s) and angular.z (rad/s), as on ROS's /cmd_vel.
std::vector<uint8_t> encodeTwist(double v_mps, double w_radps);
/// A std_srvs/srv/Trigger response (the agent's services answer with it).
std::vector<uint8_t> encodeTriggerResponse(bool success, const std::string& message);
/// A Twist's linear.x and angular.z (what a planar robot takes of a /cmd_vel); false when the
/// bytes are not a whole Twist or a value is not finite.
bool decodeTwist(const uint8_t* p, size_t n, double& v_mps, double& w_radps);

/// The codes one frame decoded: each code's text, version, EC level, corners (TL, TR, BR, BL,
/// image px, pixel-edge convention) and finder centres, and the pipeline's time for the frame.
std::vector<uint8_t> encodeDecodedCodes(const Header& h, const std::string& camera,
                                        double pipeline_ms,
                                        const std::vector<vision::DecodedSymbol>& codes);

/// Waymark's events, commands, parameter changes and raw link bytes.
std::vector<uint8_t> encodeMissionEvent(const Header& h, const bus::MissionEvent& e);
std::vector<uint8_t> encodeOperatorCommand(const Header& h, const bus::OperatorCommand& c);
std::vector<uint8_t> encodeParameterChange(const Header& h, const bus::ParameterChange& c);
std::vector<uint8_t> encodeLinkBytes(const Header& h, const bus::LinkBytes& b);
bool decodeLinkBytes(const uint8_t* p, size_t n, Header& h, bus::LinkBytes& b);
/// A log line as ROS's /rosout carries it.
std::vector<uint8_t> encodeLog(uint64_t stamp_ns, const bus::LogLine& l);
bool decodeLog(const uint8_t* p, size_t n, bus::LogLine& l);

/// Reading back what Waymark replays; false for a malformed message.
bool decodeMissionEvent(const uint8_t* p, size_t n, Header& h, bus::MissionEvent& e);
bool decodeImage(const uint8_t* p, size_t n, Header& h, cv::Mat& image);
/// sensor_msgs/msg/CompressedImage (jpeg or png, as image_transport's compressed plugin sends).
bool decodeCompressedImage(const uint8_t* p, size_t n, Header& h, cv::Mat& image);
/// std_srvs/srv/Trigger's response.
bool decodeTriggerResponse(const uint8_t* p, size_t n, bool& success, std::string& message);
/// std_msgs/msg/Empty, and an empty request (std_srvs/srv/Trigger's).
std::vector<uint8_t> encodeEmpty();
/// std_msgs/msg/String.
std::vector<uint8_t> encodeString(const std::string& s);
bool decodeString(const uint8_t* p, size_t n, std::string& s);
bool decodeLaserScan(const uint8_t* p, size_t n, LaserScan& s);
bool decodeCameraInfo(const uint8_t* p, size_t n, Header& h, loc::CameraInfo& c);
/// PoseStamped, or PoseWithCovarianceStamped (`with_covariance`), as a planar pose.
bool decodePose(const uint8_t* p, size_t n, bool with_covariance, Header& h, Pose2D& pose);
/// Odometry as a planar pose and its twist (v forward, w about z).
bool decodeOdometry(const uint8_t* p, size_t n, Header& h, Pose2D& pose, double& v, double& w);
bool decodeDecodedCodes(const uint8_t* p, size_t n, Header& h, std::string& camera,
                        double& pipeline_ms, std::vector<vision::DecodedSymbol>& codes);

Transform planarTransform(const Header& h, const std::string& child, const Pose2D& p, double z = 0);

}  // namespace waymark::rec
