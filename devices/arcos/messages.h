// Typed ARCOS messages: command numbers, the standard SIP with its optional trailing fields, the
// gripper packet, and the config packet — encoders and decoders for both ends of the link.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "arcos/packet.h"

namespace waymark::dev::arcos {

enum Cmd : uint8_t {
  kPulse = 0,
  kOpen = 1,
  kClose = 2,
  kEnable = 4,
  kSetA = 5,
  kSetV = 6,
  kSetO = 7,
  kMove = 8,
  kSetRV = 10,
  kVel = 11,
  kHead = 12,
  kDHead = 13,
  kConfig = 18,
  kRVel = 21,
  kSetRA = 23,
  kSonar = 28,
  kStop = 29,
  kVel2 = 32,
  kGripper = 33,
  kGripperVal = 36,
  kGripperPacRequest = 37,
  kHostBaud = 50,
  kEStop = 55,
  kBatteryInfo = 62,
  kSimSetPose = 224,
  kSimReset = 225,
  kSimExit = 239,
};

enum GripperCmd : uint8_t {
  kGripOpen = 1,
  kGripClose = 2,
  kGripStop = 3,
  kLiftUp = 4,
  kLiftDown = 5,
  kLiftStop = 6,
  kGripStore = 7,
  kGripDeploy = 8,
  kGripHalt = 15,
  kGripPressure = 16,
  kLiftCarry = 17,
};

/// The gripper's commands a remote console sends by name (open, close, stop, lift_up, lift_down,
/// lift_stop, store, deploy); "" for the others.
const char* gripperCommandName(GripperCmd c);
/// The command of a name gripperCommandName gives; false for any other name.
bool gripperCommandFromName(const std::string& name, GripperCmd& c);

constexpr uint8_t kSipStopped = 0x32, kSipMoving = 0x33, kConfigPacket = 0x20,
                  kGripperPacket = 0xE0;

// GRIPSTATE bits in the SIP; break beams in DIGIN.
constexpr uint8_t kGripOpenBit = 0x01, kGripClosedBit = 0x02, kGripMovingBit = 0x04,
                  kLiftUpBit = 0x10, kLiftDownBit = 0x20, kLiftMovingBit = 0x40;
constexpr uint8_t kDiginInnerBeam = 0x08, kDiginOuterBeam = 0x04;
// The gripper's switch byte (0xE0 packet, and the SIP byte after ANPORT): paddles, the open
// limit and the lift limit are active low (0 = pressed); beams and motion active high.
constexpr uint8_t kSwGripOpen = 0x01, kSwLiftLimit = 0x02, kSwOuterBeam = 0x04, kSwInnerBeam = 0x08,
                  kSwLeftPaddle = 0x10, kSwRightPaddle = 0x20, kSwLiftMoving = 0x40,
                  kSwGripMoving = 0x80;

/// The standard SIP in device units, as on the wire.
struct Sip {
  bool moving = false;          // id 0x33
  uint16_t xpos = 0, ypos = 0;  // mm, 15 significant bits
  int16_t thpos = 0;            // 2π/4096 rad
  int16_t lvel = 0, rvel = 0;   // mm/s
  uint8_t battery = 0;          // 0.1 V
  uint16_t stall_bumpers = 0;
  int16_t control = 0;
  uint16_t flags = 0;  // bit 0 motors enabled, bits 1–4 sonar banks on, bit 5 e-stop
  uint8_t compass = 0;
  std::vector<std::pair<uint8_t, uint16_t>> sonars;
  // Optional trailing fields: present when has_* is set.
  bool has_gripper = false;
  uint8_t gripstate = 0, anport = 0, analog = 0, digin = 0, digout = 0;
  bool has_extended = false;
  uint16_t battery_x10 = 0;
  uint8_t charge_state = 0;
  int16_t rotvel = 0;  // 0.1 deg/s
  uint16_t fault_flags = 0;
};

std::vector<uint8_t> encodeSip(const Sip& s);
/// Parses a SIP packet (id 0x32/0x33); nullopt when the standard part is truncated.
std::optional<Sip> decodeSip(const Packet& p);

/// Gripper packet 0xE0: [type][switches][grasp time].
struct GripperPacket {
  uint8_t type = 2;      // 1 USERIO, 2 GENIO
  uint8_t switches = 0;  // bit 7 grip moving, 6 lift moving, 4/5 paddles (active low),
                         // 3 inner beam, 2 outer beam, 1 low = lift at limit
  uint8_t grasp_time = 10;
};
std::vector<uint8_t> encodeGripperPacket(const GripperPacket& g);
std::optional<GripperPacket> decodeGripperPacket(const Packet& p);

/// The SYNC2 reply: three NUL-terminated strings.
std::vector<uint8_t> encodeIdentity(const std::string& name, const std::string& cls,
                                    const std::string& subtype);
bool decodeIdentity(const Packet& p, std::string& name, std::string& cls, std::string& subtype);

/// The config packet (0x20) in ARIA's field order, as far as Waymark reads it. Speeds in mm/s and
/// deg/s, accelerations in mm/s² and deg/s² (physical units on the wire, not robot units).
struct ConfigPacket {
  std::string type, subtype, serial;
  uint8_t four_mots = 0;
  uint16_t rotvel_top = 0, transvel_top = 0, rotacc_top = 0, transacc_top = 0, pwm_max = 0;
  std::string name;
  uint8_t sip_cycle_ms = 100, host_baud = 0, aux_baud = 0;  // baud indices: 0=9600 … 4=115200
  uint16_t has_gripper = 0, front_sonar = 0;
  uint8_t rear_sonar = 0;
  uint16_t low_battery = 0, rev_count = 0, watchdog_ms = 0;
  uint8_t normal_mpacs = 0;
  uint16_t stall_val = 0, stall_count = 0, joy_vel = 0, joy_rvel = 0;
  uint16_t rotvel_max = 0, transvel_max = 0;
  uint16_t rot_accel = 0, rot_decel = 0, rot_kp = 0, rot_kv = 0, rot_ki = 0;
  uint16_t trans_accel = 0, trans_decel = 0, trans_kp = 0, trans_kv = 0, trans_ki = 0;
  uint8_t front_bumps = 0, rear_bumps = 0, has_charger = 0;
  uint8_t sonar_cycle_ms = 0;  // one bank's firing cycle
  int fields = 0;              // decode: how many fields after the three strings were present
};
std::vector<uint8_t> encodeConfigPacket(const ConfigPacket& c);
/// Parses a config packet; nullopt when even the three type strings are missing. Fields past a
/// short packet's end keep their defaults (`fields` tells how many were read).
std::optional<ConfigPacket> decodeConfigPacket(const Packet& p);

/// SIM_SET_POSE (224) in the standard layout: argument-type byte 0, then int32 LE x (mm),
/// y (mm), heading (deg). decodeSimSetPose reads it back; false for a short packet.
std::vector<uint8_t> encodeSimSetPose(int32_t x_mm, int32_t y_mm, int32_t heading_deg);
bool decodeSimSetPose(const Packet& p, int32_t& x_mm, int32_t& y_mm, int32_t& heading_deg);

/// HOSTBAUD's index for a baud rate (0 = 9600 … 4 = 115200), −1 for a rate it cannot name.
int hostBaudIndex(int baud);
int hostBaudRate(int index);

}  // namespace waymark::dev::arcos
