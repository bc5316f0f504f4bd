#include "record/ros_msgs.h"

#include "record/png_encoder.h"

#include <cmath>
#include <cstring>

#include <opencv2/imgcodecs.hpp>

#include "record/cdr.h"

namespace waymark::rec {
namespace {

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
  image.create(static_cast<int>(height), static_cast<int>(width),
               channels == 3 ? CV_8UC3 : CV_8UC1);
  for (uint32_t y = 0; y < height; ++y)
    std::memcpy(image.ptr<uint8_t>(static_cast<int>(y)), px + static_cast<size_t>(y) * step,
                static_cast<size_t>(width) * channels);
  return true;
}

bool parseImageRecording(const std::string& text, ImageRecording& out) {
  ImageRecording r = out;
  if (text == "raw")
    r.coding = ImageCoding::kRaw;
  else if (text == "png")
    r.coding = ImageCoding::kPng;
  else if (text.rfind("jpeg", 0) == 0) {
    r.coding = ImageCoding::kJpeg;
    if (text.size() > 4) {
      if (text[4] != ':' || text.size() < 6 || text.size() > 8) return false;
      int q = 0;
      for (size_t i = 5; i < text.size(); ++i) {
        if (text[i] < '0' || text[i] > '9') return false;
        q = q * 10 + (text[i] - '0');
      }
      if (q < 1 || q > 100) return false;
      r.jpeg_quality = q;
    }
  } else {
    return false;
  }
  out = r;
  return true;
}

std::string imageRecordingName(const ImageRecording& r) {
  switch (r.coding) {
    case ImageCoding::kRaw:
      return "raw";
    case ImageCoding::kPng:
      return "png";
    case ImageCoding::kJpeg:
      return "jpeg:" + std::to_string(r.jpeg_quality);
  }
  return "?";
}

std::vector<uint8_t> encodeCompressedImage(const Header& h, const cv::Mat& image,
                                           const ImageRecording& r) {
  if (image.empty() || r.coding == ImageCoding::kRaw) return {};
  const bool png = r.coding == ImageCoding::kPng;
  // Frames are mono8 or bgr8 (what Waymark's cameras give); anything else is refused.
  if (image.type() != CV_8UC1 && image.type() != CV_8UC3) return {};
  std::vector<uint8_t> bytes;
  if (png) {
    // libpng with the Average filter on every row and Huffman-only deflate: on the simulator's
    // frames within 0.3 % of the smallest png (libpng's per-row choice, OpenCV's default) in 0.44
    // of its time (`waymark-cli bench-record` prints the comparison).
    bytes = encodePng(image, {PngFilter::kAverage, r.png_level, true});
  } else {
    // Optimized Huffman tables: the same coefficients, hence the same pixels, in 15 % fewer
    // bytes than the baseline tables on the simulator's frames (bench-record).
    try {
      cv::imencode(".jpg", image, bytes,
                   {cv::IMWRITE_JPEG_QUALITY, r.jpeg_quality, cv::IMWRITE_JPEG_OPTIMIZE, 1});
    } catch (const cv::Exception&) {
      bytes.clear();
    }
  }
  if (bytes.empty()) return {};
  // image_transport's compressed plugin: "<encoding>; <codec> compressed <target encoding>".
  const std::string enc = image.channels() == 3 ? "bgr8" : "mono8";
  CdrWriter w;
  header(w, h);
  w.str(enc + "; " + (png ? "png" : "jpeg") + " compressed " + enc);
  w.count(bytes.size());
  w.bytes(bytes.data(), bytes.size());
  return std::move(w.data());
}

bool decodeCompressedImage(const uint8_t* p, size_t n, Header& h, cv::Mat& image) {
  CdrReader r(p, n);
  if (!readHeader(r, h)) return false;
  const std::string format = r.str();
  const size_t count = r.count(1);
  const uint8_t* data = r.ok() ? r.bytes(count) : nullptr;
  if (!data || count == 0) return false;
  // image_transport's format: "jpeg", "png", or "<encoding>; jpeg compressed <encoding>".
  if (format.find("jpeg") == std::string::npos && format.find("png") == std::string::npos)
    return false;
  try {
    image = cv::imdecode(
        cv::Mat(1, static_cast<int>(count), CV_8UC1, const_cast<uint8_t*>(data)),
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

std::vector<uint8_t> encodeDecodedCodes(const Header& h, const std::string& camera,
                                        double pipeline_ms,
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

bool decodeDecodedCodes(const uint8_t* p, size_t n, Header& h, std::string& camera,
                        double& pipeline_ms, std::vector<vision::DecodedSymbol>& codes) {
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
  if (!r.ok() || (model != "plumb_bob" && model != "none") || !(k[0] > 0) || !(k[4] > 0))
    return false;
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
  w.str(bus::commandKindName(c.kind));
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
