#include "record/session_writer.h"

#include "bus/topics.h"

#include <cmath>
#include <cstdlib>
#include <functional>

#include <cxxabi.h>

#include <Eigen/Geometry>

namespace waymark::rec {

std::string rosbagQosProfile(bool latched) {
  // rmw's enums: history 3 unknown (an offered profile does not say), reliability 1 reliable,
  // durability 1 transient local / 2 volatile, liveliness 1 automatic; an infinite duration is
  // RMW_DURATION_INFINITE, INT64_MAX ns, as sec and nsec.
  const std::string inf = "    sec: 9223372036\n    nsec: 854775807\n";
  return std::string("- history: 3\n  depth: 0\n  reliability: 1\n  durability: ") +
         (latched ? "1" : "2") + "\n  deadline:\n" + inf + "  lifespan:\n" + inf +
         "  liveliness: 1\n  liveliness_lease_duration:\n" + inf +
         "  avoid_ros_namespace_conventions: false";
}

bool cameraOfImageTopic(const std::string& topic, std::string& camera, bool& compressed) {
  const auto slash = topic.find('/', 1);
  if (topic.empty() || topic[0] != '/' || slash == std::string::npos) return false;
  const std::string rest = topic.substr(slash);
  if (rest != bus::kImage.name && rest != bus::kCompressedImage.name) return false;
  camera = topic.substr(1, slash - 1);
  compressed = rest != bus::kImage.name;
  return true;
}

Status McapSink::put(const std::string& topic, const RosType& type, uint64_t stamp_ns,
                     std::vector<uint8_t> data,
                     const std::map<std::string, std::string>& metadata) {
  auto it = channels_.find(topic);
  if (it == channels_.end()) {
    const uint16_t schema = out_.addSchema(type.name, "ros2msg", type.definition);
    // rosbag2 records each channel's QoS; the ROS 2 tools read it back when they replay.
    std::map<std::string, std::string> md = metadata;
    if (!md.count("offered_qos_profiles")) md["offered_qos_profiles"] = rosbagQosProfile(false);
    it = channels_.emplace(topic, out_.addChannel(topic, schema, "cdr", md)).first;
  }
  return out_.write(it->second, stamp_ns, data);
}

Status SessionWriter::frame(const std::string& camera, uint64_t stamp_ns, const cv::Mat& image,
                            const loc::CameraInfo& info) {
  if (images_.coding != ImageCoding::kRaw)
    return encodedFrame(camera, stamp_ns, info, encodeFrame(camera, stamp_ns, image, images_));
  const Header h{stamp_ns, camera + "_optical_frame"};
  // The calibration first: a reader has it before the frame it belongs to.
  Status st =
      put(bus::kCameraInfo.on(camera), rosCameraInfo(), stamp_ns, encodeCameraInfo(h, info));
  if (st) st = put(bus::kImage.on(camera), rosImage(), stamp_ns, encodeImage(h, image));
  return st;
}

std::vector<uint8_t> SessionWriter::encodeFrame(const std::string& camera, uint64_t stamp_ns,
                                                const cv::Mat& image, const ImageRecording& r) {
  return encodeCompressedImage({stamp_ns, camera + "_optical_frame"}, image, r);
}

Status SessionWriter::encodedFrame(const std::string& camera, uint64_t stamp_ns,
                                   const loc::CameraInfo& info, std::vector<uint8_t> message) {
  if (message.empty())
    return {StatusCode::kInvalidArgument,
            "the " + imageRecordingName(images_) + " encoder refused a frame", camera};
  Status st = put(bus::kCameraInfo.on(camera), rosCameraInfo(), stamp_ns,
                  encodeCameraInfo({stamp_ns, camera + "_optical_frame"}, info));
  if (st)
    st = put(bus::kCompressedImage.on(camera), rosCompressedImage(), stamp_ns, std::move(message));
  return st;
}

Status SessionWriter::latched(uint64_t stamp_ns, const LatchedTopics& l) {
  Status st = l.static_tf.empty() ? Status::ok() : staticTransforms(stamp_ns, l.static_tf);
  for (const auto& [camera, info] : l.cameras) {
    if (!st) break;
    st = put(bus::kCameraInfo.on(camera), rosCameraInfo(), stamp_ns,
             encodeCameraInfo({stamp_ns, camera + "_optical_frame"}, info));
  }
  return st;
}

Status SessionWriter::scan(uint64_t stamp_ns, const map::Scan& s, double range_min,
                           double range_max, double scan_time_s) {
  LaserScan m;
  m.header = {stamp_ns, "laser"};
  m.angle_min = static_cast<float>(s.angle_min);
  m.angle_increment = static_cast<float>(s.angle_increment);
  m.angle_max = static_cast<float>(
      s.angle_min + s.angle_increment * (s.ranges_m.empty() ? 0 : s.ranges_m.size() - 1));
  m.scan_time = static_cast<float>(scan_time_s);
  m.time_increment = s.ranges_m.empty() ? 0.f : static_cast<float>(scan_time_s / s.ranges_m.size());
  m.range_min = static_cast<float>(range_min);
  m.range_max = static_cast<float>(range_max);
  m.ranges = s.ranges_m;
  // REP 117: no return (0, an error code) is NaN; a reading beyond range_max is +Inf (nothing
  // within range), one below range_min is -Inf (too close to measure).
  for (float& r : m.ranges) {
    if (!(r > 0))
      r = std::nanf("");
    else if (r > m.range_max)
      r = INFINITY;
    else if (r < m.range_min)
      r = -INFINITY;
  }
  return put(bus::kScan.name, rosLaserScan(), stamp_ns, encodeLaserScan(m));
}

Status SessionWriter::odometry(uint64_t stamp_ns, const Pose2D& odom, double v, double w) {
  const Header h{stamp_ns, "odom"};
  Status st =
      put(bus::kOdom.name, rosOdometry(), stamp_ns, encodeOdometry(h, "base_link", odom, v, w));
  if (st)
    st = put(bus::kTf.name, rosTfMessage(), stamp_ns,
             encodeTf({planarTransform(h, "base_link", odom)}));
  return st;
}

Status SessionWriter::pose(uint64_t stamp_ns, const Pose2D& p, const Pose2D& odom, double var_x,
                           double var_y, double var_yaw) {
  const Header h{stamp_ns, "map"};
  Status st = put(bus::kPose.name, rosPoseWithCovarianceStamped(), stamp_ns,
                  encodePoseWithCovariance(h, p, var_x, var_y, var_yaw));
  // map → odom = map → base_link ∘ (odom → base_link)⁻¹
  const double d = p.yaw - odom.yaw, c = std::cos(d), s = std::sin(d);
  const Pose2D m2o{p.x - (c * odom.x - s * odom.y), p.y - (s * odom.x + c * odom.y), d};
  if (st)
    st = put(bus::kTf.name, rosTfMessage(), stamp_ns, encodeTf({planarTransform(h, "odom", m2o)}));
  return st;
}

Status SessionWriter::groundTruth(uint64_t stamp_ns, const Pose2D& truth) {
  return put(bus::kGroundTruth.name, rosPoseStamped(), stamp_ns,
             encodePoseStamped({stamp_ns, "map"}, truth));
}

Status SessionWriter::missionEvent(uint64_t stamp_ns, const bus::MissionEvent& e) {
  return put(bus::kMissionEvents.name, rosMissionEvent(), stamp_ns,
             encodeMissionEvent({stamp_ns, ""}, e));
}

Status SessionWriter::command(uint64_t stamp_ns, const bus::OperatorCommand& c) {
  return put(bus::kCommands.name, rosOperatorCommand(), stamp_ns,
             encodeOperatorCommand({stamp_ns, ""}, c));
}

Status SessionWriter::parameters(uint64_t stamp_ns, const bus::ParameterChange& c) {
  return put(bus::kParameters.name, rosParameterChange(), stamp_ns,
             encodeParameterChange({stamp_ns, ""}, c));
}

Status SessionWriter::linkBytes(uint64_t stamp_ns, const bus::LinkBytes& b) {
  return put(bus::kRobotLink.name, rosLinkBytes(), stamp_ns,
             encodeLinkBytes({stamp_ns, "robot_link"}, b));
}

Status SessionWriter::log(uint64_t stamp_ns, const bus::LogLine& l) {
  return put(bus::kLog.name, rosLog(), stamp_ns, encodeLog(stamp_ns, l));
}

Status SessionWriter::codes(const std::string& camera, uint64_t stamp_ns, double pipeline_ms,
                            const std::vector<vision::DecodedSymbol>& decoded,
                            const std::string& settings) {
  const std::string topic = bus::kCodes.on(camera);
  return put(
      topic, rosDecodedCodes(), stamp_ns,
      encodeDecodedCodes({stamp_ns, camera + "_optical_frame"}, camera, pipeline_ms, decoded),
      {{"pipeline_settings", settings}});
}

Status SessionWriter::codePose(const std::string& camera, uint64_t stamp_ns,
                               const loc::PoseEstimate& e) {
  if (!e.status) return Status::ok();
  return put(bus::kCodePose.on(camera), rosPoseWithCovarianceStamped(), stamp_ns,
             encodePoseWithCovariance({stamp_ns, "map"}, e.pose, e.covariance(0, 0),
                                      e.covariance(1, 1), e.covariance(2, 2)));
}

Status SessionWriter::staticTransforms(uint64_t stamp_ns, const std::vector<Transform>& mounts) {
  // /tf_static is latched in ROS 2 (transient local); the bag records that QoS.
  return put(bus::kTfStatic.name, rosTfMessage(), stamp_ns, encodeTf(mounts),
             {{"offered_qos_profiles", rosbagQosProfile(bus::kTfStatic.latched)}});
}

Status SessionWriter::map(uint64_t stamp_ns, const map::OccupancyGrid& grid) {
  std::vector<int8_t> cells(static_cast<size_t>(grid.width()) * grid.height());
  for (int y = 0; y < grid.height(); ++y)
    for (int x = 0; x < grid.width(); ++x) {
      const map::CellState st = grid.state(x, y);
      cells[static_cast<size_t>(y) * grid.width() + x] =
          st == map::CellState::kUnknown
              ? -1
              : static_cast<int8_t>(std::lround(100 * grid.probability(x, y)));
    }
  const Pose2D origin{grid.origin().x, grid.origin().y, 0};
  return put(
      bus::kMap.name, rosOccupancyGrid(), stamp_ns,
      encodeOccupancyGrid({stamp_ns, "map"}, grid.resolution(), static_cast<uint32_t>(grid.width()),
                          static_cast<uint32_t>(grid.height()), origin, cells));
}

Status SessionWriter::path(uint64_t stamp_ns, const std::vector<cv::Point2d>& points) {
  std::vector<Pose2D> poses;
  for (size_t i = 0; i < points.size(); ++i) {
    const cv::Point2d d = i + 1 < points.size()
                              ? points[i + 1] - points[i]
                              : (i > 0 ? points[i] - points[i - 1] : cv::Point2d(1, 0));
    poses.push_back({points[i].x, points[i].y, std::atan2(d.y, d.x)});
  }
  return put(bus::kPlan.name, rosPath(), stamp_ns, encodePath({stamp_ns, "map"}, poses));
}

Status SessionWriter::cmdVel(uint64_t stamp_ns, double v, double w) {
  return put(bus::kCmdVel.name, rosTwist(), stamp_ns, encodeTwist(v, w));
}

namespace {

/// How a payload of a registered topic becomes the session's ROS messages.
struct Encoder {
  const std::type_info* payload;
  std::function<Status(SessionWriter&, const bus::Message&)> write;
};

template <class T, class F>
Encoder on(const bus::Topic<T>&, F f) {
  return {&typeid(T),
          [f](SessionWriter& s, const bus::Message& m) { return f(s, m.stamp_ns, *m.as<T>()); }};
}

using S = SessionWriter;

// One encoder per topic of bus/topics.h that carries a payload on the bus.
const std::vector<Encoder>& encoders() {
  static const std::vector<Encoder> all = {
      on(bus::kImage,
         [](S& s, uint64_t t, const bus::CameraFrame& f) {
           return s.frame(f.camera, t, f.image, f.info);
         }),
      on(bus::kCodes,
         [](S& s, uint64_t t, const bus::DecodedCodes& c) {
           return s.codes(c.camera, t, c.pipeline_ms, c.decoded, c.settings);
         }),
      on(bus::kCodePose,
         [](S& s, uint64_t t, const bus::CodePose& p) {
           return s.codePose(p.camera, t, p.estimate);
         }),
      on(bus::kScan,
         [](S& s, uint64_t t, const bus::LaserScan& l) {
           return s.scan(t, l.scan, l.range_min_m, l.range_max_m, l.scan_time_s);
         }),
      on(bus::kOdom,
         [](S& s, uint64_t t, const bus::Odometry& o) {
           return s.odometry(t, o.pose, o.v_mps, o.w_radps);
         }),
      on(bus::kPose,
         [](S& s, uint64_t t, const bus::FusedPose& p) {
           return s.pose(t, p.pose, p.odom, p.covariance(0, 0), p.covariance(1, 1),
                         p.covariance(2, 2));
         }),
      on(bus::kMap, [](S& s, uint64_t t, const bus::MapUpdate& g) { return s.map(t, g.grid); }),
      on(bus::kPlan, [](S& s, uint64_t t, const bus::PlanUpdate& p) { return s.path(t, p.path); }),
      on(bus::kCmdVel,
         [](S& s, uint64_t t, const bus::VelocityCommand& v) {
           return s.cmdVel(t, v.v_mps, v.w_radps);
         }),
      on(bus::kGroundTruth,
         [](S& s, uint64_t t, const bus::GroundTruth& g) { return s.groundTruth(t, g.pose); }),
      on(bus::kMissionEvents,
         [](S& s, uint64_t t, const bus::MissionEvent& e) { return s.missionEvent(t, e); }),
      on(bus::kCommands,
         [](S& s, uint64_t t, const bus::OperatorCommand& c) { return s.command(t, c); }),
      on(bus::kParameters,
         [](S& s, uint64_t t, const bus::ParameterChange& c) { return s.parameters(t, c); }),
      on(bus::kRobotLink,
         [](S& s, uint64_t t, const bus::LinkBytes& b) { return s.linkBytes(t, b); }),
      on(bus::kLog, [](S& s, uint64_t t, const bus::LogLine& l) { return s.log(t, l); }),
  };
  return all;
}

std::string typeName(const std::type_info& t) {
  int st = 0;
  char* d = abi::__cxa_demangle(t.name(), nullptr, nullptr, &st);
  std::string name = st == 0 && d ? d : t.name();
  std::free(d);
  return name;
}

}  // namespace

bool writesPayload(const std::type_info& payload) {
  for (const Encoder& e : encoders())
    if (*e.payload == payload) return true;
  return false;
}

Status writeBusMessage(SessionWriter& session, const bus::Message& m) {
  if (!m.type) return {StatusCode::kInvalidArgument, "a message without a payload", m.topic};
  for (const Encoder& e : encoders())
    if (*e.payload == *m.type) return e.write(session, m);
  const bus::TopicInfo* t = bus::topicOfPayload(*m.type);
  if (t)
    return {StatusCode::kUnsupported,
            std::string("the recording has no encoder for ") + t->name + "'s " + t->payload_name,
            m.topic};
  return {StatusCode::kInvalidArgument,
          "a payload of type " + typeName(*m.type) + ", which no topic of bus/topics.h registers",
          m.topic};
}

Transform mountTransform(uint64_t stamp_ns, const std::string& child, const loc::Mount& m) {
  const Eigen::Isometry3d t = m.transform();
  const Eigen::Quaterniond q(t.linear());
  Transform out;
  out.header = {stamp_ns, "base_link"};
  out.child_frame_id = child;
  out.x = m.x;
  out.y = m.y;
  out.z = m.z;
  out.qx = q.x();
  out.qy = q.y();
  out.qz = q.z();
  out.qw = q.w();
  return out;
}

}  // namespace waymark::rec
