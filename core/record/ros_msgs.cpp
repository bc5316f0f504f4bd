#include "record/ros_msgs.h"

#include <cmath>
#include <cstring>
#include <map>
#include <set>

#include <opencv2/imgcodecs.hpp>

#include "record/cdr.h"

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
      {"std_msgs/Header", {"builtin_interfaces/Time stamp\nstring frame_id\n", {"builtin_interfaces/Time"}}},
      {"geometry_msgs/Point", {"float64 x\nfloat64 y\nfloat64 z\n", {}}},
      {"geometry_msgs/Vector3", {"float64 x\nfloat64 y\nfloat64 z\n", {}}},
      {"geometry_msgs/Quaternion", {"float64 x\nfloat64 y\nfloat64 z\nfloat64 w\n", {}}},
      {"geometry_msgs/Pose",
       {"geometry_msgs/Point position\ngeometry_msgs/Quaternion orientation\n",
        {"geometry_msgs/Point", "geometry_msgs/Quaternion"}}},
      {"geometry_msgs/PoseWithCovariance",
       {"geometry_msgs/Pose pose\nfloat64[36] covariance\n", {"geometry_msgs/Pose"}}},
      {"geometry_msgs/Twist",
       {"geometry_msgs/Vector3 linear\ngeometry_msgs/Vector3 angular\n", {"geometry_msgs/Vector3"}}},
      {"geometry_msgs/TwistWithCovariance",
       {"geometry_msgs/Twist twist\nfloat64[36] covariance\n", {"geometry_msgs/Twist"}}},
      {"geometry_msgs/Transform",
       {"geometry_msgs/Vector3 translation\ngeometry_msgs/Quaternion rotation\n",
        {"geometry_msgs/Vector3", "geometry_msgs/Quaternion"}}},
      {"geometry_msgs/TransformStamped",
       {"std_msgs/Header header\nstring child_frame_id\ngeometry_msgs/Transform transform\n",
        {"std_msgs/Header", "geometry_msgs/Transform"}}},
      {"geometry_msgs/PoseStamped",
       {"std_msgs/Header header\ngeometry_msgs/Pose pose\n", {"std_msgs/Header", "geometry_msgs/Pose"}}},
      {"geometry_msgs/PoseWithCovarianceStamped",
       {"std_msgs/Header header\ngeometry_msgs/PoseWithCovariance pose\n",
        {"std_msgs/Header", "geometry_msgs/PoseWithCovariance"}}},
      {"std_msgs/String", {"string data\n", {}}},
      {"sensor_msgs/CompressedImage", {"std_msgs/Header header\nstring format\nuint8[] data\n", {"std_msgs/Header"}}},
      {"sensor_msgs/RegionOfInterest",
       {"uint32 x_offset\nuint32 y_offset\nuint32 height\nuint32 width\nbool do_rectify\n", {}}},
      {"sensor_msgs/Image",
       {"std_msgs/Header header\nuint32 height\nuint32 width\nstring encoding\nuint8 is_bigendian\n"
        "uint32 step\nuint8[] data\n",
        {"std_msgs/Header"}}},
      {"sensor_msgs/CameraInfo",
       {"std_msgs/Header header\nuint32 height\nuint32 width\nstring distortion_model\nfloat64[] d\n"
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
        {"std_msgs/Header", "geometry_msgs/PoseWithCovariance", "geometry_msgs/TwistWithCovariance"}}},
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
       {"string text\nuint8 version\nstring ec_level\nfloat64[8] corners\nfloat64[6] finder_centres\n", {}}},
      {"waymark_msgs/DecodedCodes",
       {"std_msgs/Header header\nstring camera\nfloat64 pipeline_ms\nwaymark_msgs/Code[] codes\n",
        {"std_msgs/Header", "waymark_msgs/Code"}}},
      // Waymark's own: a mission's event, an operator's command, a parameter table after an
      // edit, and raw link bytes (direction 0: from the device, 1: to it).
      {"waymark_msgs/MissionEvent",
       {"std_msgs/Header header\nfloat64 mission_time\nstring state\nstring text\n", {"std_msgs/Header"}}},
      {"waymark_msgs/OperatorCommand",
       {"std_msgs/Header header\nstring kind\nfloat64 v\nfloat64 w\nfloat64 x\nfloat64 y\nstring text\n",
        {"std_msgs/Header"}}},
      {"waymark_msgs/ParameterChange",
       {"std_msgs/Header header\nstring table\nstring[] names\nfloat64[] values\n", {"std_msgs/Header"}}},
      {"waymark_msgs/LinkBytes",
       {"std_msgs/Header header\nuint8 direction\nuint8[] data\n", {"std_msgs/Header"}}},
      // ROS's own log line (what /rosout carries).
      {"rcl_interfaces/Log",
       {"byte DEBUG=10\nbyte INFO=20\nbyte WARN=30\nbyte ERROR=40\nbyte FATAL=50\n"
        "builtin_interfaces/Time stamp\nuint8 level\nstring name\nstring msg\nstring file\nstring function\n"
        "uint32 line\n",
        {"builtin_interfaces/Time"}}},
      {"nav_msgs/Path",
       {"std_msgs/Header header\ngeometry_msgs/PoseStamped[] poses\n",
        {"std_msgs/Header", "geometry_msgs/PoseStamped"}}},
  };
  return d;
}

void collect(const std::string& name, std::vector<std::string>& order, std::set<std::string>& seen) {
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

void header(CdrWriter& w, const Header& h) {
  w.i32(static_cast<int32_t>(h.stamp_ns / 1000000000ull));
  w.u32(static_cast<uint32_t>(h.stamp_ns % 1000000000ull));
  w.str(h.frame_id);
}

bool readHeader(CdrReader& r, Header& h) {
  const int32_t sec = r.i32();
  const uint32_t nsec = r.u32();
  h.stamp_ns = static_cast<uint64_t>(std::max(0, sec)) * 1000000000ull + nsec;
  h.frame_id = r.str();
  return r.ok();
}

void pose(CdrWriter& w, const Pose2D& p, double z = 0) {
  w.f64(p.x);
  w.f64(p.y);
  w.f64(z);
  w.f64(0);
  w.f64(0);
  w.f64(std::sin(p.yaw / 2));
  w.f64(std::cos(p.yaw / 2));
}

void covariance(CdrWriter& w, double xx, double yy, double yawyaw) {
  for (int i = 0; i < 36; ++i) w.f64(i == 0 ? xx : i == 7 ? yy : i == 35 ? yawyaw : 0.0);
}

}  // namespace

const RosType& rosImage() { static const RosType t = makeType("sensor_msgs/msg/Image"); return t; }
const RosType& rosCameraInfo() { static const RosType t = makeType("sensor_msgs/msg/CameraInfo"); return t; }
const RosType& rosLaserScan() { static const RosType t = makeType("sensor_msgs/msg/LaserScan"); return t; }
const RosType& rosOdometry() { static const RosType t = makeType("nav_msgs/msg/Odometry"); return t; }
const RosType& rosPoseWithCovarianceStamped() { static const RosType t = makeType("geometry_msgs/msg/PoseWithCovarianceStamped"); return t; }
const RosType& rosPoseStamped() { static const RosType t = makeType("geometry_msgs/msg/PoseStamped"); return t; }
const RosType& rosTfMessage() { static const RosType t = makeType("tf2_msgs/msg/TFMessage"); return t; }
const RosType& rosOccupancyGrid() { static const RosType t = makeType("nav_msgs/msg/OccupancyGrid"); return t; }
const RosType& rosDecodedCodes() { static const RosType t = makeType("waymark_msgs/msg/DecodedCodes"); return t; }
const RosType& rosMissionEvent() { static const RosType t = makeType("waymark_msgs/msg/MissionEvent"); return t; }
const RosType& rosOperatorCommand() { static const RosType t = makeType("waymark_msgs/msg/OperatorCommand"); return t; }
const RosType& rosParameterChange() { static const RosType t = makeType("waymark_msgs/msg/ParameterChange"); return t; }
const RosType& rosLinkBytes() { static const RosType t = makeType("waymark_msgs/msg/LinkBytes"); return t; }
const RosType& rosLog() { static const RosType t = makeType("rcl_interfaces/msg/Log"); return t; }
const RosType& rosPath() { static const RosType t = makeType("nav_msgs/msg/Path"); return t; }
const RosType& rosTwist() { static const RosType t = makeType("geometry_msgs/msg/Twist"); return t; }
const RosType& rosString() { static const RosType t = makeType("std_msgs/msg/String"); return t; }

std::vector<uint8_t> encodeImage(const Header& h, const cv::Mat& image) {
  CdrWriter w;
  header(w, h);
  const int channels = image.channels();
  const size_t row = static_cast<size_t>(image.cols) * channels;
  w.u32(static_cast<uint32_t>(image.rows));
  w.u32(static_cast<uint32_t>(image.cols));
  w.str(channels == 3 ? "bgr8" : "mono8");
  w.u8(0);
  w.u32(static_cast<uint32_t>(row));
  w.count(row * image.rows);
  w.data().reserve(w.data().size() + row * image.rows);
  for (int y = 0; y < image.rows; ++y) w.bytes(image.ptr<uint8_t>(y), row);
  return std::move(w.data());
}

bool decodeImage(const uint8_t* p, size_t n, Header& h, cv::Mat& image) {
  CdrReader r(p, n);
  if (!readHeader(r, h)) return false;
  const uint32_t height = r.u32(), width = r.u32();
  const std::string encoding = r.str();
  (void)r.u8();
  const uint32_t step = r.u32();
  const size_t count = r.count(1);
  const int channels = encoding == "mono8" ? 1 : encoding == "bgr8" ? 3 : 0;
  if (!r.ok() || channels == 0 || height > 20000 || width > 20000 ||
      step < static_cast<uint64_t>(width) * channels || count != static_cast<size_t>(step) * height)
    return false;
  const uint8_t* px = r.bytes(count);
  if (!px) return false;
  if (width == 0 || height == 0) {
    image.release();
    return true;
  }
  image.create(static_cast<int>(height), static_cast<int>(width), channels == 3 ? CV_8UC3 : CV_8UC1);
  for (uint32_t y = 0; y < height; ++y)
    std::memcpy(image.ptr<uint8_t>(static_cast<int>(y)), px + static_cast<size_t>(y) * step,
                static_cast<size_t>(width) * channels);
  return true;
}

bool decodeCompressedImage(const uint8_t* p, size_t n, Header& h, cv::Mat& image) {
  CdrReader r(p, n);
  if (!readHeader(r, h)) return false;
  const std::string format = r.str();
  const size_t count = r.count(1);
  const uint8_t* data = r.ok() ? r.bytes(count) : nullptr;
  if (!data || count == 0) return false;
  // image_transport's format: "jpeg", "png", or "<encoding>; jpeg compressed <encoding>".
  if (format.find("jpeg") == std::string::npos && format.find("png") == std::string::npos) return false;
  try {
    image = cv::imdecode(cv::Mat(1, static_cast<int>(count), CV_8UC1, const_cast<uint8_t*>(data)),
                         format.find("mono") != std::string::npos ? cv::IMREAD_GRAYSCALE : cv::IMREAD_COLOR);
  } catch (const cv::Exception&) {
    return false;
  }
  return !image.empty();
}

std::vector<uint8_t> encodeCameraInfo(const Header& h, const loc::CameraInfo& c) {
  CdrWriter w;
  header(w, h);
  w.u32(static_cast<uint32_t>(c.height));
  w.u32(static_cast<uint32_t>(c.width));
  w.str("plumb_bob");
  w.count(5);
  for (double d : c.dist) w.f64(d);
  const double k[9] = {c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1};
  for (double v : k) w.f64(v);
  for (int i = 0; i < 9; ++i) w.f64(i % 4 == 0 ? 1.0 : 0.0);
  const double pm[12] = {c.fx, 0, c.cx, 0, 0, c.fy, c.cy, 0, 0, 0, 1, 0};
  for (double v : pm) w.f64(v);
  w.u32(0);
  w.u32(0);
  for (int i = 0; i < 4; ++i) w.u32(0);  // roi: the whole image
  w.boolean(false);
  return std::move(w.data());
}

std::vector<uint8_t> encodeLaserScan(const LaserScan& s) {
  CdrWriter w;
  header(w, s.header);
  for (float v : {s.angle_min, s.angle_max, s.angle_increment, s.time_increment, s.scan_time,
                  s.range_min, s.range_max})
    w.f32(v);
  w.count(s.ranges.size());
  w.f32s(s.ranges.data(), s.ranges.size());
  w.count(0);  // no intensities
  return std::move(w.data());
}

bool decodeLaserScan(const uint8_t* p, size_t n, LaserScan& s) {
  CdrReader r(p, n);
  if (!readHeader(r, s.header)) return false;
  s.angle_min = r.f32();
  s.angle_max = r.f32();
  s.angle_increment = r.f32();
  s.time_increment = r.f32();
  s.scan_time = r.f32();
  s.range_min = r.f32();
  s.range_max = r.f32();
  const size_t count = r.count(4);
  s.ranges.resize(count);
  for (size_t i = 0; i < count; ++i) s.ranges[i] = r.f32();
  r.count(4);
  return r.ok();
}

std::vector<uint8_t> encodeOdometry(const Header& h, const std::string& child, const Pose2D& p,
                                    double v, double w_rad) {
  CdrWriter w;
  header(w, h);
  w.str(child);
  pose(w, p);
  covariance(w, 0, 0, 0);
  for (double x : {v, 0.0, 0.0, 0.0, 0.0, w_rad}) w.f64(x);
  covariance(w, 0, 0, 0);
  return std::move(w.data());
}

std::vector<uint8_t> encodePoseWithCovariance(const Header& h, const Pose2D& p, double var_x,
                                              double var_y, double var_yaw) {
  CdrWriter w;
  header(w, h);
  pose(w, p);
  covariance(w, var_x, var_y, var_yaw);
  return std::move(w.data());
}

std::vector<uint8_t> encodePoseStamped(const Header& h, const Pose2D& p) {
  CdrWriter w;
  header(w, h);
  pose(w, p);
  return std::move(w.data());
}

Transform planarTransform(const Header& h, const std::string& child, const Pose2D& p, double z) {
  Transform t;
  t.header = h;
  t.child_frame_id = child;
  t.x = p.x;
  t.y = p.y;
  t.z = z;
  t.qz = std::sin(p.yaw / 2);
  t.qw = std::cos(p.yaw / 2);
  return t;
}

std::vector<uint8_t> encodeTf(const std::vector<Transform>& transforms) {
  CdrWriter w;
  w.count(transforms.size());
  for (const Transform& t : transforms) {
    header(w, t.header);
    w.str(t.child_frame_id);
    for (double v : {t.x, t.y, t.z, t.qx, t.qy, t.qz, t.qw}) w.f64(v);
  }
  return std::move(w.data());
}

std::vector<uint8_t> encodeOccupancyGrid(const Header& h, double resolution, uint32_t width,
                                         uint32_t height, const Pose2D& origin,
                                         const std::vector<int8_t>& cells) {
  CdrWriter w;
  header(w, h);
  w.i32(static_cast<int32_t>(h.stamp_ns / 1000000000ull));  // map_load_time
  w.u32(static_cast<uint32_t>(h.stamp_ns % 1000000000ull));
  w.f32(static_cast<float>(resolution));
  w.u32(width);
  w.u32(height);
  pose(w, origin);
  w.count(cells.size());
  w.bytes(reinterpret_cast<const uint8_t*>(cells.data()), cells.size());
  return std::move(w.data());
}

std::vector<uint8_t> encodePath(const Header& h, const std::vector<Pose2D>& poses) {
  CdrWriter w;
  header(w, h);
  w.count(poses.size());
  for (const Pose2D& p : poses) {
    header(w, h);
    pose(w, p);
  }
  return std::move(w.data());
}

std::vector<uint8_t> encodeTwist(double v, double w) {
  CdrWriter c;
  for (double x : {v, 0.0, 0.0}) c.f64(x);  // linear
  for (double x : {0.0, 0.0, w}) c.f64(x);  // angular
  return std::move(c.data());
}

std::vector<uint8_t> encodeTriggerResponse(bool success, const std::string& message) {
  CdrWriter c;
  c.boolean(success);
  c.str(message);
  return std::move(c.data());
}

bool decodeTriggerResponse(const uint8_t* p, size_t n, bool& success, std::string& message) {
  CdrReader r(p, n);
  success = r.u8() != 0;
  message = r.str();
  return r.ok();
}

std::vector<uint8_t> encodeEmpty() {
  CdrWriter c;
  c.u8(0);  // structure_needs_at_least_one_member
  return std::move(c.data());
}

std::vector<uint8_t> encodeString(const std::string& s) {
  CdrWriter c;
  c.str(s);
  return std::move(c.data());
}

bool decodeString(const uint8_t* p, size_t n, std::string& s) {
  CdrReader r(p, n);
  s = r.str();
  return r.ok();
}

bool decodeTwist(const uint8_t* p, size_t n, double& v, double& w) {
  CdrReader r(p, n);
  double x[6];
  for (double& e : x) e = r.f64();
  v = x[0];
  w = x[5];
  return r.ok() && std::isfinite(v) && std::isfinite(w);
}

std::vector<uint8_t> encodeDecodedCodes(const Header& h, const std::string& camera, double pipeline_ms,
                                        const std::vector<vision::DecodedSymbol>& codes) {
  CdrWriter w;
  header(w, h);
  w.str(camera);
  w.f64(pipeline_ms);
  w.count(codes.size());
  for (const vision::DecodedSymbol& c : codes) {
    w.str(c.text);
    w.u8(static_cast<uint8_t>(c.version));
    w.str(c.ec_level);
    for (const cv::Point2f& q : c.corners) {
      w.f64(q.x);
      w.f64(q.y);
    }
    for (const cv::Point2f& q : c.finder_centres) {
      w.f64(q.x);
      w.f64(q.y);
    }
  }
  return std::move(w.data());
}

bool decodeDecodedCodes(const uint8_t* p, size_t n, Header& h, std::string& camera, double& pipeline_ms,
                        std::vector<vision::DecodedSymbol>& codes) {
  CdrReader r(p, n);
  if (!readHeader(r, h)) return false;
  camera = r.str();
  pipeline_ms = r.f64();
  const size_t count = r.count(4 + 1 + 4 + 14 * 8);
  codes.assign(count, {});
  for (vision::DecodedSymbol& c : codes) {
    c.text = r.str();
    c.version = r.u8();
    c.ec_level = r.str();
    for (cv::Point2f& q : c.corners) {
      q.x = static_cast<float>(r.f64());
      q.y = static_cast<float>(r.f64());
    }
    for (cv::Point2f& q : c.finder_centres) {
      q.x = static_cast<float>(r.f64());
      q.y = static_cast<float>(r.f64());
    }
  }
  return r.ok();
}

bool decodeCameraInfo(const uint8_t* p, size_t n, Header& h, loc::CameraInfo& c) {
  CdrReader r(p, n);
  if (!readHeader(r, h)) return false;
  c.height = static_cast<int>(r.u32());
  c.width = static_cast<int>(r.u32());
  const std::string model = r.str();
  const size_t nd = r.count(8);
  double d[5] = {0, 0, 0, 0, 0};
  for (size_t i = 0; i < nd; ++i) {
    const double v = r.f64();
    if (i < 5) d[i] = v;
  }
  double k[9];
  for (double& v : k) v = r.f64();
  if (!r.ok() || (model != "plumb_bob" && model != "none") || !(k[0] > 0) || !(k[4] > 0)) return false;
  c.fx = k[0];
  c.cx = k[2];
  c.fy = k[4];
  c.cy = k[5];
  for (int i = 0; i < 5; ++i) c.dist[i] = d[i];
  return true;
}

namespace {

// A geometry_msgs/Pose as a planar pose, and the covariance after it when there is one.
void readPose(CdrReader& r, Pose2D& pose, bool with_covariance) {
  pose.x = r.f64();
  pose.y = r.f64();
  (void)r.f64();
  const double qx = r.f64(), qy = r.f64(), qz = r.f64(), qw = r.f64();
  (void)qx;
  (void)qy;
  pose.yaw = 2 * std::atan2(qz, qw);
  if (with_covariance)
    for (int i = 0; i < 36; ++i) (void)r.f64();
}

}  // namespace

bool decodePose(const uint8_t* p, size_t n, bool with_covariance, Header& h, Pose2D& pose) {
  CdrReader r(p, n);
  if (!readHeader(r, h)) return false;
  readPose(r, pose, with_covariance);
  return r.ok();
}

bool decodeOdometry(const uint8_t* p, size_t n, Header& h, Pose2D& pose, double& v, double& w) {
  CdrReader r(p, n);
  if (!readHeader(r, h)) return false;
  (void)r.str();  // child_frame_id
  readPose(r, pose, true);
  double twist[6];
  for (double& x : twist) x = r.f64();
  v = twist[0];
  w = twist[5];
  return r.ok();
}

std::vector<uint8_t> encodeMissionEvent(const Header& h, const bus::MissionEvent& e) {
  CdrWriter w;
  header(w, h);
  w.f64(e.mission_time_s);
  w.str(e.state);
  w.str(e.text);
  return std::move(w.data());
}

bool decodeMissionEvent(const uint8_t* p, size_t n, Header& h, bus::MissionEvent& e) {
  CdrReader r(p, n);
  if (!readHeader(r, h)) return false;
  e.mission_time_s = r.f64();
  e.state = r.str();
  e.text = r.str();
  return r.ok();
}

std::vector<uint8_t> encodeOperatorCommand(const Header& h, const bus::OperatorCommand& c) {
  CdrWriter w;
  header(w, h);
  w.str(c.kind);
  for (double v : {c.v, c.w, c.x, c.y}) w.f64(v);
  w.str(c.text);
  return std::move(w.data());
}

std::vector<uint8_t> encodeParameterChange(const Header& h, const bus::ParameterChange& c) {
  CdrWriter w;
  header(w, h);
  w.str(c.table);
  w.count(c.names.size());
  for (const std::string& s : c.names) w.str(s);
  w.count(c.values.size());
  for (double v : c.values) w.f64(v);
  return std::move(w.data());
}

std::vector<uint8_t> encodeLinkBytes(const Header& h, const bus::LinkBytes& b) {
  CdrWriter w;
  header(w, h);
  w.u8(b.to_device ? 1 : 0);
  w.count(b.data.size());
  w.bytes(b.data.data(), b.data.size());
  return std::move(w.data());
}

bool decodeLinkBytes(const uint8_t* p, size_t n, Header& h, bus::LinkBytes& b) {
  CdrReader r(p, n);
  if (!readHeader(r, h)) return false;
  b.to_device = r.u8() != 0;
  const size_t count = r.count(1);
  const uint8_t* d = r.ok() ? r.bytes(count) : nullptr;
  if (!d && count) return false;
  b.data.assign(d, d + count);
  return r.ok();
}

std::vector<uint8_t> encodeLog(uint64_t stamp_ns, const bus::LogLine& l) {
  CdrWriter w;
  w.i32(static_cast<int32_t>(stamp_ns / 1000000000ull));
  w.u32(static_cast<uint32_t>(stamp_ns % 1000000000ull));
  w.u8(l.level);
  w.str(l.name);
  w.str(l.text);
  w.str("");  // file
  w.str("");  // function
  w.u32(0);   // line
  return std::move(w.data());
}

bool decodeLog(const uint8_t* p, size_t n, bus::LogLine& l) {
  CdrReader r(p, n);
  (void)r.i32();
  (void)r.u32();
  l.level = r.u8();
  l.name = r.str();
  l.text = r.str();
  return r.ok();
}

}  // namespace waymark::rec
