// The ARCOS robot client: handshake with the recovery rules of docs/arcos.md, typed commands in
// SI units (REP-103), SIP decoding into a time-stamped robot state with odometry unwrapped across
// the 15-bit position and 12-bit heading wrap-arounds, a watchdog feed, and link-loss detection.
// Thread use: spinOnce() from one I/O thread; commands and state() from any thread.
#pragma once

#include <atomic>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "arcos/messages.h"
#include "arcos/packet.h"
#include "arcos/robot_model.h"
#include "common/status.h"
#include "servo/gripper_request.h"
#include "transport/byte_stream.h"

namespace waymark::dev::arcos {

struct RobotClientParams {
  /// Time to wait for each handshake reply, ms (docs: ~1000).
  int reply_timeout_ms = 1000;
  /// SYNC0 restarts per baud rate before trying the next rate.
  int sync_attempts_per_baud = 3;
  /// After the handshake, OPEN is sent again this often until the first SIP comes (a noisy line
  /// may lose one), ms. Three SIP cycles (100 ms each) typical.
  int open_resend_ms = 300;
  /// Baud rates tried on serial links, in order.
  std::vector<int> baud_rates = {9600, 38400, 115200, 19200, 57600};
  /// The link counts as lost when no SIP arrived for this long, ms. The robot's own watchdog
  /// (typically 2000 ms) stops it; the console stops sending motion sooner. Typical 1000.
  int link_lost_ms = 1000;
  /// The motion state is re-sent at least this often, ms (≤ 500 keeps a 2 s watchdog fed).
  int motion_resend_ms = 400;
  /// PULSE interval while idle, ms.
  int pulse_ms = 500;
  /// The robot model to convert with, whatever the robot says it is (--robot-model /
  /// --robot-params). Unset: the built-in model of the SYNC2 subtype.
  std::optional<RobotModel> model;
  /// On a serial line, switch to the model's SwitchToBaudRate after the handshake (HOSTBAUD).
  bool switch_baud = true;
  /// After a baud switch, SIPs must come within this long or the link falls back to the
  /// handshake's rate, ms.
  int baud_fallback_ms = 1000;
};

enum class LinkState { kDisconnected, kSyncing, kConnected, kLost };
const char* linkStateName(LinkState s);

/// Robot state in SI units and REP-103 (x forward, y left, θ counter-clockwise), odometry frame.
struct RobotState {
  double stamp_s = 0;       // receive time of the SIP (the client's clock)
  double x_m = 0, y_m = 0;  // odometry position, unwrapped
  double theta_rad = 0;     // odometry heading, unwrapped (continuous, not mod 2π)
  double v_left_mps = 0, v_right_mps = 0;
  double v_mps = 0;    // (left + right) / 2
  double w_radps = 0;  // ROTVEL when the SIP has it, else from the wheels (DiffConv)
  double battery_v = 0;
  bool motors_enabled = false, estop_pressed = false, moving = false;
  bool stall_left = false, stall_right = false;
  uint8_t front_bumpers = 0, rear_bumpers = 0;  // bit per bumper
  bool has_gripper = false;
  uint8_t gripstate = 0;  // GRIPSTATE bits (kGripOpenBit …)
  bool inner_beam_broken = false, outer_beam_broken = false;
  std::optional<GripperPacket> gripper_packet;  // latest 0xE0, when requested
  std::vector<std::pair<int, double>> sonar_m;  // (index, range m) of this SIP's readings
  uint64_t sip_count = 0;
};

/// The gripper's state bits of a SIP, spelled out.
struct GripperStatus {
  bool present = false, open = false, closed = false, moving = false, lift_up = false,
       lift_down = false, lift_moving = false, inner_beam = false, outer_beam = false;
};
GripperStatus gripperStatus(const RobotState& s);
/// The GRIPPER command that carries out a mission's request (kGripStop for kNone).
GripperCmd gripperCommandFor(servo::GripperRequest r);

struct LinkStats {
  uint64_t packets = 0, bad_checksum = 0, bad_length = 0, garbage_bytes = 0, dropped_partials = 0;
  uint64_t failed_writes = 0;  // commands the link refused (a pulled cable, a closed port)
  int baud = 0;                // the serial line's rate now (0: no physical rate)
  double sip_rate_hz = 0;      // over the last second
  double last_sip_age_s = -1;  // −1 before the first SIP
};

class RobotClient {
 public:
  using Clock = std::function<double()>;  // seconds, monotonic
  RobotClient(ByteStream& link, RobotClientParams params = {}, Clock clock = {});

  /// Blocking handshake: SYNC0/1/2 with restarts and baud retries, then OPEN and a first SIP.
  /// `identity` receives "name/class/subtype".
  Status connect(std::string* identity = nullptr);
  /// Motors off and CLOSE (best effort), then disconnected.
  void disconnect();

  /// Reads what has arrived (waiting at most read_timeout_ms), updates the state, feeds the
  /// watchdog and checks for link loss. Call every 10–50 ms.
  void spinOnce(int read_timeout_ms = 0);

  // Commands. Motion commands are refused (kIoError) unless the link is connected.
  Status enableMotors(bool on);
  /// VEL + RVEL: translational m/s and rotational rad/s. Remembered as the motion state and
  /// re-sent by the watchdog feed.
  Status setVelocity(double v_mps, double w_radps);
  /// VEL2: wheel speeds, m/s (sent in 20 mm/s units, ±2.54 m/s).
  Status setWheelVelocities(double left_mps, double right_mps);
  Status setHeading(double theta_rad);       // HEAD, absolute (odometry frame)
  Status turnBy(double dtheta_rad);          // DHEAD
  Status move(double distance_m);            // MOVE
  Status setMaxVelocity(double v_mps);       // SETV
  Status setMaxRotVelocity(double w_radps);  // SETRV
  Status stop();                             // STOP (decelerate); clears the motion state
  /// ESTOP; clears the motion state and latches: motion commands are refused until
  /// enableMotors(true) re-arms the robot.
  Status estop();
  Status resetOdometry();  // SETO
  Status gripper(GripperCmd cmd);
  Status gripperValue(GripperCmd cmd, int value);  // GRIPPER 16/17 then GRIPPERVAL
  Status requestGripperPackets(bool on);
  /// Simulators only (SIM_SET_POSE, 224): moves the simulated robot to a true pose. Sent in
  /// the standard layout: argument-type byte 0, then int32 LE x mm, y mm, heading deg.
  Status simSetPose(double x_m, double y_m, double theta_rad);
  /// CONFIG: asks for the config packet (connect() asks once; config() shows the answer).
  Status requestConfig();

  LinkState linkState() const;
  RobotState state() const;
  LinkStats stats() const;
  const std::string& identity() const { return identity_; }
  /// An ESTOP was sent and motion is refused until enableMotors(true).
  bool estopLatched();
  /// The model the client converts with (after connect()), and why it is not the robot's own
  /// when it is not (unknown subtype, forced model); empty when all is well.
  RobotModel model() const;
  std::string modelWarning() const;
  /// The robot's config packet, once it has answered CONFIG.
  std::optional<ConfigPacket> config() const;
  /// What happened to the baud switch after the handshake ("" when none was tried).
  std::string baudNote() const;

 private:
  Status send(const std::vector<uint8_t>& packet);
  /// With write_mu_ held.
  Status sendLocked(const std::vector<uint8_t>& packet);
  Status sendMotion(const std::vector<uint8_t>& packets, bool moving);
  bool waitForPacket(int timeout_ms, Packet& out);
  bool waitForSip(int timeout_ms);
  void chooseModel(const std::string& subtype);
  void switchBaud(int handshake_baud);
  void handlePacket(const Packet& p, double now);
  double now() const { return clock_(); }

  ByteStream& link_;
  RobotClientParams params_;
  Clock clock_;
  PacketDecoder decoder_;        // used by the I/O thread only
  LinkStats counters_;           // decoder counters copied under mu_ for other threads
  std::vector<Packet> pending_;  // decoded during the handshake, not yet handled

  mutable std::mutex mu_;
  LinkState link_state_ = LinkState::kDisconnected;
  RobotState state_;
  std::string identity_;
  RobotModel model_;
  std::string model_warning_, baud_note_;
  std::optional<ConfigPacket> config_;
  int baud_ = 0;
  bool have_raw_ = false;
  int raw_x_ = 0, raw_y_ = 0, raw_th_ = 0;
  std::vector<double> sip_times_;
  double last_sip_time_ = -1;

  std::mutex write_mu_;
  std::vector<uint8_t> motion_packets_;  // re-sent by the watchdog feed; empty when idle
  bool estop_latched_ = false;
  double last_send_time_ = -1;
  std::atomic<uint64_t> failed_writes_{0};  // (counted under write_mu_, read by stats())
};

}  // namespace waymark::dev::arcos
