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

// A drive's accelerations (docs/arcos-notes.md "Each model's limits"): default accel/decel,
// rotational accel/decel, and the tops (the E-STOP deceleration).
struct Drive {
  double accel, decel, rot_accel, rot_decel, top, rot_top;
};
constexpr Drive kPioneerDrive{300, 600, 200, 200, 2000, 500};
constexpr Drive kAtDrive{300, 600, 100, 100, 1500, 300};
constexpr Drive kPowerbotDrive{300, 600, 100, 100, 1500, 300};
constexpr Drive kAmigoDrive{300, 750, 50, 143, 1000, 300};
constexpr Drive kSeekurJrDrive{500, 500, 115, 115, 1000, 200};

// Sonar rings of the standard parameter files, as their SonarUnit lines ("index x y heading").
const char* const kP3dxRing =
    "0 69 136 90|1 114 119 50|2 148 78 30|3 166 27 10|4 166 -27 -10|5 148 -78 -30|"
    "6 114 -119 -50|7 69 -136 -90|8 -157 -136 -90|9 -203 -119 -130|10 -237 -78 -150|"
    "11 -255 -27 -170|12 -255 27 170|13 -237 78 150|14 -203 119 130|15 -157 136 90";
const char* const kP3atRing =
    "0 147 136 90|1 193 119 50|2 227 79 30|3 245 27 10|4 245 -27 -10|5 227 -79 -30|"
    "6 193 -119 -50|7 147 -136 -90|8 -144 -136 -90|9 -189 -119 -130|10 -223 -79 -150|"
    "11 -241 -27 -170|12 -241 27 170|13 -223 79 150|14 -189 119 130|15 -144 136 90";
// The peoplebot's lower ring is the P3-DX's; its upper ring (16–31) sits on the column.
const char* const kPeoplebotUpper =
    "|16 -20 136 90|17 24 119 50|18 58 78 30|19 77 27 10|20 77 -27 -10|21 58 -78 -30|"
    "22 24 -119 -50|23 -20 -136 -90|24 -191 -136 -90|25 -237 -119 -130|26 -271 -78 -150|"
    "27 -290 -27 -170|28 -290 27 170|29 -271 78 150|30 -237 119 130|31 -191 136 90";
const char* const kPowerbotRing =
    "0 152 278 90|1 200 267 65|2 241 238 45|3 274 200 35|4 300 153 25|5 320 96 15|"
    "6 332 33 5|7 333 0 0|8 332 -33 -5|9 320 -96 -15|10 300 -153 -25|11 274 -200 -35|"
    "12 241 -238 -45|13 200 -267 -65|14 152 -278 -90|15 0 -278 -90|16 -298 -278 -90|"
    "17 -347 -267 -115|18 -388 -238 -135|19 -420 -200 -145|20 -447 -153 -155|"
    "21 -467 -96 -165|22 -478 -33 -175|23 -478 0 180|24 -478 33 175|25 -467 96 165|"
    "26 -447 153 155|27 -420 200 145|28 -388 238 135|29 -347 267 115|30 -298 278 90|"
    "31 0 278 90";
const char* const kAmigoRing =
    "0 70 100 90|1 120 75 41|2 144 30 15|3 144 -30 -15|4 120 -75 -41|5 70 -100 -90|"
    "6 -146 -58 -145|7 -146 58 145";
const char* const kPatrolbotRing =
    "0 83 229 90|1 169 202 55|2 232 134 30|3 263 46 10|4 263 -46 -10|5 232 -134 -30|"
    "6 169 -202 -55|7 83 -229 -90|8 -83 -229 -90|9 -169 -202 -125|10 -232 -134 -150|"
    "11 -263 -46 -170|12 -263 46 170|13 -232 134 150|14 -169 202 125|15 -83 229 90";

RobotModel withDrive(RobotModel m, const Drive& d, const std::string& ring) {
  m.trans_accel_mmps2 = d.accel;
  m.trans_decel_mmps2 = d.decel;
  m.rot_accel_dps2 = d.rot_accel;
  m.rot_decel_dps2 = d.rot_decel;
  m.trans_acc_top_mmps2 = d.top;
  m.rot_acc_top_dps2 = d.rot_top;
  std::istringstream units(ring);
  for (std::string u; std::getline(units, u, '|');)
    if (!u.empty()) m.sonar_units.push_back(u);
  // The table's own rings are well-formed (a test checks every row).
  static_cast<void>(parseSonarUnits(m));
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
  const std::string p3dx = kP3dxRing, p3at = kP3atRing;
  //                         subtype        dist    vel     range  diff     radius width length
  //                         front rear maxv  maxrv move
  static const std::vector<RobotModel> table = {
      withDrive(row("p3dx-sh", 1, 1, 1, 0.0056, 250, 425, 511, 210, 301, 2200, 500, true),
                kPioneerDrive, p3dx),
      withDrive(row("p3dx", 0.485, 1, 1, 0.0056, 250, 425, 511, 210, 301, 2200, 500, true),
                kPioneerDrive, p3dx),
      withDrive(row("p3at-sh", 1, 1, 1, 0.0034, 500, 505, 626, 313, 313, 1200, 300, true), kAtDrive,
                p3at),
      withDrive(row("p3at", 0.465, 1, 1, 0.0034, 500, 505, 626, 313, 313, 1200, 300, true),
                kAtDrive, p3at),
      withDrive(row("peoplebot-sh", 1, 1, 1, 0.006, 340, 425, 513, 0, 0, 2200, 500, true),
                kPioneerDrive, p3dx + kPeoplebotUpper),
      withDrive(row("powerbot-sh", 1, 1, 1, 0.00373, 550, 680, 911, 369, 542, 2000, 360, true),
                kPowerbotDrive, kPowerbotRing),
      withDrive(row("powerbot", 0.5813, 1, 1, 0.00373, 550, 680, 911, 369, 542, 2000, 360, true),
                kPowerbotDrive, kPowerbotRing),
      withDrive(row("amigo-sh", 1, 1, 1, 0.011, 180, 279, 330, 160, 170, 1000, 300, true),
                kAmigoDrive, kAmigoRing),
      withDrive(row("amigo", 0.5083, 0.6154, 1, 0.011, 180, 279, 330, 160, 170, 1000, 300, true),
                kAmigoDrive, kAmigoRing),
      withDrive(row("patrolbot-sh", 1, 1, 1, 0.0056, 250, 425, 510, 255, 255, 2200, 500, true),
                kPioneerDrive, kPatrolbotRing),
      withDrive(row("seekurjr", 1, 1, 1, 0.0056, 600, 830, 1200, 600, 600, 1200, 80, false),
                kSeekurJrDrive, ""),
      withDrive(row("p2dx", 0.84, 1, 0.268, 0.0056, 250, 425, 511, 210, 301, 2200, 500, true),
                kPioneerDrive, p3dx),
      withDrive(row("p2de", 0.969, 1, 0.268, 0.0056, 250, 425, 511, 210, 301, 2200, 500, true),
                kPioneerDrive, p3dx),
      withDrive(row("p2at", 1.32, 1, 0.268, 0.0034, 500, 505, 626, 313, 313, 1200, 300, true),
                kAtDrive, p3at),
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

/// The parameter file's numeric keys (lower case), each with where its value goes.
static std::map<std::string, std::function<void(double)>> numericKeys(RobotModel& m,
                                                                      int& sonar_num) {
  return {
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
      // 0 in a standard file means "what the robot's flash says": the model's own value stays.
      {"transaccel",
       [&](double v) {
         if (v > 0) m.trans_accel_mmps2 = v;
       }},
      {"transdecel",
       [&](double v) {
         if (v > 0) m.trans_decel_mmps2 = v;
       }},
      {"rotaccel",
       [&](double v) {
         if (v > 0) m.rot_accel_dps2 = v;
       }},
      {"rotdecel",
       [&](double v) {
         if (v > 0) m.rot_decel_dps2 = v;
       }},
      {"sonarnum", [&](double v) { sonar_num = static_cast<int>(v); }},
      {"laserx", [&](double v) { m.laser_x_mm = v; }},
      {"lasery", [&](double v) { m.laser_y_mm = v; }},
      {"laserth", [&](double v) { m.laser_th_deg = v; }},
  };
}

Status parseRobotParams(std::istream& in, const std::string& name, RobotModel& model) {
  RobotModel m = model;
  int sonar_num = -1;             // SonarNum, when the file gives it
  bool file_sonar_units = false;  // the file's SonarUnit lines replace the model's ring
  const auto numbers = numericKeys(m, sonar_num);

  // Factors and sizes that must be positive for the conversions to mean anything.
  const std::vector<std::string> positive = {"distconvfactor",  "angleconvfactor", "velconvfactor",
                                             "rangeconvfactor", "diffconvfactor",  "vel2divisor"};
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
      errors +=
          (errors.empty() ? "" : "\n") + name + ":" + std::to_string(no) + ": " + key + ": " + why;
    };
    if (k == "configversion" || k == "section") continue;
    if (k == "subclass") {
      if (value.empty())
        bad("needs a subtype name");
      else
        m.subtype = lower(value);
    } else if (k == "class") {
      if (value.empty())
        bad("needs a class name");
      else
        m.robot_class = value;
    } else if (k == "hasmovecommand" || k == "laserpossessed") {
      bool b = false;
      if (!parseBool(value, b))
        bad("expected true or false, got '" + value + "'");
      else
        (k == "hasmovecommand" ? m.has_move_command : m.has_laser) = b;
    } else if (k == "sonarunit" || k == "irunit") {
      if (k == "sonarunit" && !file_sonar_units) m.sonar_units.clear(), file_sonar_units = true;
      if (value.empty())
        bad("needs its values");
      else
        (k == "sonarunit" ? m.sonar_units : m.ir_units)
            .push_back(value + (rest.empty() ? "" : " " + rest));
    } else if (auto it = numbers.find(k); it != numbers.end()) {
      double v = 0;
      if (!parseNumber(value, v))
        bad("expected a number, got '" + value + "'");
      else if (std::find(positive.begin(), positive.end(), k) != positive.end() && !(v > 0))
        bad("must be positive, got " + value);
      else
        it->second(v);
    }
    // Any other key: ignored, as standard clients do.
  }
  if (sonar_num == 0 && !file_sonar_units) m.sonar_units.clear();  // "SonarNum 0": no ring
  if (errors.empty()) {
    const Status st = parseSonarUnits(m);
    if (!st) errors = name + ": " + st.text();
  }
  if (!errors.empty()) return {StatusCode::kCorrupt, errors};
  model = m;
  return Status::ok();
}

Status parseSonarUnits(RobotModel& model) {
  std::vector<RobotModel::Sonar> out;
  for (const std::string& line : model.sonar_units) {
    std::istringstream words(line);
    RobotModel::Sonar s;
    double index = -1;
    if (!(words >> index >> s.x_mm >> s.y_mm >> s.th_deg) || index < 0 || index > 255 ||
        index != std::floor(index) || !std::isfinite(s.x_mm + s.y_mm + s.th_deg))
      return {StatusCode::kCorrupt, "SonarUnit '" + line + "': expected index (0-255) x y heading"};
    s.index = static_cast<int>(index);
    for (const auto& o : out)
      if (o.index == s.index)
        return {StatusCode::kCorrupt, "SonarUnit " + std::to_string(s.index) + " given twice"};
    out.push_back(s);
  }
  model.sonars = std::move(out);
  return Status::ok();
}

bool hasFrontSonar(const RobotModel& m) {
  return std::any_of(m.sonars.begin(), m.sonars.end(), [](const auto& s) { return s.index < 8; });
}
bool hasRearSonar(const RobotModel& m) {
  return std::any_of(m.sonars.begin(), m.sonars.end(),
                     [](const auto& s) { return s.index >= 8 && s.index < 16; });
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
      return {StatusCode::kNotFound,
              "unknown robot model '" + name + "' (known: " + builtinRobotModelNames() + ")"};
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
