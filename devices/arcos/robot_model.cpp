#include "arcos/robot_model.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>

namespace waymark::dev::arcos {
namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

// One row of docs/robot-models.md.
RobotModel row(const char* subtype, double dist, double vel, double range, double diff,
               double radius, double width, double length, double front, double rear,
               double max_vel, double max_rvel, bool move) {
  RobotModel m;
  m.subtype = subtype;
  m.dist_conv = dist;
  m.angle_conv = 2 * M_PI / 4096;  // the table's 0.00153 (the .p files' 0.001534), exactly
  m.vel_conv = vel;
  m.range_conv = range;
  m.diff_conv = diff;
  m.vel2_divisor = 20;
  m.radius_mm = radius;
  m.width_mm = width;
  m.length_mm = length;
  m.length_front_mm = front;
  m.length_rear_mm = rear;
  m.max_vel_mmps = max_vel;
  m.max_rvel_dps = max_rvel;
  m.switch_to_baud = 38400;
  m.has_move_command = move;
  return m;
}

bool parseBool(const std::string& v, bool& out) {
  const std::string l = lower(v);
  if (l == "true" || l == "1") return out = true, true;
  if (l == "false" || l == "0") return out = false, true;
  return false;
}

bool parseNumber(const std::string& v, double& out) {
  if (v.empty()) return false;
  char* end = nullptr;
  const double d = std::strtod(v.c_str(), &end);
  if (end == v.c_str() || *end != '\0' || !std::isfinite(d)) return false;
  out = d;
  return true;
}

}  // namespace

const std::vector<RobotModel>& builtinRobotModels() {
  //                         subtype        dist    vel     range  diff     radius width length front rear maxv  maxrv move
  static const std::vector<RobotModel> table = {
      row("p3dx-sh",      1,      1,      1,     0.0056,  250, 425, 511, 210, 301, 2200, 500, true),
      row("p3dx",         0.485,  1,      1,     0.0056,  250, 425, 511, 210, 301, 2200, 500, true),
      row("p3at-sh",      1,      1,      1,     0.0034,  500, 505, 626, 313, 313, 1200, 300, true),
      row("p3at",         0.465,  1,      1,     0.0034,  500, 505, 626, 313, 313, 1200, 300, true),
      row("peoplebot-sh", 1,      1,      1,     0.006,   340, 425, 513, 0,   0,   2200, 500, true),
      row("powerbot-sh",  1,      1,      1,     0.00373, 550, 680, 911, 369, 542, 2000, 360, true),
      row("powerbot",     0.5813, 1,      1,     0.00373, 550, 680, 911, 369, 542, 2000, 360, true),
      row("amigo-sh",     1,      1,      1,     0.011,   180, 279, 330, 160, 170, 1000, 300, true),
      row("amigo",        0.5083, 0.6154, 1,     0.011,   180, 279, 330, 160, 170, 1000, 300, true),
      row("pioneer-lx",   1,      1,      1,     0.0056,  348, 500, 696, 348, 348, 2500, 180, false),
      row("patrolbot-sh", 1,      1,      1,     0.0056,  250, 425, 510, 255, 255, 2200, 500, true),
      row("seekurjr",     1,      1,      1,     0.0056,  600, 830, 1200, 600, 600, 1200, 80, false),
      row("p2dx",         0.84,   1,      0.268, 0.0056,  250, 425, 511, 210, 301, 2200, 500, true),
      row("p2de",         0.969,  1,      0.268, 0.0056,  250, 425, 511, 210, 301, 2200, 500, true),
      row("p2at",         1.32,   1,      0.268, 0.0034,  500, 505, 626, 313, 313, 1200, 300, true),
  };
  return table;
}

bool findRobotModel(const std::string& subtype, RobotModel& out) {
  const std::string want = lower(subtype);
  for (const RobotModel& m : builtinRobotModels())
    if (m.subtype == want) return out = m, true;
  return false;
}

std::string builtinRobotModelNames() {
  std::string s;
  for (const RobotModel& m : builtinRobotModels()) s += (s.empty() ? "" : ", ") + m.subtype;
  return s;
}

Status parseRobotParams(std::istream& in, const std::string& name, RobotModel& model) {
  RobotModel m = model;
  using Num = std::function<void(double)>;
  const std::map<std::string, Num> numbers = {
      {"distconvfactor", [&](double v) { m.dist_conv = v; }},
      {"angleconvfactor", [&](double v) { m.angle_conv = v; }},
      {"velconvfactor", [&](double v) { m.vel_conv = v; }},
      {"rangeconvfactor", [&](double v) { m.range_conv = v; }},
      {"diffconvfactor", [&](double v) { m.diff_conv = v; }},
      {"vel2divisor", [&](double v) { m.vel2_divisor = v; }},
      {"robotradius", [&](double v) { m.radius_mm = v; }},
      {"robotwidth", [&](double v) { m.width_mm = v; }},
      {"robotlength", [&](double v) { m.length_mm = v; }},
      {"robotlengthfront", [&](double v) { m.length_front_mm = v; }},
      {"robotlengthrear", [&](double v) { m.length_rear_mm = v; }},
      {"maxvelocity", [&](double v) { m.max_vel_mmps = v; }},
      {"maxrvelocity", [&](double v) { m.max_rvel_dps = v; }},
      {"switchtobaudrate", [&](double v) { m.switch_to_baud = static_cast<int>(v); }},
      {"laserx", [&](double v) { m.laser_x_mm = v; }},
      {"lasery", [&](double v) { m.laser_y_mm = v; }},
      {"laserth", [&](double v) { m.laser_th_deg = v; }},
  };
  // Factors and sizes that must be positive for the conversions to mean anything.
  const std::vector<std::string> positive = {"distconvfactor", "angleconvfactor", "velconvfactor",
                                             "rangeconvfactor", "diffconvfactor", "vel2divisor"};
  std::string errors;
  std::string line;
  for (int no = 1; std::getline(in, line); ++no) {
    const size_t semi = line.find(';');
    if (semi != std::string::npos) line.resize(semi);
    std::istringstream words(line);
    std::string key;
    if (!(words >> key)) continue;
    std::string value, rest;
    words >> value;
    std::getline(words, rest);
    rest.erase(0, rest.find_first_not_of(" \t\r"));
    rest.erase(rest.find_last_not_of(" \t\r") + 1);
    const std::string k = lower(key);
    auto bad = [&](const std::string& why) {
      errors += (errors.empty() ? "" : "\n") + name + ":" + std::to_string(no) + ": " + key + ": " + why;
    };
    if (k == "configversion" || k == "section") continue;
    if (k == "subclass") {
      if (value.empty()) bad("needs a subtype name");
      else m.subtype = lower(value);
    } else if (k == "class") {
      if (value.empty()) bad("needs a class name");
      else m.robot_class = value;
    } else if (k == "hasmovecommand" || k == "laserpossessed") {
      bool b = false;
      if (!parseBool(value, b)) bad("expected true or false, got '" + value + "'");
      else (k == "hasmovecommand" ? m.has_move_command : m.has_laser) = b;
    } else if (k == "sonarunit" || k == "irunit") {
      if (value.empty()) bad("needs its values");
      else (k == "sonarunit" ? m.sonar_units : m.ir_units).push_back(value + (rest.empty() ? "" : " " + rest));
    } else if (auto it = numbers.find(k); it != numbers.end()) {
      double v = 0;
      if (!parseNumber(value, v)) bad("expected a number, got '" + value + "'");
      else if (std::find(positive.begin(), positive.end(), k) != positive.end() && !(v > 0))
        bad("must be positive, got " + value);
      else it->second(v);
    }
    // Any other key: ignored, as standard clients do.
  }
  if (!errors.empty()) return {StatusCode::kCorrupt, errors};
  model = m;
  return Status::ok();
}

Status loadRobotParams(const std::string& path, RobotModel& model) {
  std::ifstream f(path);
  if (!f) return {StatusCode::kIoError, "cannot read the robot parameter file", path};
  return parseRobotParams(f, path, model);
}

Status resolveRobotModel(const std::string& name, const std::string& params_path, RobotModel& out) {
  RobotModel base;  // p3dx-sh unless a name or the file's Subclass says otherwise
  if (!name.empty() && !findRobotModel(name, base)) {
    if (params_path.empty())
      return {StatusCode::kNotFound, "unknown robot model '" + name + "' (known: " +
                                         builtinRobotModelNames() + ")"};
    base.subtype = lower(name);  // a model of the lab's own, described by its file
  }
  if (params_path.empty()) return out = base, Status::ok();
  if (name.empty()) {
    // The file's own Subclass picks the built-in model that fills what the file leaves out.
    RobotModel probe = base;
    const Status st = loadRobotParams(params_path, probe);
    if (!st) return st;
    if (!findRobotModel(probe.subtype, base)) base.subtype = probe.subtype;
  }
  RobotModel m = base;
  const Status st = loadRobotParams(params_path, m);
  if (!st) return st;
  if (!name.empty()) m.subtype = lower(name);  // the name asked for wins over the file's
  out = m;
  return Status::ok();
}

std::string describeRobotModel(const RobotModel& m) {
  std::ostringstream o;
  o << m.subtype << " (" << m.dist_conv << " mm/unit, " << m.angle_conv << " rad/unit, vel ×"
    << m.vel_conv << ", sonar ×" << m.range_conv << ", radius " << m.radius_mm << " mm, max "
    << m.max_vel_mmps << " mm/s " << m.max_rvel_dps << " °/s)";
  return o.str();
}

}  // namespace waymark::dev::arcos
