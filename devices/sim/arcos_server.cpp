#include "sim/arcos_server.h"

#include <cmath>

#include "arcos/messages.h"

namespace waymark::sim {

using namespace dev::arcos;

ArcosServer::ArcosServer(SimRobot& robot, dev::ByteStream& link, std::string name,
                         std::string cls, std::string subtype)
    : robot_(robot), link_(link), name_(std::move(name)), cls_(std::move(cls)),
      subtype_(std::move(subtype)) {}

void ArcosServer::send(const std::vector<uint8_t>& b) {
  if (link_.isOpen()) link_.write(b);
}

void ArcosServer::poll(double now) {
  uint8_t buf[1024];
  while (true) {
    const int n = link_.read(buf, sizeof buf, 0);
    if (n <= 0) break;
    for (const Packet& p : decoder_.feed(buf, static_cast<size_t>(n))) handle(p, now);
  }
  if (state_ != State::kOpen) return;
  // Firmware watchdog: silence stops the motors (and they stay stopped until a new command).
  if (!watchdog_tripped_ && now - last_command_ > robot_.spec().watchdog_ms / 1000.0) {
    watchdog_tripped_ = true;
    robot_.stop();
  }
  if (last_sip_ < 0 || now - last_sip_ >= 0.1 - 1e-9) {
    last_sip_ = last_sip_ < 0 ? now : last_sip_ + 0.1 * std::floor((now - last_sip_) / 0.1 + 1e-9);
    sendSip();
  }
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
        send(encodeIdentity(name_, cls_, subtype_));
        state_ = State::kReady;
      } else {
        state_ = State::kSync0;
      }
      return;
    case State::kReady:
      if (p.id == kOpen) {
        state_ = State::kOpen;
        last_sip_ = -1;
      }
      return;
    case State::kOpen:
      if (p.id == kClose) {
        robot_.stop();
        robot_.enable(false);
        state_ = State::kSync0;
        gripper_packets_ = false;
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
    case kPulse: break;
    case kOpen: break;  // already open
    case kEnable: robot_.enable(v != 0); break;
    case kSetV: if (arg) robot_.setMaxVelocity(v / 1000.0); break;
    case kSetRV: if (arg) robot_.setMaxRotVelocity(v * d2r); break;
    case kSetO: robot_.resetOdometry(); break;
    case kMove: if (arg) robot_.move(v / 1000.0); break;
    case kVel: if (arg) robot_.setVelocity(v / 1000.0); break;
    case kRVel: if (arg) robot_.setRotVelocity(v * d2r); break;
    case kHead: if (arg) robot_.setHeading(v * d2r); break;
    case kDHead: if (arg) robot_.turnBy(v * d2r); break;
    case kVel2:
      if (arg) {
        // Negate first, then split: high byte left, low byte right, signed chars, 20 mm/s units.
        const uint16_t packed = static_cast<uint16_t>(static_cast<int16_t>(v));
        const int8_t l = static_cast<int8_t>(packed >> 8), r = static_cast<int8_t>(packed & 0xFF);
        robot_.setWheels(l * 0.02, r * 0.02);
      }
      break;
    case kStop: robot_.stop(); break;
    case kEStop: robot_.estop(); break;
    case kConfig:
      send(encodeConfigPacket(cls_, subtype_, "WM-SIM-0001",
                              static_cast<uint16_t>(robot_.spec().watchdog_ms),
                              static_cast<uint16_t>(robot_.spec().max_vel_mps * 1000),
                              static_cast<uint16_t>(robot_.spec().max_rotvel_dps)));
      break;
    case kGripper:
      if (arg) {
        if (v == kGripPressure || v == kLiftCarry) pending_gripper_value_cmd_ = v;
        else robot_.gripperCommand(v);
      }
      break;
    case kGripperVal: pending_gripper_value_cmd_ = 0; break;  // accepted, no effect in the model
    case kGripperPacRequest: gripper_packets_ = v == 2; break;
    case kSimSetPose:
      // SIM_SET_POSE: x mm, y mm as int32 LE, heading deg as int16 LE (raw, after the ID).
      if (p.data.size() >= 10) {
        auto i32 = [&](size_t o) {
          return static_cast<int32_t>(p.data[o] | (p.data[o + 1] << 8) | (p.data[o + 2] << 16) |
                                      (static_cast<uint32_t>(p.data[o + 3]) << 24));
        };
        const int16_t th = static_cast<int16_t>(p.data[8] | (p.data[9] << 8));
        robot_.setTruePose({i32(0) / 1000.0, i32(4) / 1000.0, th * d2r});
      }
      break;
    case kSimReset: robot_.reset(); break;
    case kSimExit: exit_requested_ = true; break;
    default: break;  // SETA, SETRA, SONAR, HOSTBAUD, BATTERYINFO …: accepted, not modelled
  }
}

void ArcosServer::sendSip() {
  Sip s;
  const Pose2& o = robot_.odometry();
  s.moving = robot_.moving();
  s.xpos = static_cast<uint16_t>(std::lround(o.x * 1000)) & 0x7FFF;
  s.ypos = static_cast<uint16_t>(std::lround(o.y * 1000)) & 0x7FFF;
  long th = std::lround(o.th / (2 * M_PI / 4096)) % 4096;
  if (th < 0) th += 4096;
  s.thpos = static_cast<int16_t>(th);
  s.lvel = static_cast<int16_t>(std::lround(robot_.leftWheel() * 1000));
  s.rvel = static_cast<int16_t>(std::lround(robot_.rightWheel() * 1000));
  s.battery = 130;
  s.stall_bumpers = static_cast<uint16_t>((robot_.stallLeft() ? 1 : 0) | (robot_.rearBumpers() << 1) |
                                          (robot_.stallRight() ? 0x100 : 0) |
                                          (robot_.frontBumpers() << 9));
  s.flags = static_cast<uint16_t>((robot_.enabled() ? 1 : 0) | (robot_.estopActive() ? 0x20 : 0));
  const GripperSim& g = robot_.gripper();
  s.has_gripper = s.has_extended = true;
  const bool grip_moving = std::abs(g.paddles - g.paddle_target) > 1e-3 && !g.holding;
  const bool lift_moving = std::abs(g.lift - g.lift_target) > 1e-3;
  s.gripstate = static_cast<uint8_t>((g.paddles >= 0.999 ? kGripOpenBit : 0) |
                                     (g.paddles <= 0.001 || g.holding ? kGripClosedBit : 0) |
                                     (grip_moving ? kGripMovingBit : 0) |
                                     (g.lift >= 0.999 ? kLiftUpBit : 0) |
                                     (g.lift <= 0.001 ? kLiftDownBit : 0) |
                                     (lift_moving ? kLiftMovingBit : 0));
  s.digin = static_cast<uint8_t>((g.inner_beam ? kDiginInnerBeam : 0) |
                                 (g.outer_beam ? kDiginOuterBeam : 0));
  s.battery_x10 = 130;
  s.rotvel = static_cast<int16_t>(std::lround(robot_.w() * 1800 / M_PI));
  send(encodeSip(s));
  if (gripper_packets_) {
    GripperPacket gp;
    gp.type = 2;
    // Paddle switches are active low: bit set = not pressed.
    gp.switches = static_cast<uint8_t>((grip_moving ? 0x80 : 0) | (lift_moving ? 0x40 : 0) |
                                       (g.holding ? 0 : 0x30) | (g.inner_beam ? 0x08 : 0) |
                                       (g.outer_beam ? 0x04 : 0) |
                                       (g.lift >= 0.999 || g.lift <= 0.001 ? 0 : 0x02));
    send(encodeGripperPacket(gp));
  }
}

}  // namespace waymark::sim
