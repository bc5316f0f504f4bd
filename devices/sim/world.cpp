#include "sim/world.h"

#include <cmath>

#include "common/yaml_io.h"

namespace waymark::sim {
namespace {

std::string folderOf(const std::string& path) {
  const size_t s = path.rfind('/');
  return s == std::string::npos ? "." : path.substr(0, s);
}

bool readPolygon(const cv::FileNode& n, Polygon& p, std::string& err) {
  std::vector<double> v;
  if (!n["box"].empty()) {
    if (!readNumbers(n["box"], v) || (v.size() != 4 && v.size() != 5)) {
      err = "box needs [cx, cy, w, h] or [cx, cy, w, h, yaw_deg]";
      return false;
    }
    const double yaw = v.size() == 5 ? v[4] * M_PI / 180 : 0;
    const double c = std::cos(yaw), s = std::sin(yaw);
    for (auto [dx, dy] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) {
      const double lx = dx * v[2] / 2, ly = dy * v[3] / 2;
      p.points.push_back({v[0] + c * lx - s * ly, v[1] + s * lx + c * ly});
    }
    p.closed = true;
    return true;
  }
  if (!readNumbers(n["points"], v) || v.size() < 4 || v.size() % 2) {
    err = "points needs an even count of at least 4 numbers";
    return false;
  }
  for (size_t i = 0; i + 1 < v.size(); i += 2) p.points.push_back({v[i], v[i + 1]});
  p.closed = n["closed"].empty() ? true : static_cast<int>(n["closed"]) != 0;
  return true;
}

double num(const cv::FileNode& n, double def) {
  return n.empty() || !(n.isReal() || n.isInt()) ? def : static_cast<double>(n);
}

Status readMount(const cv::FileNode& n, loc::Mount& m, const std::string& where) {
  if (n.empty()) return Status::ok();
  std::vector<double> v;
  if (!readNumbers(n, v) || v.size() != 6)
    return {StatusCode::kCorrupt, "mount needs [x, y, z, roll, pitch, yaw]", where};
  m = {v[0], v[1], v[2], v[3], v[4], v[5]};
  return Status::ok();
}

// A path from the world file, relative to the world file's folder unless absolute.
std::string relativeTo(const std::string& dir, const std::string& file) {
  return !file.empty() && file[0] != '/' ? dir + "/" + file : file;
}

Status readCamera(const cv::FileNode& n, const std::string& dir, CameraSpec& c,
                  const std::string& where) {
  if (n.empty()) return Status::ok();
  c.enabled = n["enabled"].empty() || static_cast<int>(n["enabled"]) != 0;
  Status st = readMount(n["mount"], c.mount, where);
  if (!st) return st;
  if (!n["calibration"].empty()) {
    st = loc::loadCameraInfo(relativeTo(dir, static_cast<std::string>(n["calibration"])), c.info);
    if (!st) return st;
  }
  c.exposure_ms = num(n["exposure_ms"], c.exposure_ms);
  c.noise_sigma = num(n["noise_sigma"], c.noise_sigma);
  c.vignetting = num(n["vignetting"], c.vignetting);
  return Status::ok();
}

}  // namespace

std::string landmarkPayload(const CeilingLandmark& l) {
  std::string s = "WM:" + std::to_string(l.id) + ":" + std::to_string(std::lround(l.x * 100)) +
                  ":" + std::to_string(std::lround(l.y * 100));
  if (std::lround(l.yaw_deg) != 0) s += ":" + std::to_string(std::lround(l.yaw_deg));
  return s;
}

Status loadWorld(const std::string& path, World& out) {
  cv::FileStorage fs;
  Status st = openStructuredFile(path, fs);
  if (!st) return st;
  try {
    if (static_cast<std::string>(fs["format"]) != "waymark-world")
      return {StatusCode::kCorrupt, "not a Waymark world file (format: waymark-world missing)", path};
    if (static_cast<int>(fs["version"]) != kWorldFormatVersion)
      return {StatusCode::kUnsupported, "world format version not supported", path};
    World w = defaultWorld();
    w.walls.clear();
    w.obstacles.clear();
    w.landmarks.clear();
    w.targets.clear();
    const std::string dir = folderOf(path);
    if (!fs["name"].empty()) w.name = static_cast<std::string>(fs["name"]);
    std::vector<double> b;
    if (readNumbers(fs["bounds"], b)) {
      if (b.size() != 4 || b[2] <= b[0] || b[3] <= b[1])
        return {StatusCode::kCorrupt, "bounds needs [xmin, ymin, xmax, ymax]", path};
      w.bounds = {b[0], b[1], b[2] - b[0], b[3] - b[1]};
    }
    std::string err;
    for (const auto& n : fs["walls"]) {
      Polygon p;
      if (!readPolygon(n, p, err)) return {StatusCode::kCorrupt, "wall: " + err, path};
      w.walls.push_back(p);
    }
    for (const auto& n : fs["obstacles"]) {
      Polygon p;
      if (!readPolygon(n, p, err)) return {StatusCode::kCorrupt, "obstacle: " + err, path};
      w.obstacles.push_back(p);
    }
    const cv::FileNode ceil = fs["ceiling"];
    if (!ceil.empty()) {
      w.ceiling_height_m = num(ceil["height_m"], w.ceiling_height_m);
      const cv::FileNode grid = ceil["grid"];
      if (!grid.empty()) {
        const int rows = static_cast<int>(grid["rows"]), cols = static_cast<int>(grid["cols"]);
        const double sp = num(grid["spacing_m"], 1.4), size = num(grid["size_m"], 0.12);
        std::vector<double> o;
        readNumbers(grid["origin"], o);
        const double ox = o.size() == 2 ? o[0] : 0, oy = o.size() == 2 ? o[1] : 0;
        if (rows <= 0 || cols <= 0 || static_cast<long long>(rows) * cols > 10000)
          return {StatusCode::kCorrupt, "ceiling grid rows/cols out of range", path};
        for (int r = 0; r < rows; ++r)
          for (int c = 0; c < cols; ++c) {
            CeilingLandmark l;
            l.id = r * cols + c + 1;
            l.x = ox + c * sp;
            l.y = oy + r * sp;
            l.size_m = size;
            l.yaw_deg = num(grid["yaw_deg"], 0);
            l.payload = landmarkPayload(l);
            w.landmarks.push_back(l);
          }
      }
      for (const auto& n : ceil["landmarks"]) {
        CeilingLandmark l;
        l.id = static_cast<int>(n["id"]);
        l.x = num(n["x"], 0);
        l.y = num(n["y"], 0);
        l.yaw_deg = num(n["yaw_deg"], 0);
        l.size_m = num(n["size_m"], 0.12);
        l.payload = n["payload"].empty() ? landmarkPayload(l) : static_cast<std::string>(n["payload"]);
        w.landmarks.push_back(l);
      }
    }
    for (const auto& n : fs["wall_targets"]) {
      WallTarget t;
      t.x = num(n["x"], 0);
      t.y = num(n["y"], 0);
      t.z = num(n["z"], t.z);
      t.yaw_deg = num(n["yaw_deg"], 0);
      t.size_m = num(n["size_m"], t.size_m);
      t.border_m = num(n["border_m"], t.border_m);
      t.payload = static_cast<std::string>(n["payload"]);
      if (!n["object"].empty()) t.object = static_cast<std::string>(n["object"]);
      t.object_width_m = num(n["object_width_m"], t.object_width_m);
      t.object_offset_m = num(n["object_offset_m"], t.object_offset_m);
      w.targets.push_back(t);
    }
    const cv::FileNode r = fs["robot"];
    if (!r.empty()) {
      RobotSpec& s = w.robot;
      if (!r["model"].empty() || !r["params"].empty()) {
        // A Pioneer model by name and/or a parameter file (relative to the world file); the
        // world's own radius and limits below override the model's.
        const std::string params = r["params"].empty() ? "" : relativeTo(dir, static_cast<std::string>(r["params"]));
        dev::arcos::RobotModel m;
        st = dev::arcos::resolveRobotModel(r["model"].empty() ? "" : static_cast<std::string>(r["model"]), params, m);
        if (!st) return {st.code(), "robot: " + st.message(), path};
        applyRobotModel(s, m);
      }
      s.x = num(r["x"], s.x);
      s.y = num(r["y"], s.y);
      s.yaw_deg = num(r["yaw_deg"], s.yaw_deg);
      s.radius_m = num(r["radius_m"], s.radius_m);
      s.max_vel_mps = num(r["max_vel_mps"], s.max_vel_mps);
      s.max_rotvel_dps = num(r["max_rotvel_dps"], s.max_rotvel_dps);
      s.accel_mps2 = num(r["accel_mps2"], s.accel_mps2);
      s.rot_accel_dps2 = num(r["rot_accel_dps2"], s.rot_accel_dps2);
      s.watchdog_ms = static_cast<int>(num(r["watchdog_ms"], s.watchdog_ms));
      s.odo_scale_error = num(r["odo_scale_error"], s.odo_scale_error);
      s.odo_noise = num(r["odo_noise"], s.odo_noise);
      s.seed = static_cast<uint64_t>(num(r["seed"], static_cast<double>(s.seed)));
    }
    const cv::FileNode sensors = fs["sensors"];
    if (!sensors.empty()) {
      const cv::FileNode l = sensors["laser"];
      if (!l.empty()) {
        st = readMount(l["mount"], w.laser.mount, path);
        if (!st) return st;
        w.laser.range_max_m = num(l["range_max_m"], w.laser.range_max_m);
        w.laser.noise_m = num(l["noise_m"], w.laser.noise_m);
      }
      st = readCamera(sensors["ceiling_camera"], dir, w.ceiling_camera, path);
      if (!st) return st;
      st = readCamera(sensors["front_camera"], dir, w.front_camera, path);
      if (!st) return st;
    }
    out = std::move(w);
  } catch (const cv::Exception& e) {
    return {StatusCode::kCorrupt, std::string("world file: ") + e.err, path};
  } catch (const std::exception& e) {
    return {StatusCode::kCorrupt, std::string("world file: ") + e.what(), path};
  }
  return Status::ok();
}

void applyRobotModel(RobotSpec& spec, const dev::arcos::RobotModel& model) {
  spec.model = model;
  spec.radius_m = model.radiusM();
  spec.max_vel_mps = model.max_vel_mmps / 1000;
  spec.max_rotvel_dps = model.max_rvel_dps;
  spec.wheel_base_m = model.wheelBaseM();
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
