#include "arcos/robot_client.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>

#include "common/stats.h"

namespace waymark::dev::arcos {
namespace {

constexpr double kThetaUnit = 2 * M_PI / 4096;  // THPOS units, rad

// Signed difference of two wrapped counters of `bits` bits.
int wrapDelta(int now, int before, int bits) {
  const int mod = 1 << bits, half = mod / 2;
  int d = (now - before) % mod;
  if (d >= half) d -= mod;
  if (d < -half) d += mod;
  return d;
}

int roundClamp(double v, int lo, int hi) {
  return static_cast<int>(std::clamp(std::lround(v), static_cast<long>(lo), static_cast<long>(hi)));
}

}  // namespace

const char* linkStateName(LinkState s) {
  switch (s) {
    case LinkState::kDisconnected: return "disconnected";
    case LinkState::kSyncing: return "syncing";
    case LinkState::kConnected: return "connected";
    case LinkState::kLost: return "link lost";
  }
  return "?";
}

RobotClient::RobotClient(ByteStream& link, RobotClientParams params, Clock clock)
    : link_(link), params_(std::move(params)), clock_(clock ? std::move(clock) : steadySeconds) {}

Status RobotClient::send(const std::vector<uint8_t>& packet) {
  std::lock_guard<std::mutex> lk(write_mu_);
  const Status st = link_.write(packet);
  if (st) last_send_time_ = now();
  return st;
}

bool RobotClient::waitForPacket(int timeout_ms, Packet& out) {
  const double deadline = now() + timeout_ms / 1000.0;
  uint8_t buf[512];
  while (true) {
    if (!pending_.empty()) {
      out = std::move(pending_.front());
      pending_.erase(pending_.begin());
      return true;
    }
    const double left = deadline - now();
    if (left <= 0) return false;
    const int n = link_.read(buf, sizeof buf, std::max(1, static_cast<int>(left * 1000)));
    if (n < 0) return false;
    if (n > 0) {
      auto packets = decoder_.feed(buf, static_cast<size_t>(n));
      pending_.insert(pending_.end(), packets.begin(), packets.end());
    }
  }
}

Status RobotClient::connect(std::string* identity) {
  {
    std::lock_guard<std::mutex> lk(mu_);
    link_state_ = LinkState::kSyncing;
  }
  // Only serial links have baud rates to try; a pty or socket gets one round.
  std::vector<int> bauds = params_.baud_rates;
  if (!link_.setBaud(bauds.empty() ? 9600 : bauds.front())) bauds = {0};
  for (int baud : bauds) {
    if (baud > 0) link_.setBaud(baud);
    for (int attempt = 0; attempt < params_.sync_attempts_per_baud; ++attempt) {
      if (!link_.isOpen()) break;
      decoder_.reset();
      pending_.clear();
      int expect = 0;
      bool restart = false;
      if (!send(command(0))) break;
      while (!restart) {
        Packet p;
        if (!waitForPacket(params_.reply_timeout_ms, p)) {
          restart = true;
          break;
        }
        if (p.id == kSipStopped || p.id == kSipMoving) {
          // The server is already open from an earlier session: close it and start over.
          send(command(kClose));
          std::this_thread::sleep_for(std::chrono::milliseconds(100));
          restart = true;
          break;
        }
        if (p.id != expect) {  // a wrong reply: restart at SYNC0
          restart = true;
          break;
        }
        if (expect == 2) {
          std::string name, cls, sub;
          decodeIdentity(p, name, cls, sub);
          identity_ = name + "/" + cls + "/" + sub;
          if (identity) *identity = identity_;
          send(command(kOpen));
          // The first SIP confirms the server is streaming.
          const double deadline = now() + 2.0;
          while (now() < deadline) {
            Packet q;
            if (!waitForPacket(200, q)) continue;
            if (q.id == kSipStopped || q.id == kSipMoving) {
              std::lock_guard<std::mutex> lk(mu_);
              link_state_ = LinkState::kConnected;
              pending_.insert(pending_.begin(), q);
              break;
            }
          }
          {
            std::lock_guard<std::mutex> lk(mu_);
            if (link_state_ != LinkState::kConnected) {
              link_state_ = LinkState::kDisconnected;
              return {StatusCode::kIoError, "robot synchronised but sent no SIP after OPEN",
                      link_.describe()};
            }
          }
          const double t = now();
          for (const Packet& q : pending_) handlePacket(q, t);
          pending_.clear();
          return Status::ok();
        }
        ++expect;
        if (!send(command(static_cast<uint8_t>(expect)))) break;
      }
    }
  }
  std::lock_guard<std::mutex> lk(mu_);
  link_state_ = LinkState::kDisconnected;
  return {StatusCode::kIoError,
          link_.isOpen() ? "no ARCOS handshake reply (is a robot there, at this baud rate?)"
                         : "link closed: " + link_.lastError().message(),
          link_.describe()};
}

void RobotClient::disconnect() {
  if (link_.isOpen()) {
    send(command(kEnable, 0));
    send(command(kClose));
  }
  std::lock_guard<std::mutex> lk(mu_);
  link_state_ = LinkState::kDisconnected;
  std::lock_guard<std::mutex> lw(write_mu_);
  motion_packets_.clear();
}

void RobotClient::handlePacket(const Packet& p, double t) {
  if (p.id == kGripperPacket) {
    if (auto g = decodeGripperPacket(p)) {
      std::lock_guard<std::mutex> lk(mu_);
      state_.gripper_packet = *g;
    }
    return;
  }
  const auto sip = decodeSip(p);
  if (!sip) return;
  std::lock_guard<std::mutex> lk(mu_);
  if (have_raw_) {
    // Integrate the wrapped counters' changes (15-bit mm, 12-bit heading) into SI odometry.
    state_.x_m += wrapDelta(sip->xpos, raw_x_, 15) / 1000.0;
    state_.y_m += wrapDelta(sip->ypos, raw_y_, 15) / 1000.0;
    state_.theta_rad += wrapDelta(sip->thpos & 0xFFF, raw_th_, 12) * kThetaUnit;
  } else {
    state_.x_m = static_cast<int16_t>(sip->xpos << 1) / 2 / 1000.0;  // sign-extend 15 bits
    state_.y_m = static_cast<int16_t>(sip->ypos << 1) / 2 / 1000.0;
    const int th = sip->thpos & 0xFFF;
    state_.theta_rad = (th >= 2048 ? th - 4096 : th) * kThetaUnit;
    have_raw_ = true;
  }
  raw_x_ = sip->xpos;
  raw_y_ = sip->ypos;
  raw_th_ = sip->thpos & 0xFFF;
  state_.stamp_s = t;
  state_.v_left_mps = sip->lvel / 1000.0;
  state_.v_right_mps = sip->rvel / 1000.0;
  state_.v_mps = (state_.v_left_mps + state_.v_right_mps) / 2;
  state_.battery_v = sip->battery / 10.0;
  state_.motors_enabled = sip->flags & 0x01;
  state_.estop_pressed = sip->flags & 0x20;
  state_.moving = sip->moving;
  state_.stall_left = sip->stall_bumpers & 0x0001;
  state_.stall_right = sip->stall_bumpers & 0x0100;
  state_.rear_bumpers = static_cast<uint8_t>((sip->stall_bumpers >> 1) & 0x7F);
  state_.front_bumpers = static_cast<uint8_t>((sip->stall_bumpers >> 9) & 0x7F);
  state_.has_gripper = sip->has_gripper;
  state_.gripstate = sip->gripstate;
  state_.inner_beam_broken = sip->digin & kDiginInnerBeam;
  state_.outer_beam_broken = sip->digin & kDiginOuterBeam;
  ++state_.sip_count;
  last_sip_time_ = t;
  sip_times_.push_back(t);
  while (!sip_times_.empty() && sip_times_.front() < t - 1.0) sip_times_.erase(sip_times_.begin());
  if (link_state_ == LinkState::kLost) link_state_ = LinkState::kConnected;
}

void RobotClient::spinOnce(int read_timeout_ms) {
  uint8_t buf[1024];
  int timeout = read_timeout_ms;
  while (true) {
    const int n = link_.read(buf, sizeof buf, timeout);
    timeout = 0;
    if (n <= 0) break;
    const double t = now();
    for (const Packet& p : decoder_.feed(buf, static_cast<size_t>(n))) handlePacket(p, t);
    std::lock_guard<std::mutex> lk(mu_);
    counters_.packets = decoder_.packets;
    counters_.bad_checksum = decoder_.bad_checksum;
    counters_.bad_length = decoder_.bad_length;
    counters_.garbage_bytes = decoder_.garbage_bytes;
  }
  const double t = now();
  LinkState ls;
  {
    std::lock_guard<std::mutex> lk(mu_);
    if (link_state_ == LinkState::kConnected &&
        (!link_.isOpen() || (last_sip_time_ >= 0 && t - last_sip_time_ > params_.link_lost_ms / 1000.0)))
      link_state_ = LinkState::kLost;
    ls = link_state_;
  }
  if (ls == LinkState::kLost) {
    std::lock_guard<std::mutex> lw(write_mu_);
    motion_packets_.clear();  // never resume motion on its own when the link comes back
    return;
  }
  if (ls != LinkState::kConnected) return;
  // Watchdog feed: the motion state while moving, PULSE while idle.
  std::vector<uint8_t> again;
  double since;
  {
    std::lock_guard<std::mutex> lw(write_mu_);
    again = motion_packets_;
    since = t - last_send_time_;
  }
  if (!again.empty() && since * 1000 >= params_.motion_resend_ms) send(again);
  else if (again.empty() && since * 1000 >= params_.pulse_ms) send(command(kPulse));
}

Status RobotClient::sendMotion(const std::vector<uint8_t>& packets, bool moving) {
  if (linkState() != LinkState::kConnected)
    return {StatusCode::kIoError, "robot link is not connected", link_.describe()};
  {
    std::lock_guard<std::mutex> lw(write_mu_);
    if (estop_latched_)
      return {StatusCode::kInvalidArgument, "e-stop latched: re-enable the motors first", link_.describe()};
    motion_packets_ = moving ? packets : std::vector<uint8_t>{};
  }
  return send(packets);
}

Status RobotClient::enableMotors(bool on) {
  if (linkState() != LinkState::kConnected)
    return {StatusCode::kIoError, "robot link is not connected", link_.describe()};
  if (on) {
    std::lock_guard<std::mutex> lw(write_mu_);
    estop_latched_ = false;
  }
  return send(command(kEnable, on ? 1 : 0));
}

Status RobotClient::setVelocity(double v, double w) {
  const int mm = roundClamp(v * 1000, -32767, 32767);
  const int deg = roundClamp(w * 180 / M_PI, -32767, 32767);
  std::vector<uint8_t> p = command(kVel, mm);
  const std::vector<uint8_t> r = command(kRVel, deg);
  p.insert(p.end(), r.begin(), r.end());
  return sendMotion(p, mm != 0 || deg != 0);
}

Status RobotClient::setWheelVelocities(double l, double r) {
  const int li = roundClamp(l * 1000 / 20, -127, 127), ri = roundClamp(r * 1000 / 20, -127, 127);
  // High byte left, low byte right, each a signed char; clients send the packed int16 with the
  // ARCOS sign convention (0x1B + magnitude for negative).
  const int16_t packed = static_cast<int16_t>((static_cast<uint8_t>(li) << 8) | static_cast<uint8_t>(ri));
  return sendMotion(command(kVel2, packed), li != 0 || ri != 0);
}

Status RobotClient::setHeading(double th) {
  const int deg = roundClamp(std::remainder(th, 2 * M_PI) * 180 / M_PI, -180, 180);
  return sendMotion(command(kHead, (deg + 360) % 360), false);
}
Status RobotClient::turnBy(double d) {
  return sendMotion(command(kDHead, roundClamp(d * 180 / M_PI, -32767, 32767)), false);
}
Status RobotClient::move(double m) {
  return sendMotion(command(kMove, roundClamp(m * 1000, -32767, 32767)), false);
}
Status RobotClient::setMaxVelocity(double v) {
  return send(command(kSetV, roundClamp(v * 1000, 0, 32767)));
}
Status RobotClient::setMaxRotVelocity(double w) {
  return send(command(kSetRV, roundClamp(w * 180 / M_PI, 0, 32767)));
}
Status RobotClient::stop() {
  {
    std::lock_guard<std::mutex> lw(write_mu_);
    motion_packets_.clear();
  }
  if (!link_.isOpen()) return {StatusCode::kIoError, "link closed", link_.describe()};
  return send(command(kStop));
}
Status RobotClient::estop() {
  {
    std::lock_guard<std::mutex> lw(write_mu_);
    motion_packets_.clear();
    estop_latched_ = true;
  }
  // Sent in every state in which bytes can still go out, connected or not.
  if (!link_.isOpen()) return {StatusCode::kIoError, "link closed", link_.describe()};
  return send(command(kEStop));
}
GripperStatus gripperStatus(const RobotState& s) {
  GripperStatus g;
  g.present = s.has_gripper;
  g.open = s.gripstate & kGripOpenBit;
  g.closed = s.gripstate & kGripClosedBit;
  g.moving = s.gripstate & kGripMovingBit;
  g.lift_up = s.gripstate & kLiftUpBit;
  g.lift_down = s.gripstate & kLiftDownBit;
  g.lift_moving = s.gripstate & kLiftMovingBit;
  g.inner_beam = s.inner_beam_broken;
  g.outer_beam = s.outer_beam_broken;
  return g;
}

Status RobotClient::simSetPose(double x, double y, double th) {
  std::vector<uint8_t> d;
  auto i32 = [&](int32_t v) {
    for (int k = 0; k < 4; ++k) d.push_back(static_cast<uint8_t>((static_cast<uint32_t>(v) >> (8 * k)) & 0xFF));
  };
  i32(static_cast<int32_t>(std::lround(x * 1000)));
  i32(static_cast<int32_t>(std::lround(y * 1000)));
  putI16(d, static_cast<int>(std::lround(std::remainder(th, 2 * M_PI) * 180 / M_PI)));
  return send(encodePacket(kSimSetPose, d));
}

Status RobotClient::resetOdometry() {
  {
    std::lock_guard<std::mutex> lk(mu_);
    have_raw_ = false;
  }
  return send(command(kSetO));
}
Status RobotClient::gripper(GripperCmd cmd) {
  if (linkState() != LinkState::kConnected)
    return {StatusCode::kIoError, "robot link is not connected", link_.describe()};
  return send(command(kGripper, cmd));
}
Status RobotClient::gripperValue(GripperCmd cmd, int value) {
  Status st = gripper(cmd);
  if (!st) return st;
  return send(command(kGripperVal, value));
}
Status RobotClient::requestGripperPackets(bool on) {
  return send(command(kGripperPacRequest, on ? 2 : 0));
}

LinkState RobotClient::linkState() const {
  std::lock_guard<std::mutex> lk(mu_);
  return link_state_;
}

RobotState RobotClient::state() const {
  std::lock_guard<std::mutex> lk(mu_);
  return state_;
}

LinkStats RobotClient::stats() const {
  std::lock_guard<std::mutex> lk(mu_);
  LinkStats s = counters_;
  s.sip_rate_hz = static_cast<double>(sip_times_.size());
  s.last_sip_age_s = last_sip_time_ < 0 ? -1 : clock_() - last_sip_time_;
  return s;
}

}  // namespace waymark::dev::arcos
