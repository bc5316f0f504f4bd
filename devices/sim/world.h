// The simulated world (a documented, versioned YAML/JSON file): walls and obstacles as polygons,
// a ceiling grid of QR landmarks with their payloads and the ceiling height, wall targets (a QR
// code framed by a pink border, with its payload and the object to grasp), the robot's start
// pose and limits, sensor mounts and camera calibrations. See resources/worlds/README.md.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "arcos/robot_model.h"
#include "common/status.h"
#include "loc/camera_model.h"

namespace waymark::sim {

constexpr int kWorldFormatVersion = 1;

struct Polygon {
  std::vector<cv::Point2d> points;  // world frame, metres
  bool closed = true;               // false: an open polyline (a wall)
};

struct CeilingLandmark {
  int id = 0;
  double x = 0, y = 0, yaw_deg = 0;  // code centre and reading direction, world frame
  double size_m = 0.12;              // outer finder edge to outer finder edge
  std::string payload;               // default WM:<id>:<x_cm>:<y_cm>[:<yaw>]
};

struct WallTarget {
  double x = 0, y = 0;     // centre of the code on the wall, world frame (m)
  double z = 0.35;         // height of the code centre above the floor (m)
  double yaw_deg = 0;      // direction the code faces (its normal), world frame
  double size_m = 0.10;    // code side
  double border_m = 0.03;  // pink border width around the quiet zone
  std::string payload;
  std::string object = "box";                            // the object standing in front of the code
  double object_width_m = 0.06, object_offset_m = 0.12;  // object centre in front of the code
};

/// What a world file asks of the robot beyond its model (0: the model's own). Limits only narrow
/// the model's; the radius replaces the model's (a robot carrying something wider).
struct RobotLimitRequest {
  double radius_m = 0;
  double max_vel_mps = 0, max_rotvel_dps = 0;
  double accel_mps2 = 0, decel_mps2 = 0, rot_accel_dps2 = 0, rot_decel_dps2 = 0;
};

struct SonarSpec {
  /// Range noise, standard deviation in mm (0: exact ranges). A real ring reads within ~1 %.
  double noise_mm = 5;
  /// A ray meeting a surface more obliquely than this (from its normal, degrees) is reflected
  /// away (a specular miss) with probability specular_miss_prob; the reading is then max range.
  double specular_incidence_deg = 60;
  double specular_miss_prob = 0.5;  // 0 turns specular misses off
};

struct RobotSpec {
  /// The Pioneer model the simulated robot emulates: its SYNC2 subtype, the units of its SIPs,
  /// and (through applyRobotModel) its geometry, limits, accelerations and sonar ring.
  dev::arcos::RobotModel model;
  double x = 0, y = 0, yaw_deg = 0;  // start pose
  /// What the world file asked for; applyRobotModel folds it into the values in force below.
  RobotLimitRequest request;
  // In force (the model's, narrowed by the world): set by applyRobotModel.
  double radius_m = 0.25;  // footprint (circle)
  double max_vel_mps = 2.2, max_rotvel_dps = 500;
  double accel_mps2 = 0.3, decel_mps2 = 0.6, rot_accel_dps2 = 100, rot_decel_dps2 = 100;
  double estop_decel_mps2 = 2.0, estop_rot_decel_dps2 = 500;  // the model's tops
  double wheel_base_m = 0.357;                                // 2 / DiffConvFactor (p3dx: 0.0056)
  int watchdog_ms = 2000;
  double odo_scale_error = 0.005;  // wheel-radius error (systematic drift), fraction
  double odo_noise = 0.002;        // random wheel-slip noise, fraction of distance
  uint64_t seed = 1;
  SonarSpec sonar;
};

struct LaserSpec {
  loc::Mount mount{0.15, 0, 0.3, 0, 0, 0};
  double range_min_m = 0.02, range_max_m = 5.6, noise_m = 0.01;
  int ares = 1024, amin = 44, amax = 725, afrt = 384;  // URG-04LX step geometry
};

struct CameraSpec {
  bool enabled = true;
  loc::Mount mount;
  loc::CameraInfo info;
  double exposure_ms = 1.0;
  double noise_sigma = 2.0;  // gray levels
  double vignetting = 0.15;  // 0 = even light; brightness loss at the corners
};

struct World {
  std::string name = "world";
  cv::Rect2d bounds{-5, -5, 10, 10};
  std::vector<Polygon> walls, obstacles;
  double ceiling_height_m = 2.45;
  std::vector<CeilingLandmark> landmarks;
  std::vector<WallTarget> targets;
  RobotSpec robot;
  LaserSpec laser;
  CameraSpec ceiling_camera, front_camera;
};

/// The landmark payload of the localization contract: WM:<id>:<x_cm>:<y_cm>[:<yaw_deg>].
std::string landmarkPayload(const CeilingLandmark& l);

/// Makes the robot the given model: its geometry (RobotRadius), speed limits, accelerations,
/// E-STOP deceleration and the wheel base its DiffConvFactor implies, each narrowed by what the
/// world asked (spec.request); the start pose, drift and watchdog stay.
void applyRobotModel(RobotSpec& spec, const dev::arcos::RobotModel& model);

/// Loads a world file. Relative calibration paths resolve against the world file's folder.
Status loadWorld(const std::string& path, World& out);

/// The camera made `width` × `height` pixels behind the same lens: focal lengths scaled with the
/// width, the principal point centred (a 1280×960 or 1920×1080 ceiling camera in place of the
/// world's own). Refuses sizes outside 64–4096.
Status setCameraResolution(CameraSpec& camera, int width, int height);
/// The same from "WxH", as the options give it.
Status setCameraResolution(CameraSpec& camera, const std::string& size);

/// The default world: the ceiling paper's geometry (codes 1.40 m apart on a 2.45 m ceiling, an
/// upward camera at 0.60 m) in a 6 × 5 m room with a wall target.
World defaultWorld();

}  // namespace waymark::sim
