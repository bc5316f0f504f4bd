// The simulated robot's ARCOS server: the handshake (SYNC0/1/2 echoes, identity), OPEN/CLOSE,
// SIPs every 100 ms of simulation time, every command of docs/arcos.md, ESTOP semantics, the
// firmware watchdog (motors stop after `watchdog_ms` without a command), gripper state in the SIP
// and in 0xE0 packets, the model's sonar ring in the SIPs (SONAR switches its banks), and the
// simulator commands SIM_SET_POSE / SIM_RESET / SIM_EXIT. It speaks as the robot model of the
// robot's spec: that SYNC2 subtype, SIPs in that model's units, its limits in the config packet,
// and HOSTBAUD on serial links. Driven by poll(now) with simulation time, so it runs faster than
// real time in batch use.
#pragma once

#include <string>

#include "arcos/messages.h"
#include "arcos/packet.h"
#include "sim/sim_robot.h"
#include "sim/sonar_sim.h"
#include "transport/byte_stream.h"

namespace waymark::sim {

/// The gripper's switch byte of the 0xE0 packet and of the SIP (docs/arcos-notes.md "Gripper
/// switches"), from the simulated gripper's state.
uint8_t gripperSwitches(const GripperSim& g);

class ArcosServer {
 public:
  ArcosServer(SimRobot& robot, dev::ByteStream& link, std::string name = "Waymark");

  /// Reads pending bytes (without waiting), handles them, and sends what is due at `now` (s).
  void poll(double now);

  bool open() const { return state_ == State::kOpen; }
  bool exitRequested() const { return exit_requested_; }
  bool watchdogTripped() const { return watchdog_tripped_; }
  uint64_t commandsReceived() const { return commands_; }
  const SonarRing& sonar() const { return sonar_; }
  /// The serial rate now (0 on links without one): HOSTBAUD changes it, silence restores 9600.
  int baud() const { return baud_; }
  const dev::arcos::PacketDecoder& decoder() const { return decoder_; }
  /// Fault injection: the robot's controller restarts at `now`. It says nothing for `boot_s`
  /// (what arrives meanwhile is lost), then waits for a new handshake like a robot just powered
  /// on: motors off, baud back to 9600, odometry from the origin.
  void reboot(double now, double boot_s);
  int reboots() const { return reboots_; }

 private:
  enum class State { kSync0, kSync1, kSync2, kReady, kOpen };
  void handle(const dev::arcos::Packet& p, double now);
  void handleCommand(const dev::arcos::Packet& p);
  void sendSip();
  void handleSonarCommand(const std::optional<int>& arg);
  void setBaud(int baud);
  dev::arcos::ConfigPacket configPacket() const;
  void send(const std::vector<uint8_t>& b);

  SimRobot& robot_;
  dev::ByteStream& link_;
  SonarRing sonar_;
  std::string name_;
  int baud_ = 0;
  dev::arcos::PacketDecoder decoder_;
  State state_ = State::kSync0;
  double last_sip_ = -1, last_command_ = 0;
  bool watchdog_tripped_ = false, exit_requested_ = false;
  bool gripper_packets_ = false;
  int pending_gripper_value_cmd_ = 0;
  uint64_t commands_ = 0;
  double booting_until_ = -1;
  int reboots_ = 0;
};

}  // namespace waymark::sim
