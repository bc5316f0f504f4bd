// The simulated laser: ray casting the world from the robot's true pose, and a SCIP 2.0 server
// (URG-04LX-like PP reply; VV, II, BM, QT, RS, GD/GS, MD/MS with echoed tags and error statuses).
#pragma once

#include <random>
#include <string>
#include <vector>

#include "loc/pose_from_codes.h"
#include "map/occupancy_grid.h"
#include "sim/sim_robot.h"
#include "transport/byte_stream.h"

namespace waymark::sim {

/// Ranges (m) for URG steps [first, last] from the laser at its mount on the robot; values past
/// range_max are reported as 0 (no echo), plus Gaussian noise.
std::vector<double> castLaser(const World& world, const Pose2& robot, int first, int last,
                              std::mt19937_64* rng);

/// World pose of the laser on the robot at `robot` (its mount applied).
loc::Pose2D laserPose(const World& world, const Pose2& robot);

/// A full scan (steps AMIN…AMAX) as the mapping code takes it, from the robot's true pose.
map::Scan simulatedScan(const World& world, const Pose2& robot, std::mt19937_64* rng);

/// Distance along a ray from `o` in direction `ang` to the nearest wall/obstacle, or +inf.
double castRay(const World& world, cv::Point2d o, double ang);

class ScipServer {
 public:
  ScipServer(const World& world, const SimRobot& robot, dev::ByteStream& link, uint64_t seed = 7);
  /// Handles pending command lines and sends the scans due at `now` (s, simulation time).
  void poll(double now);
  bool laserOn() const { return laser_on_; }
  uint64_t scansSent() const { return scans_sent_; }
  /// Command lines refused as too long (noise that ate a line end).
  uint64_t badLines() const { return bad_lines_; }
  /// Fault injection: a scanner in trouble. While `status` is set (e.g. "50", hardware trouble)
  /// a running scan stream ends with that status instead of data, and BM, GD/GS and MD/MS are
  /// answered with it; "" is a healthy scanner again.
  void setErrorStatus(const std::string& status) { error_status_ = status; }

 private:
  void handleLine(const std::string& line, double now);
  /// GD/GS (one scan) and MD/MS (a stream): the parameters checked as the protocol numbers its
  /// errors, then the scan or the stream's start.
  void handleScanCommand(const std::string& line, const std::string& cmd, double now);
  void reply(const std::string& echo, const std::string& status, const std::string& body = {});
  void sendScan(double now);
  /// Ranges (mm) for steps start…end, each cluster its shortest, clipped for 2-character data.
  std::vector<uint32_t> scanValues(int start, int end, int cluster, int chars);
  uint32_t timestamp(double now) const;

  const World& world_;
  const SimRobot& robot_;
  dev::ByteStream& link_;
  std::mt19937_64 rng_;
  std::string rx_;
  bool overlong_ = false;
  std::string error_status_;
  uint64_t bad_lines_ = 0;
  bool laser_on_ = false;
  // The running MD/MS request.
  bool streaming_ = false;
  std::string md_cmd_, md_tag_;
  int md_start_ = 0, md_end_ = 0, md_cluster_ = 1, md_interval_ = 0, md_left_ = 0, md_chars_ = 3;
  bool md_forever_ = false;
  int md_skip_ = 0;
  double next_scan_ = 0;
  uint64_t scans_sent_ = 0;
};

}  // namespace waymark::sim
