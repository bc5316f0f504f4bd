#include "sim/scip_server.h"

#include <cmath>
#include <cstdio>
#include <limits>

#include "scip/scip.h"

namespace waymark::sim {

using dev::scip::checksum;
using dev::scip::encodeDataBlock;
using dev::scip::encodeValue;

double castRay(const World& world, cv::Point2d o, double ang) {
  const cv::Point2d d(std::cos(ang), std::sin(ang));
  double best = std::numeric_limits<double>::infinity();
  auto test = [&](const Polygon& poly) {
    const size_t n = poly.points.size();
    for (size_t i = 0; i + 1 < n + (poly.closed ? 1 : 0); ++i) {
      const cv::Point2d a = poly.points[i], b = poly.points[(i + 1) % n];
      const cv::Point2d e = b - a;
      const double den = d.x * e.y - d.y * e.x;
      if (std::abs(den) < 1e-12) continue;
      const cv::Point2d f = a - o;
      const double t = (f.x * e.y - f.y * e.x) / den;  // along the ray
      const double u = (f.x * d.y - f.y * d.x) / den;  // along the segment
      if (t > 1e-9 && u >= 0 && u <= 1) best = std::min(best, t);
    }
  };
  for (const auto& w : world.walls) test(w);
  for (const auto& ob : world.obstacles) test(ob);
  return best;
}

loc::Pose2D laserPose(const World& world, const Pose2& r) {
  const LaserSpec& L = world.laser;
  const double c = std::cos(r.th), s = std::sin(r.th);
  return {r.x + c * L.mount.x - s * L.mount.y, r.y + s * L.mount.x + c * L.mount.y,
          r.th + L.mount.yaw_deg * M_PI / 180};
}

map::Scan simulatedScan(const World& world, const Pose2& robot, std::mt19937_64* rng) {
  const LaserSpec& L = world.laser;
  map::Scan scan;
  scan.angle_min = (L.amin - L.afrt) * 2 * M_PI / L.ares;
  scan.angle_increment = 2 * M_PI / L.ares;
  for (double v : castLaser(world, robot, L.amin, L.amax, rng))
    scan.ranges_m.push_back(static_cast<float>(v));
  return scan;
}

std::vector<double> castLaser(const World& world, const Pose2& r, int first, int last,
                              std::mt19937_64* rng) {
  const LaserSpec& L = world.laser;
  const loc::Pose2D sensor = laserPose(world, r);
  const cv::Point2d o(sensor.x, sensor.y);
  const double yaw = sensor.yaw;
  std::normal_distribution<double> n(0, L.noise_m);
  std::vector<double> out;
  for (int step = first; step <= last; ++step) {
    const double a = yaw + (step - L.afrt) * 2 * M_PI / L.ares;
    double d = castRay(world, o, a);
    if (!(d <= L.range_max_m)) {
      out.push_back(0);
      continue;
    }
    if (rng && L.noise_m > 0) d += n(*rng);
    out.push_back(std::max(L.range_min_m, d));
  }
  return out;
}

ScipServer::ScipServer(const World& world, const SimRobot& robot, dev::ByteStream& link,
                       uint64_t seed)
    : world_(world), robot_(robot), link_(link), rng_(seed) {}

uint32_t ScipServer::timestamp(double now) const {
  return static_cast<uint32_t>(std::llround(now * 1000)) & 0xFFFFFF;
}

void ScipServer::reply(const std::string& echo, const std::string& status,
                       const std::string& body) {
  std::string out = echo + "\n" + status + checksum(status) + "\n" + body + "\n";
  // A reply to a client that went away is lost, as a real sensor's is.
  static_cast<void>(link_.write(reinterpret_cast<const uint8_t*>(out.data()), out.size()));
}

void ScipServer::poll(double now) {
  uint8_t buf[1024];
  while (true) {
    const int n = link_.read(buf, sizeof buf, 0);
    if (n <= 0) break;
    rx_.append(reinterpret_cast<char*>(buf), static_cast<size_t>(n));
  }
  size_t nl;
  while ((nl = rx_.find_first_of("\r\n")) != std::string::npos) {
    std::string line = rx_.substr(0, nl);
    rx_.erase(0, nl + 1);  // after a CR, the LF of a CRLF ends an empty line, which is skipped
    if (overlong_ || line.size() > dev::scip::kMaxLineChars) {
      overlong_ = false;  // noise that ate a line end: no command is that long
      ++bad_lines_;
      continue;
    }
    if (!line.empty()) handleLine(line, now);
  }
  if (rx_.size() > dev::scip::kMaxLineChars) {
    overlong_ = true;
    rx_.clear();
  }
  if (streaming_ && laser_on_ && now + 1e-9 >= next_scan_) sendScan(now);
}

void ScipServer::handleLine(const std::string& line, double now) {
  // Split off the optional ";tag" (echoed back with the command).
  const size_t semi = line.find(';');
  const std::string cmd = line.substr(0, semi);
  auto info = [&](std::initializer_list<std::pair<const char*, std::string>> kv) {
    std::string b;
    for (const auto& [k, v] : kv) {
      const std::string s = std::string(k) + ":" + v;
      b += s + ";" + checksum(s) + "\n";
    }
    return b;
  };
  const LaserSpec& L = world_.laser;
  if (cmd == "SCIP2.0") return reply(line, "00");
  if (cmd == "VV")
    return reply(line, "00",
                 info({{"VEND", "Waymark simulator (URG-04LX compatible)"},
                       {"PROD", "SOKUIKI Sensor URG-04LX (simulated)"},
                       {"FIRM", "3.4.03"},
                       {"PROT", "SCIP 2.0"},
                       {"SERI", "WMSIM0001"}}));
  if (cmd == "PP")
    return reply(line, "00",
                 info({{"MODL", "URG-04LX(Hokuyo Automatic Co.,Ltd.)"},
                       {"DMIN", std::to_string(static_cast<int>(L.range_min_m * 1000))},
                       {"DMAX", std::to_string(static_cast<int>(L.range_max_m * 1000))},
                       {"ARES", std::to_string(L.ares)},
                       {"AMIN", std::to_string(L.amin)},
                       {"AMAX", std::to_string(L.amax)},
                       {"AFRT", std::to_string(L.afrt)},
                       {"SCAN", "600"}}));
  if (cmd == "II")
    return reply(line, "00",
                 info({{"MODL", "URG-04LX"},
                       {"LASR", laser_on_ ? "ON" : "OFF"},
                       {"SCSP", "600"},
                       {"MESM", streaming_ ? "Measuring" : "Idle"},
                       {"SBPS", "115200"},
                       {"TIME", encodeValue(timestamp(now), 4)},
                       {"STAT", "Sensor works well."}}));
  if (cmd == "BM") {
    if (!error_status_.empty()) return reply(line, error_status_);
    const bool was = laser_on_;
    laser_on_ = true;
    return reply(line, was ? "02" : "00");
  }
  if (cmd == "QT") {
    laser_on_ = false;
    streaming_ = false;
    return reply(line, "00");
  }
  if (cmd == "RS") {
    laser_on_ = streaming_ = false;
    return reply(line, "00");
  }
  if (cmd.rfind("SS", 0) == 0 || cmd.rfind("CR", 0) == 0) return reply(line, "00");
  if (cmd.rfind("GD", 0) == 0 || cmd.rfind("GS", 0) == 0 || cmd.rfind("MD", 0) == 0 ||
      cmd.rfind("MS", 0) == 0)
    return handleScanCommand(line, cmd, now);
  reply(line, "0E");  // unknown command
}

void ScipServer::handleScanCommand(const std::string& line, const std::string& cmd, double now) {
  const LaserSpec& L = world_.laser;
  const size_t semi = line.find(';');
  const bool gd = cmd.rfind("GD", 0) == 0, gs = cmd.rfind("GS", 0) == 0;
  const bool md = cmd.rfind("MD", 0) == 0, ms = cmd.rfind("MS", 0) == 0;
  const size_t need = (gd || gs) ? 12 : 15;
  auto digits = [&](size_t pos, size_t n, int& v) {
    if (pos + n > cmd.size()) return false;
    v = 0;
    for (size_t i = pos; i < pos + n; ++i) {
      if (cmd[i] < '0' || cmd[i] > '9') return false;
      v = v * 10 + (cmd[i] - '0');
    }
    return true;
  };
  int start = 0, end = 0, cluster = 0, interval = 0, count = 0;
  if (cmd.size() != need || !digits(2, 4, start)) return reply(line, "01");
  if (!digits(6, 4, end)) return reply(line, "02");
  if (!digits(10, 2, cluster)) return reply(line, "03");
  if (start < L.amin || start > L.amax) return reply(line, "04");
  if (end < start || end > L.amax) return reply(line, "05");
  if (cluster == 0) cluster = 1;
  if ((md || ms) && (!digits(12, 1, interval) || !digits(13, 2, count))) return reply(line, "06");
  const int chars = (gd || md) ? 3 : 2;
  if (!error_status_.empty()) {
    streaming_ = false;
    return reply(line, error_status_);
  }
  if (gd || gs) {
    if (!laser_on_) return reply(line, "10");  // laser is off
    const std::string ts = encodeValue(timestamp(now), 4);
    return reply(
        line, "00",
        ts + checksum(ts) + "\n" + encodeDataBlock(scanValues(start, end, cluster, chars), chars));
  }
  // MD/MS: acknowledge, then stream.
  md_cmd_ = cmd;
  md_tag_ = semi == std::string::npos ? "" : line.substr(semi);
  md_start_ = start;
  md_end_ = end;
  md_cluster_ = cluster;
  md_interval_ = interval;
  md_chars_ = chars;
  md_forever_ = count == 0;
  md_left_ = count;
  md_skip_ = 0;
  laser_on_ = true;  // MD switches the laser on by itself
  streaming_ = true;
  next_scan_ = now;
  return reply(line, "00");
}

std::vector<uint32_t> ScipServer::scanValues(int start, int end, int cluster, int chars) {
  const auto r = castLaser(world_, robot_.truePose(), start, end, &rng_);
  std::vector<uint32_t> v;
  for (size_t i = 0; i < r.size(); i += static_cast<size_t>(cluster)) {
    double m = 1e9;  // a cluster reports its shortest range
    for (size_t k = i; k < std::min(r.size(), i + cluster); ++k)
      if (r[k] > 0) m = std::min(m, r[k]);
    const uint32_t mm = m > 1e8 ? 0 : static_cast<uint32_t>(std::lround(m * 1000));
    v.push_back(chars == 2 ? std::min<uint32_t>(mm, 4095) : mm);
  }
  return v;
}

void ScipServer::sendScan(double now) {
  next_scan_ += 0.1;  // 600 rpm
  if (next_scan_ < now) next_scan_ = now + 0.1;
  if (md_skip_ > 0) {
    --md_skip_;
    return;
  }
  md_skip_ = md_interval_;
  if (!md_forever_) --md_left_;
  // The echo carries the remaining count.
  char echo[32];
  std::snprintf(echo, sizeof echo, "%s%02d", md_cmd_.substr(0, 13).c_str(),
                md_forever_ ? 0 : std::max(0, md_left_));
  if (!error_status_.empty()) {
    // A scanner in trouble stops measuring, and its last reply says why.
    streaming_ = false;
    return reply(std::string(echo) + md_tag_, error_status_);
  }
  const std::string ts = encodeValue(timestamp(now), 4);
  reply(std::string(echo) + md_tag_, "99",
        ts + checksum(ts) + "\n" +
            encodeDataBlock(scanValues(md_start_, md_end_, md_cluster_, md_chars_), md_chars_));
  ++scans_sent_;
  if (!md_forever_ && md_left_ <= 0) streaming_ = false;
}

}  // namespace waymark::sim
