// Pioneer-family robot models (docs/robot-models.md): what one robot unit is for positions,
// headings, wheel speeds and sonar ranges, the robot's geometry and speed limits, whether it
// takes MOVE, the baud rate to switch to after the handshake, and the accessories its parameter
// file lists. A built-in table holds the standard subtypes; a lab's own ".p" parameter file
// (the standard Pioneer client library's format) overrides it.
#pragma once

#include <istream>
#include <string>
#include <vector>

#include "common/status.h"

namespace waymark::dev::arcos {

struct RobotModel {
  std::string subtype = "p3dx-sh";  // the SYNC2 subtype this model answers to
  std::string robot_class = "Pioneer";
  // Conversion factors: physical = raw × factor.
  double dist_conv = 1.0;                     // mm per XPOS/YPOS unit
  double angle_conv = 0.0015339807878856412;  // rad per THPOS unit (2π/4096)
  double vel_conv = 1.0;                      // mm/s per L VEL / R VEL unit
  double range_conv = 1.0;                    // mm per sonar unit
  double diff_conv = 0.0056;  // rad/s per mm/s of (right − left)/2, when ROTVEL is absent
  double vel2_divisor = 20;   // mm/s per VEL2 unit
  // Geometry, mm. length_front/rear 0 in a file means half the length.
  double radius_mm = 250, width_mm = 425, length_mm = 511;
  double length_front_mm = 210, length_rear_mm = 301;
  // Limits. The accelerations are what ARCOS applies when the client sets none (SETA/SETRA);
  // the tops are the drive's most (the config packet's TransAccTop/RotAccTop), which is also
  // the E-STOP deceleration. docs/arcos-notes.md "Each model's limits" says where they come from.
  double max_vel_mmps = 2200, max_rvel_dps = 500;
  double trans_accel_mmps2 = 300, trans_decel_mmps2 = 600;
  double rot_accel_dps2 = 100, rot_decel_dps2 = 100;
  double trans_acc_top_mmps2 = 2000, rot_acc_top_dps2 = 500;
  int switch_to_baud = 38400;  // 0 or 9600: stay at 9600
  bool has_move_command = true;
  // Accessories listed in the parameter file (one entry per repeated key line, as written).
  std::vector<std::string> sonar_units, ir_units;
  // The sonar ring: one transducer per SonarUnit line ("index x_mm y_mm heading_deg"), read
  // from sonar_units. Beam, range and firing cycle are the ARCOS sonar's (Polaroid 6500).
  struct Sonar {
    int index = 0;
    double x_mm = 0, y_mm = 0, th_deg = 0;
  };
  std::vector<Sonar> sonars;
  double sonar_max_range_mm = 5000;  // no echo within this: the reading is this range
  double sonar_beam_deg = 30;        // full cone width
  int sonar_cycle_ms = 40;           // one transducer of each bank of 8 fires per cycle
  bool has_laser = false;
  double laser_x_mm = 0, laser_y_mm = 0, laser_th_deg = 0;

  double lengthFront() const { return length_front_mm > 0 ? length_front_mm : length_mm / 2; }
  double lengthRear() const { return length_rear_mm > 0 ? length_rear_mm : length_mm / 2; }
  /// The robot's own radius (RobotRadius), metres: the circle navigation keeps clear.
  double radiusM() const { return radius_mm / 1000; }
  /// Wheel base implied by DiffConvFactor, metres (ω = (r − l) / base).
  double wheelBaseM() const { return 2.0 / diff_conv / 1000; }
};

/// Reads sonar_units into sonars. A line that is not "index x y heading" (numbers, index
/// 0–255, each index once) fails with kCorrupt naming it, and leaves `model` as it was.
Status parseSonarUnits(RobotModel& model);
/// The front array (transducers 0–7) and the rear (8–15) as the config packet's flags.
bool hasFrontSonar(const RobotModel& m);
bool hasRearSonar(const RobotModel& m);

/// The built-in table: the fifteen subtypes of docs/robot-models.md.
const std::vector<RobotModel>& builtinRobotModels();
/// The built-in model for a subtype (case-insensitive); false when there is none.
bool findRobotModel(const std::string& subtype, RobotModel& out);
/// The subtypes of the built-in table, comma-separated (for help texts and errors).
std::string builtinRobotModelNames();

/// Reads a parameter file ("Key value ; comment" lines, "Section NAME", optional first line
/// "ConfigVersion 2.0") over `model`: keys it knows replace the fields, unknown keys are
/// ignored. A line whose value cannot be read fails the whole file (kCorrupt, every bad line
/// named "NAME:LINE: …") and leaves `model` as it was.
Status parseRobotParams(std::istream& in, const std::string& name, RobotModel& model);
Status loadRobotParams(const std::string& path, RobotModel& model);

/// The model a client or simulator uses: `--robot-params FILE` (over the built-in model of the
/// file's subtype, or of `name`), else the built-in model called `name`. kNotFound for an unknown
/// name with no file.
Status resolveRobotModel(const std::string& name, const std::string& params_path, RobotModel& out);

/// One line for the operator: "p3dx (0.485 mm/unit, 0.001534 rad/unit, vel ×1, sonar ×1)".
std::string describeRobotModel(const RobotModel& m);

}  // namespace waymark::dev::arcos
