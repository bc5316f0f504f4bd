#include "sim/arcos_server.h"

#include <algorithm>
#include <cmath>

#include "arcos/messages.h"
#include "common/stats.h"

namespace waymark::sim {

using namespace dev::arcos;

namespace {
constexpr int kHandshakeBaud = 9600;  // ARCOS answers the handshake at 9600 after power-up
}

ArcosServer::ArcosServer(SimRobot& robot, dev::ByteStream& link, std::string name)
    : robot_(robot),
      link_(link),
      sonar_(robot.world(), robot.spec().seed + 4),
      name_(std::move(name)) {
  if (link_.secondsPerByte() > 0 && link_.setBaud(kHandshakeBaud)) baud_ = kHandshakeBaud;
  decoder_.setTiming(link_.secondsPerByte());
}

void ArcosServer::send(const std::vector<uint8_t>& b) {
  // The simulated robot's reply to a client that went away is lost, as a real robot's is.
  if (link_.isOpen()) static_cast<void>(link_.write(b));
}

void ArcosServer::poll(double now) {
  uint8_t buf[1024];
  // Partial packets are timed on the wall clock: the link's timing is physical, whatever the
  // simulation's speed.
  const double wall = steadySeconds();
  const bool booting = now < booting_until_;
  while (true) {
    const int n = link_.read(buf, sizeof buf, 0);
    for (const Packet& p : decoder_.feed(buf, static_cast<size_t>(std::max(0, n)), wall))
      if (!booting) handle(p, now);
    if (n <= 0) break;
  }
  if (state_ != State::kOpen || booting) return;
  // Firmware watchdog: silence stops the motors (and they stay stopped until a new command).
  if (!watchdog_tripped_ && now - last_command_ > robot_.spec().watchdog_ms / 1000.0) {
    watchdog_tripped_ = true;
    robot_.stop();
    setBaud(kHandshakeBaud);  // a client that lost us after HOSTBAUD finds us at 9600 again
  }
  sonar_.poll(now, robot_.truePose());
  if (last_sip_ < 0 || now - last_sip_ >= 0.1 - 1e-9) {
    last_sip_ = last_sip_ < 0 ? now : last_sip_ + 0.1 * std::floor((now - last_sip_) / 0.1 + 1e-9);
    sendSip();
  }
}

void ArcosServer::reboot(double now, double boot_s) {
  ++reboots_;
  booting_until_ = now + boot_s;
  state_ = State::kSync0;
  robot_.enable(false);
  robot_.stop();
  robot_.resetOdometry();
  setBaud(kHandshakeBaud);
  gripper_packets_ = false;
  last_sip_ = -1;
  decoder_.reset();
}

void ArcosServer::handle(const Packet& p, double now) {
  ++commands_;
  last_command_ = now;
  watchdog_tripped_ = false;
  // A SYNC0 restarts the handshake from any state (a client that lost track of us).
  if (p.id == 0 && state_ != State::kOpen) {
    send(encodePacket(0));
    state_ = State::kSync1;
    return;
  }
  switch (state_) {
    case State::kSync0:
      return;  // nothing but SYNC0 is answered before the handshake
    case State::kSync1:
      if (p.id == 1) {
        send(encodePacket(1));
        state_ = State::kSync2;
      } else {
        state_ = State::kSync0;
      }
      return;
    case State::kSync2:
      if (p.id == 2) {
        send(encodeIdentity(name_, robot_.spec().model.robot_class, robot_.spec().model.subtype));
        state_ = State::kReady;
      } else {
        state_ = State::kSync0;
      }
      return;
    case State::kReady:
      if (p.id == kOpen) {
        state_ = State::kOpen;
        last_sip_ = -1;
        sonar_.restart(now);
      }
      return;
    case State::kOpen:
      if (p.id == kClose) {
        robot_.stop();
        robot_.enable(false);
        state_ = State::kSync0;
        gripper_packets_ = false;
        setBaud(kHandshakeBaud);
        return;
      }
      handleCommand(p);
      return;
  }
}

void ArcosServer::handleCommand(const Packet& p) {
  const auto arg = intArgument(p.data);
  const int v = arg.value_or(0);
  const double d2r = M_PI / 180;
  switch (p.id) {
    case kPulse:
      break;
    case kOpen:
      break;  // already open
    case kEnable:
      robot_.enable(v != 0);
      break;
    case kSetV:
      if (arg) robot_.setMaxVelocity(v / 1000.0);
      break;
    case kSetRV:
      if (arg) robot_.setMaxRotVelocity(v * d2r);
      break;
    case kSetO:
      robot_.resetOdometry();
      break;
    case kSetA:
      if (arg) robot_.setAccel(v / 1000.0);
      break;
    case kSetRA:
      if (arg) robot_.setRotAccel(v * d2r);
      break;
    case kSonar:
      handleSonarCommand(arg);
      break;
    case kMove:
      if (arg) robot_.move(v / 1000.0);
      break;
    case kVel:
      if (arg) robot_.setVelocity(v / 1000.0);
      break;
    case kRVel:
      if (arg) robot_.setRotVelocity(v * d2r);
      break;
    case kHead:
      if (arg) robot_.setHeading(v * d2r);
      break;
    case kDHead:
      if (arg) robot_.turnBy(v * d2r);
      break;
    case kVel2:
      if (arg) {
        // Negate first, then split: high byte left, low byte right, signed chars, 20 mm/s units.
        const uint16_t packed = static_cast<uint16_t>(static_cast<int16_t>(v));
        const int8_t l = static_cast<int8_t>(packed >> 8), r = static_cast<int8_t>(packed & 0xFF);
        const double unit = robot_.spec().model.vel2_divisor / 1000;  // m/s per VEL2 unit
        robot_.setWheels(l * unit, r * unit);
      }
      break;
    case kStop:
      robot_.stop();
      break;
    case kEStop:
      robot_.estop();
      break;
    case kConfig:
      send(encodeConfigPacket(configPacket()));
      break;
    case kHostBaud:
      if (arg && hostBaudRate(v) > 0) setBaud(hostBaudRate(v));
      break;
    case kGripper:
      if (arg) {
        if (v == kGripPressure || v == kLiftCarry)
          pending_gripper_value_cmd_ = v;
        else
          robot_.gripperCommand(v);
      }
      break;
    case kGripperVal:
      pending_gripper_value_cmd_ = 0;
      break;  // accepted, no effect in the model
    case kGripperPacRequest:
      gripper_packets_ = v == 2;
      break;
    case kSimSetPose: {
      int32_t x, y, th;
      if (decodeSimSetPose(p, x, y, th)) robot_.setTruePose({x / 1000.0, y / 1000.0, th * d2r});
      break;
    }
    case kSimReset:
      robot_.reset();
      break;
    case kSimExit:
      exit_requested_ = true;
      break;
    default:
      break;  // BATTERYINFO …: accepted, not modelled
  }
}

void ArcosServer::handleSonarCommand(const std::optional<int>& arg) {
  // SONAR (docs/arcos-notes.md "Sonar"): 0 all banks off, 1 all on; otherwise bits 1–4 say
  // which banks are on, as the SIP's FLAGS report them.
  if (!arg) return;
  const int v = *arg;
  if (v == 0)
    sonar_.setBanks(0);
  else if (v == 1)
    sonar_.setBanks(~0u);
  else if (v > 0)
    sonar_.setBanks(static_cast<unsigned>(v >> 1) & 0xF);
}

void ArcosServer::setBaud(int baud) {
  if (baud_ == 0 || baud == baud_) return;  // not a serial line, or already there
  if (link_.setBaud(baud)) {
    baud_ = baud;
    decoder_.reset();
    decoder_.setTiming(link_.secondsPerByte());
  }
}

ConfigPacket ArcosServer::configPacket() const {
  const RobotSpec& spec = robot_.spec();
  ConfigPacket c;
  c.type = spec.model.robot_class;
  c.subtype = spec.model.subtype;
  c.serial = "WM-SIM-0001";
  // Tops are the model's drive; maxes and accelerations what is in force (the world may have
  // narrowed them, SETA/SETRA changed them).
  const RobotModel& m = spec.model;
  auto u16 = [](double v) { return static_cast<uint16_t>(std::clamp(std::lround(v), 0L, 65535L)); };
  c.rotvel_top = u16(m.max_rvel_dps);
  c.transvel_top = u16(m.max_vel_mmps);
  c.rotacc_top = u16(m.rot_acc_top_dps2);
  c.transacc_top = u16(m.trans_acc_top_mmps2);
  c.rotvel_max = u16(spec.max_rotvel_dps);
  c.transvel_max = u16(spec.max_vel_mps * 1000);
  c.rot_accel = u16(robot_.rotAccel() * 180 / M_PI);
  c.rot_decel = u16(robot_.rotDecel() * 180 / M_PI);
  c.trans_accel = u16(robot_.accel() * 1000);
  c.trans_decel = u16(robot_.decel() * 1000);
  c.front_sonar = hasFrontSonar(m) ? 1 : 0;
  c.rear_sonar = hasRearSonar(m) ? 1 : 0;
  c.sonar_cycle_ms = static_cast<uint8_t>(std::clamp(m.sonar_cycle_ms, 0, 255));
  c.pwm_max = 1000;
  c.name = name_;
  c.sip_cycle_ms = 100;
  c.host_baud =
      static_cast<uint8_t>(std::max(0, hostBaudIndex(baud_ > 0 ? baud_ : kHandshakeBaud)));
  c.has_gripper = 1;
  c.low_battery = 110;
  c.rev_count = 16570;
  c.watchdog_ms = static_cast<uint16_t>(spec.watchdog_ms);
  c.stall_val = 110;
  c.stall_count = 100;
  c.joy_vel = 300;
  c.joy_rvel = 50;
  c.rot_kp = 40, c.rot_kv = 20, c.rot_ki = 0;
  c.trans_kp = 40, c.trans_kv = 20, c.trans_ki = 0;
  return c;
}

uint8_t gripperSwitches(const GripperSim& g) {
  // Limit and paddle switches are active low (0 = pressed); beams and motion active high.
  return static_cast<uint8_t>(
      (g.gripMoving() ? kSwGripMoving : 0) | (g.liftMoving() ? kSwLiftMoving : 0) |
      (g.closed() ? 0 : kSwLeftPaddle | kSwRightPaddle) | (g.inner_beam ? kSwInnerBeam : 0) |
      (g.outer_beam ? kSwOuterBeam : 0) | (g.liftUp() || g.liftDown() ? 0 : kSwLiftLimit) |
      (g.open() ? 0 : kSwGripOpen));
}

void ArcosServer::sendSip() {
  Sip s;
  const Pose2& o = robot_.odometry();
  const dev::arcos::RobotModel& m = robot_.spec().model;
  s.moving = robot_.moving();
  // SI to the model's robot units (docs/robot-models.md), positions mod 2^15.
  auto units = [&](double metres) {
    return static_cast<uint16_t>(std::lround(metres * 1000 / m.dist_conv)) & 0x7FFF;
  };
  s.xpos = units(o.x);
  s.ypos = units(o.y);
  const long turn = std::lround(2 * M_PI / m.angle_conv);
  long th = std::lround(o.th / m.angle_conv) % turn;
  if (th < 0) th += turn;
  s.thpos = static_cast<int16_t>(th);
  s.lvel = static_cast<int16_t>(std::lround(robot_.leftWheel() * 1000 / m.vel_conv));
  s.rvel = static_cast<int16_t>(std::lround(robot_.rightWheel() * 1000 / m.vel_conv));
  s.battery = 130;
  s.stall_bumpers =
      static_cast<uint16_t>((robot_.stallLeft() ? 1 : 0) | (robot_.rearBumpers() << 1) |
                            (robot_.stallRight() ? 0x100 : 0) | (robot_.frontBumpers() << 9));
  s.flags = static_cast<uint16_t>((robot_.enabled() ? 1 : 0) | ((sonar_.banks() & 0xF) << 1) |
                                  (robot_.estopActive() ? 0x20 : 0));
  for (const SonarReading& r : sonar_.take())
    s.sonars.push_back(
        {static_cast<uint8_t>(r.index),
         static_cast<uint16_t>(std::clamp(std::lround(r.range_mm / m.range_conv), 0L, 65535L))});
  const GripperSim& g = robot_.gripper();
  s.has_gripper = s.has_extended = true;
  s.gripstate = static_cast<uint8_t>(
      (g.open() ? kGripOpenBit : 0) | (g.closed() ? kGripClosedBit : 0) |
      (g.gripMoving() ? kGripMovingBit : 0) | (g.liftUp() ? kLiftUpBit : 0) |
      (g.liftDown() ? kLiftDownBit : 0) | (g.liftMoving() ? kLiftMovingBit : 0));
  s.digin = static_cast<uint8_t>((g.inner_beam ? kDiginInnerBeam : 0) |
                                 (g.outer_beam ? kDiginOuterBeam : 0));
  // The general-IO gripper's switches, where a standard client reads them (docs/arcos-notes.md
  // "Gripper switches"): the SIP byte after ANPORT.
  s.analog = gripperSwitches(g);
  s.battery_x10 = 130;
  s.rotvel = static_cast<int16_t>(std::lround(robot_.w() * 1800 / M_PI));
  send(encodeSip(s));
  if (gripper_packets_) {
    GripperPacket gp;
    gp.type = 2;
    gp.switches = gripperSwitches(g);
    send(encodeGripperPacket(gp));
  }
}

}  // namespace waymark::sim
