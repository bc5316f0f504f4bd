#include "sim/world.h"

#include <cmath>
#include <cstdio>

#include "common/yaml_io.h"

namespace waymark::sim {
namespace {

bool readPolygon(const YamlNode& n, Polygon& p) {
  if (n["box"].present()) {
    const std::vector<double> v = n["box"].numbers(4, 5);
    if (v.empty()) return false;
    const double yaw = v.size() == 5 ? v[4] * M_PI / 180 : 0;
    const double c = std::cos(yaw), s = std::sin(yaw);
    for (auto [dx, dy] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) {
      const double lx = dx * v[2] / 2, ly = dy * v[3] / 2;
      p.points.push_back({v[0] + c * lx - s * ly, v[1] + s * lx + c * ly});
    }
    p.closed = true;
    return true;
  }
  const YamlNode pts = n["points"];
  const std::vector<double> v = pts.requiredNumbers(4, 1u << 20);
  if (v.empty()) return false;
  if (v.size() % 2) {
    pts.record("expected x, y pairs (an even count of numbers)");
    return false;
  }
  for (size_t i = 0; i + 1 < v.size(); i += 2) p.points.push_back({v[i], v[i + 1]});
  p.closed = n["closed"].flag(true);
  return true;
}

void readMount(const YamlNode& n, loc::Mount& m) {
  const std::vector<double> v = n.numbers(6, 6);  // x, y, z, roll, pitch, yaw
  if (v.size() == 6) m = {v[0], v[1], v[2], v[3], v[4], v[5]};
}

Status readCamera(const YamlNode& n, const std::string& world_path, CameraSpec& c) {
  if (!n.present()) return Status::ok();
  c.enabled = n["enabled"].flag(true);
  readMount(n["mount"], c.mount);
  const YamlNode cal = n["calibration"];
  if (cal.present()) {
    const Status st = loc::loadCameraInfo(pathBesideFile(world_path, cal.text()), c.info);
    if (!st) return cal.fail("calibration: " + st.text());
  }
  c.exposure_ms = n["exposure_ms"].number(c.exposure_ms);
  c.noise_sigma = n["noise_sigma"].number(c.noise_sigma);
  c.vignetting = n["vignetting"].number(c.vignetting);
  return Status::ok();
}

}  // namespace

std::string landmarkPayload(const CeilingLandmark& l) {
  std::string s = "WM:" + std::to_string(l.id) + ":" + std::to_string(std::lround(l.x * 100)) +
                  ":" + std::to_string(std::lround(l.y * 100));
  if (std::lround(l.yaw_deg) != 0) s += ":" + std::to_string(std::lround(l.yaw_deg));
  return s;
}

namespace {

/// The ceiling: its height, a grid of landmarks and landmarks one by one.
Status readCeiling(const YamlFile& f, World& w) {
  Status st;
  const YamlNode ceil = f["ceiling"];
  w.ceiling_height_m = ceil["height_m"].number(w.ceiling_height_m);
  const YamlNode grid = ceil["grid"];
  if (grid.present()) {
    const long rows = grid["rows"].integer(1, 10000), cols = grid["cols"].integer(1, 10000);
    const double sp = grid["spacing_m"].number(1.4), size = grid["size_m"].number(0.12);
    const std::vector<double> o = grid["origin"].numbers(2, 2);
    const double ox = o.size() == 2 ? o[0] : 0, oy = o.size() == 2 ? o[1] : 0;
    const double yaw = grid["yaw_deg"].number(0);
    if (!(st = f.status())) return st;
    if (rows * cols > 10000) return grid.fail("expected at most 10000 landmarks (rows × cols)");
    for (long r = 0; r < rows; ++r)
      for (long c = 0; c < cols; ++c) {
        CeilingLandmark l;
        l.id = static_cast<int>(r * cols + c + 1);
        l.x = ox + c * sp;
        l.y = oy + r * sp;
        l.size_m = size;
        l.yaw_deg = yaw;
        l.payload = landmarkPayload(l);
        w.landmarks.push_back(l);
      }
  }
  for (const YamlNode& n : ceil["landmarks"].items()) {
    CeilingLandmark l;
    l.id = static_cast<int>(n["id"].integer(0, 2147483647));
    l.x = n["x"].number(0);
    l.y = n["y"].number(0);
    l.yaw_deg = n["yaw_deg"].number(0);
    l.size_m = n["size_m"].number(0.12);
    l.payload = n["payload"].present() ? n["payload"].text() : landmarkPayload(l);
    w.landmarks.push_back(l);
  }
  return Status::ok();
}

/// The robot: a Pioneer model and parameter file (relative to the world file), its pose, limits
/// over the model's, odometry errors and seed.
Status readRobot(const YamlNode& r, const std::string& path, RobotSpec& s) {
  Status st;
  if (r["model"].present() || r["params"].present()) {
    // A Pioneer model by name and/or a parameter file (relative to the world file); the world's
    // own radius and limits below override the model's.
    const std::string params = pathBesideFile(path, r["params"].text());
    dev::arcos::RobotModel m;
    st = dev::arcos::resolveRobotModel(r["model"].text(), params, m);
    if (!st) return r[r["params"].present() ? "params" : "model"].fail(st.text(), st.code());
    applyRobotModel(s, m);
  }
  s.x = r["x"].number(s.x);
  s.y = r["y"].number(s.y);
  s.yaw_deg = r["yaw_deg"].number(s.yaw_deg);
  RobotLimitRequest& q = s.request;
  for (auto [key, field] : {std::pair{"radius_m", &q.radius_m},
                            {"max_vel_mps", &q.max_vel_mps},
                            {"max_rotvel_dps", &q.max_rotvel_dps},
                            {"accel_mps2", &q.accel_mps2},
                            {"decel_mps2", &q.decel_mps2},
                            {"rot_accel_dps2", &q.rot_accel_dps2},
                            {"rot_decel_dps2", &q.rot_decel_dps2}}) {
    const YamlNode n = r[key];
    if (!n.present()) continue;
    *field = n.number(0);
    if (!(*field > 0)) return n.fail(std::string(key) + ": expected a positive number");
  }
  applyRobotModel(s, s.model);
  s.watchdog_ms = static_cast<int>(r["watchdog_ms"].integer(s.watchdog_ms, 1, 60000));
  s.odo_scale_error = r["odo_scale_error"].number(s.odo_scale_error);
  s.odo_noise = r["odo_noise"].number(s.odo_noise);
  s.seed = static_cast<uint64_t>(r["seed"].integer(static_cast<long>(s.seed), 0, 1L << 53));
  return Status::ok();
}

}  // namespace

Status loadWorld(const std::string& path, World& out) {
  YamlFile f;
  Status st = YamlFile::load(path, f);
  if (!st) return st;
  if (!(st = f.expectFormat("waymark-world", kWorldFormatVersion, "Waymark world file"))) return st;
  World w = defaultWorld();
  w.walls.clear();
  w.obstacles.clear();
  w.landmarks.clear();
  w.targets.clear();
  w.name = f["name"].text(w.name);
  const YamlNode bounds = f["bounds"];
  const std::vector<double> b = bounds.numbers(4, 4);
  if (b.size() == 4) {
    if (b[2] <= b[0] || b[3] <= b[1]) return bounds.fail("expected [xmin, ymin, xmax, ymax]");
    w.bounds = {b[0], b[1], b[2] - b[0], b[3] - b[1]};
  }
  for (const YamlNode& n : f["walls"].items()) {
    Polygon p;
    if (readPolygon(n, p)) w.walls.push_back(p);
  }
  for (const YamlNode& n : f["obstacles"].items()) {
    Polygon p;
    if (readPolygon(n, p)) w.obstacles.push_back(p);
  }
  if (!(st = f.status())) return st;
  if (!(st = readCeiling(f, w))) return st;
  for (const YamlNode& n : f["wall_targets"].items()) {
    WallTarget t;
    t.x = n["x"].number(0);
    t.y = n["y"].number(0);
    t.z = n["z"].number(t.z);
    t.yaw_deg = n["yaw_deg"].number(0);
    t.size_m = n["size_m"].number(t.size_m);
    t.border_m = n["border_m"].number(t.border_m);
    t.payload = n["payload"].text();
    t.object = n["object"].text(t.object);
    t.object_width_m = n["object_width_m"].number(t.object_width_m);
    t.object_offset_m = n["object_offset_m"].number(t.object_offset_m);
    w.targets.push_back(t);
  }
  if (!(st = readRobot(f["robot"], path, w.robot))) return st;
  const YamlNode sensors = f["sensors"];
  const YamlNode laser = sensors["laser"];
  readMount(laser["mount"], w.laser.mount);
  w.laser.range_max_m = laser["range_max_m"].number(w.laser.range_max_m);
  w.laser.noise_m = laser["noise_m"].number(w.laser.noise_m);
  const YamlNode sonar = sensors["sonar"];
  RobotSpec& s = w.robot;
  s.sonar.noise_mm = sonar["noise_mm"].number(s.sonar.noise_mm);
  s.sonar.specular_incidence_deg =
      sonar["specular_incidence_deg"].number(s.sonar.specular_incidence_deg);
  s.sonar.specular_miss_prob = sonar["specular_miss_prob"].number(s.sonar.specular_miss_prob);
  if (!(s.sonar.noise_mm >= 0) ||
      !(s.sonar.specular_miss_prob >= 0 && s.sonar.specular_miss_prob <= 1))
    return sonar.fail("noise_mm must be ≥ 0 and specular_miss_prob 0 to 1");
  if (!(st = readCamera(sensors["ceiling_camera"], path, w.ceiling_camera))) return st;
  if (!(st = readCamera(sensors["front_camera"], path, w.front_camera))) return st;
  if (!(st = f.status())) return st;
  out = std::move(w);
  return Status::ok();
}

void applyRobotModel(RobotSpec& spec, const dev::arcos::RobotModel& model) {
  spec.model = model;
  const RobotLimitRequest& q = spec.request;
  // The world narrows a limit (a slower lab) but never raises it past the model's.
  auto narrow = [](double model_value, double asked) {
    return asked > 0 ? std::min(model_value, asked) : model_value;
  };
  spec.radius_m = q.radius_m > 0 ? q.radius_m : model.radiusM();
  spec.max_vel_mps = narrow(model.max_vel_mmps / 1000, q.max_vel_mps);
  spec.max_rotvel_dps = narrow(model.max_rvel_dps, q.max_rotvel_dps);
  spec.accel_mps2 = narrow(model.trans_accel_mmps2 / 1000, q.accel_mps2);
  spec.decel_mps2 = narrow(model.trans_decel_mmps2 / 1000, q.decel_mps2);
  spec.rot_accel_dps2 = narrow(model.rot_accel_dps2, q.rot_accel_dps2);
  spec.rot_decel_dps2 = narrow(model.rot_decel_dps2, q.rot_decel_dps2);
  spec.estop_decel_mps2 = model.trans_acc_top_mmps2 / 1000;
  spec.estop_rot_decel_dps2 = model.rot_acc_top_dps2;
  spec.wheel_base_m = model.wheelBaseM();
}

Status setCameraResolution(CameraSpec& cam, int w, int h) {
  if (w < 64 || h < 48 || w > 4096 || h > 4096)
    return {
        StatusCode::kInvalidArgument,
        "a camera size is 64x48 to 4096x4096, not " + std::to_string(w) + "x" + std::to_string(h),
        "sim"};
  loc::CameraInfo& ci = cam.info;
  const double s = static_cast<double>(w) / ci.width;
  ci.fx *= s;
  ci.fy *= s;
  ci.cx = (w - 1) / 2.0;
  ci.cy = (h - 1) / 2.0;
  ci.width = w;
  ci.height = h;
  return Status::ok();
}

Status setCameraResolution(CameraSpec& cam, const std::string& size) {
  int w = 0, h = 0;
  char tail = 0;
  if (std::sscanf(size.c_str(), "%dx%d%c", &w, &h, &tail) != 2)
    return {StatusCode::kInvalidArgument, "a camera size is WxH, e.g. 1280x960, not '" + size + "'",
            "sim"};
  return setCameraResolution(cam, w, h);
}

World defaultWorld() {
  World w;
  w.name = "default lab";
  w.bounds = {-0.5, -0.5, 7.0, 5.2};
  // A 6 × 4.2 m room.
  w.walls.push_back({{{-0.3, -0.3}, {6.3, -0.3}, {6.3, 4.5}, {-0.3, 4.5}}, true});
  w.obstacles.push_back({{{2.0, 2.8}, {2.5, 2.8}, {2.5, 3.3}, {2.0, 3.3}}, true});
  w.ceiling_height_m = 2.45;
  int id = 1;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 5; ++c) {
      CeilingLandmark l;
      l.id = id++;
      l.x = 0.2 + 1.4 * c;
      l.y = 0.1 + 1.4 * r;
      l.size_m = 0.12;
      l.payload = landmarkPayload(l);
      w.landmarks.push_back(l);
    }
  WallTarget t;
  t.x = 6.3;
  t.y = 1.5;
  t.yaw_deg = 180;  // facing into the room
  t.payload = "WMA:cup:goto:1.0,1.5";
  t.object = "cup";
  w.targets.push_back(t);
  w.robot.x = 1.0;
  w.robot.y = 1.0;
  dev::arcos::RobotModel p3dx_sh;
  dev::arcos::findRobotModel("p3dx-sh", p3dx_sh);
  applyRobotModel(w.robot, p3dx_sh);  // the default robot is the default model, all of it
  // Ceiling camera: 0.60 m up, optical axis straight up, image top towards the robot's front
  // (the localization contract's example mount 0,0,0.60,0,0,90).
  // A real mounting is never perfectly square: 0.6° roll and 0.8° pitch, and a lens with mild
  // barrel distortion — both known from the mount and the calibration.
  w.ceiling_camera.mount = {0, 0, 0.60, 0.6, -0.8, 90};
  w.ceiling_camera.info = {};
  w.ceiling_camera.info.dist = {-0.04, 0.01, 0, 0, 0};
  // The paper's field of view: 1.90 × 1.46 m at 1.85 m distance → fx ≈ 640·1.85/1.90.
  w.ceiling_camera.info.fx = w.ceiling_camera.info.fy = 623;
  w.ceiling_camera.info.name = "ceiling";
  w.front_camera.mount = {0.20, 0, 0.35, -90, 0, -90};
  w.front_camera.info.fx = w.front_camera.info.fy = 560;
  w.front_camera.info.name = "front";
  return w;
}

}  // namespace waymark::sim
