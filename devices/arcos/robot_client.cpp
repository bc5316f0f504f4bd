#include "arcos/robot_client.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>

#include "common/stats.h"

namespace waymark::dev::arcos {
namespace {

// Signed difference of two wrapped counters of `bits` bits; a change beyond `jump` counts as a
// wrap. Positions (15 bits) wrap at a jump above 0x1000 as standard clients read them
// (docs/robot-models.md); the 12-bit heading at half a turn.
int wrapDelta(int now, int before, int bits, int jump) {
  const int mod = 1 << bits;
  int d = (now - before) % mod;
  if (d > jump) d -= mod;
  if (d < -jump) d += mod;
  return d;
}
constexpr int kPositionWrapJump = 0x1000, kHeadingWrapJump = 2048;

int roundClamp(double v, int lo, int hi) {
  return static_cast<int>(std::clamp(std::lround(v), static_cast<long>(lo), static_cast<long>(hi)));
}

}  // namespace

const char* linkStateName(LinkState s) {
  switch (s) {
    case LinkState::kDisconnected:
      return "disconnected";
    case LinkState::kSyncing:
      return "syncing";
    case LinkState::kConnected:
      return "connected";
    case LinkState::kLost:
      return "link lost";
  }
  return "?";
}

RobotClient::RobotClient(ByteStream& link, RobotClientParams params, Clock clock)
    : link_(link), params_(std::move(params)), clock_(clock ? std::move(clock) : steadySeconds) {}

Status RobotClient::send(const std::vector<uint8_t>& packet) {
  std::lock_guard<std::mutex> lk(write_mu_);
  return sendLocked(packet);
}

Status RobotClient::sendLocked(const std::vector<uint8_t>& packet) {
  const Status st = link_.write(packet);
  if (st)
    last_send_time_ = now();
  else
    ++failed_writes_;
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
    auto packets = decoder_.feed(buf, static_cast<size_t>(n), now());
    pending_.insert(pending_.end(), packets.begin(), packets.end());
  }
}

bool RobotClient::waitForSip(int timeout_ms) {
  const double deadline = now() + timeout_ms / 1000.0;
  Packet p;
  while (now() < deadline) {
    if (!waitForPacket(static_cast<int>(std::max(1.0, (deadline - now()) * 1000)), p)) continue;
    handlePacket(p, now());
    if (p.id == kSipStopped || p.id == kSipMoving) return true;
  }
  return false;
}

void RobotClient::chooseModel(const std::string& subtype) {
  std::lock_guard<std::mutex> lk(mu_);
  model_warning_.clear();
  if (params_.model) {
    model_ = *params_.model;
    if (model_.subtype != subtype)
      model_warning_ = "robot reports subtype '" + subtype + "'; converting as '" + model_.subtype +
                       "' as asked";
    return;
  }
  if (findRobotModel(subtype, model_)) return;
  model_ = RobotModel{};
  model_.subtype = subtype;
  model_warning_ = "unknown robot subtype '" + subtype +
                   "': assuming 1 mm per unit (give --robot-model or --robot-params)";
}

void RobotClient::switchBaud(int handshake_baud) {
  const int target = model().switch_to_baud;
  if (!params_.switch_baud || link_.secondsPerByte() <= 0 || handshake_baud <= 0 ||
      target <= handshake_baud || hostBaudIndex(target) < 0)
    return;
  auto setRate = [&](int baud) {
    // A rate the port refuses is told by the SIP that does not come, as a robot that does not
    // follow is.
    static_cast<void>(link_.setBaud(baud));
    decoder_.reset();
    decoder_.setTiming(link_.secondsPerByte());
    std::lock_guard<std::mutex> lk(mu_);
    baud_ = baud;
  };
  if (Status st = send(command(kHostBaud, hostBaudIndex(target))); !st) {
    std::lock_guard<std::mutex> lk(mu_);
    baud_note_ =
        "HOSTBAUD not sent (" + st.message() + "): staying at " + std::to_string(handshake_baud);
    return;
  }
  // Let HOSTBAUD leave at the old rate before the port changes under it.
  std::this_thread::sleep_for(
      std::chrono::milliseconds(20 + static_cast<int>(12e3 * link_.secondsPerByte())));
  setRate(target);
  // A PULSE the link refused is told by the SIP that does not come (counted in failed_writes).
  static_cast<void>(send(command(kPulse)));
  std::string note;
  if (waitForSip(params_.baud_fallback_ms)) {
    note = "switched to " + std::to_string(target) + " baud";
  } else {
    // The robot did not follow (or the cable cannot carry the rate): back to the handshake's
    // rate, where the robot falls back too once its watchdog sees nothing.
    setRate(handshake_baud);
    static_cast<void>(send(command(kPulse)));  // as above: the SIP tells
    const bool back = waitForSip(3000);
    note = "no SIP at " + std::to_string(target) + " baud: staying at " +
           std::to_string(handshake_baud) + (back ? "" : " (and no SIP there either)");
  }
  std::lock_guard<std::mutex> lk(mu_);
  baud_note_ = note;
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
    if (baud > 0 && !link_.setBaud(baud)) continue;  // a rate this port cannot take
    decoder_.setTiming(link_.secondsPerByte());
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
          if (!send(command(kClose))) break;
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
          chooseModel(sub);
          // The first SIP confirms the server is streaming. OPEN goes again until one comes,
          // as ARIA's clients send it: a noisy line may lose the first (an open server takes a
          // second OPEN as a no-op).
          const double deadline = now() + 2.0;
          double next_open = 0;
          while (now() < deadline) {
            if (now() >= next_open) {
              if (!send(command(kOpen))) break;  // the link is gone: no SIP will come
              next_open = now() + params_.open_resend_ms * 1e-3;
            }
            Packet q;
            if (!waitForPacket(50, q)) continue;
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
          {
            std::lock_guard<std::mutex> lk(mu_);
            baud_ = link_.secondsPerByte() > 0 ? baud : 0;  // a pty or socket has no rate
          }
          // The config packet is for the operator's eyes (limits, serial): one lost is not an
          // error, and a link that is gone shows in the next SIPs' silence.
          static_cast<void>(requestConfig());
          switchBaud(baud);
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
    // Best effort (counted in failed_writes when refused): a robot that misses them stops on its
    // own watchdog once nothing comes.
    static_cast<void>(send(command(kEnable, 0)));
    static_cast<void>(send(command(kClose)));
  }
  std::lock_guard<std::mutex> lk(mu_);
  link_state_ = LinkState::kDisconnected;
  std::lock_guard<std::mutex> lw(write_mu_);
  motion_packets_.clear();
}

void RobotClient::handlePacket(const Packet& p, double t) {
  if (p.id == kConfigPacket) {
    if (auto c = decodeConfigPacket(p)) {
      std::lock_guard<std::mutex> lk(mu_);
      config_ = *c;
    }
    return;
  }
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
  // Robot units to SI with the model's factors (docs/robot-models.md): changes are taken on the
  // raw wrapped counters (15-bit positions, 12-bit heading) first, then converted.
  const double m_per_unit = model_.dist_conv / 1000;
  if (have_raw_) {
    state_.x_m += wrapDelta(sip->xpos, raw_x_, 15, kPositionWrapJump) * m_per_unit;
    state_.y_m += wrapDelta(sip->ypos, raw_y_, 15, kPositionWrapJump) * m_per_unit;
    state_.theta_rad +=
        wrapDelta(sip->thpos & 0xFFF, raw_th_, 12, kHeadingWrapJump) * model_.angle_conv;
  } else {
    state_.x_m = static_cast<int16_t>(sip->xpos << 1) / 2 * m_per_unit;  // sign-extend 15 bits
    state_.y_m = static_cast<int16_t>(sip->ypos << 1) / 2 * m_per_unit;
    const int th = sip->thpos & 0xFFF;
    state_.theta_rad = (th >= 2048 ? th - 4096 : th) * model_.angle_conv;
    have_raw_ = true;
  }
  raw_x_ = sip->xpos;
  raw_y_ = sip->ypos;
  raw_th_ = sip->thpos & 0xFFF;
  state_.stamp_s = t;
  state_.v_left_mps = sip->lvel * model_.vel_conv / 1000;
  state_.v_right_mps = sip->rvel * model_.vel_conv / 1000;
  state_.v_mps = (state_.v_left_mps + state_.v_right_mps) / 2;
  state_.w_radps = sip->has_extended
                       ? sip->rotvel * 0.1 * M_PI / 180
                       : (state_.v_right_mps - state_.v_left_mps) * 1000 / 2 * model_.diff_conv;
  state_.sonar_m.clear();
  for (const auto& [idx, range] : sip->sonars)
    state_.sonar_m.push_back({idx, range * model_.range_conv / 1000});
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
    const double t = now();
    // With nothing read, a partial packet whose time is up is still dropped (and whatever
    // packets its bytes hid are found again).
    for (const Packet& p : decoder_.feed(buf, static_cast<size_t>(std::max(0, n)), t))
      handlePacket(p, t);
    std::lock_guard<std::mutex> lk(mu_);
    counters_.packets = decoder_.packets;
    counters_.bad_checksum = decoder_.bad_checksum;
    counters_.bad_length = decoder_.bad_length;
    counters_.garbage_bytes = decoder_.garbage_bytes;
    counters_.dropped_partials = decoder_.dropped_partials;
    if (n <= 0) break;
  }
  const double t = now();
  LinkState ls;
  {
    std::lock_guard<std::mutex> lk(mu_);
    if (link_state_ == LinkState::kConnected &&
        (!link_.isOpen() ||
         (last_sip_time_ >= 0 && t - last_sip_time_ > params_.link_lost_ms / 1000.0)))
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
  // While an e-stop is latched the keep-alive is ESTOP itself: a copy lost to noise is made good
  // within pulse_ms, and a robot that missed it is stopped again.
  // Decided and written under the one lock: a motion re-sent from a copy taken before an ESTOP
  // would go out after it.
  std::lock_guard<std::mutex> lw(write_mu_);
  const double since = t - last_send_time_;
  // A keep-alive the link refused is counted (failed_writes); the link's loss is then told by the
  // SIPs that stop (link_lost_ms), and the next feed tries again.
  if (!motion_packets_.empty() && since * 1000 >= params_.motion_resend_ms)
    static_cast<void>(sendLocked(motion_packets_));
  else if (motion_packets_.empty() && since * 1000 >= params_.pulse_ms)
    static_cast<void>(sendLocked(command(estop_latched_ ? kEStop : kPulse)));
}

Status RobotClient::sendMotion(const std::vector<uint8_t>& packets, bool moving) {
  if (linkState() != LinkState::kConnected)
    return {StatusCode::kIoError, "robot link is not connected", link_.describe()};
  // The latch is checked and the motion written under the one lock: an ESTOP cannot fall between
  // them (the motion would follow it on the wire).
  std::lock_guard<std::mutex> lw(write_mu_);
  if (estop_latched_)
    return {StatusCode::kInvalidArgument, "e-stop latched: re-enable the motors first",
            link_.describe()};
  motion_packets_ = moving ? packets : std::vector<uint8_t>{};
  return sendLocked(packets);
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
  const RobotModel m = model();
  const int vmax = static_cast<int>(m.max_vel_mmps), wmax = static_cast<int>(m.max_rvel_dps);
  const int mm = roundClamp(v * 1000, -vmax, vmax);
  const int deg = roundClamp(w * 180 / M_PI, -wmax, wmax);
  std::vector<uint8_t> p = command(kVel, mm);
  const std::vector<uint8_t> r = command(kRVel, deg);
  p.insert(p.end(), r.begin(), r.end());
  return sendMotion(p, mm != 0 || deg != 0);
}

Status RobotClient::setWheelVelocities(double l, double r) {
  const double div = model().vel2_divisor;
  const int li = roundClamp(l * 1000 / div, -127, 127), ri = roundClamp(r * 1000 / div, -127, 127);
  // High byte left, low byte right, each a signed char; clients send the packed int16 with the
  // ARCOS sign convention (0x1B + magnitude for negative).
  const int16_t packed =
      static_cast<int16_t>((static_cast<uint8_t>(li) << 8) | static_cast<uint8_t>(ri));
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
  if (!model().has_move_command)
    return {StatusCode::kUnsupported, "this robot model has no MOVE command", link_.describe()};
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
  // Sent in every state in which bytes can still go out, connected or not; twice back to back,
  // so that one copy spoiled by line noise does not lose it (and the watchdog feed repeats it
  // while the latch holds).
  if (!link_.isOpen()) return {StatusCode::kIoError, "link closed", link_.describe()};
  const std::vector<uint8_t> once = command(kEStop);
  std::vector<uint8_t> twice = once;  // (inserting a vector into itself is undefined)
  twice.insert(twice.end(), once.begin(), once.end());
  return send(twice);
}
GripperCmd gripperCommandFor(servo::GripperRequest r) {
  switch (r) {
    case servo::GripperRequest::kOpen:
      return kGripOpen;
    case servo::GripperRequest::kClose:
      return kGripClose;
    case servo::GripperRequest::kLiftUp:
      return kLiftUp;
    case servo::GripperRequest::kLiftDown:
      return kLiftDown;
    case servo::GripperRequest::kNone:
      break;
  }
  return kGripStop;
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
  return send(encodeSimSetPose(
      static_cast<int32_t>(std::lround(x * 1000)), static_cast<int32_t>(std::lround(y * 1000)),
      static_cast<int32_t>(std::lround(std::remainder(th, 2 * M_PI) * 180 / M_PI))));
}

Status RobotClient::requestConfig() {
  return send(command(kConfig));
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

bool RobotClient::estopLatched() {
  std::lock_guard<std::mutex> lw(write_mu_);
  return estop_latched_;
}

RobotModel RobotClient::model() const {
  std::lock_guard<std::mutex> lk(mu_);
  return model_;
}
std::string RobotClient::modelWarning() const {
  std::lock_guard<std::mutex> lk(mu_);
  return model_warning_;
}
std::optional<ConfigPacket> RobotClient::config() const {
  std::lock_guard<std::mutex> lk(mu_);
  return config_;
}
std::string RobotClient::baudNote() const {
  std::lock_guard<std::mutex> lk(mu_);
  return baud_note_;
}

LinkStats RobotClient::stats() const {
  std::lock_guard<std::mutex> lk(mu_);
  LinkStats s = counters_;
  s.baud = baud_;
  s.failed_writes = failed_writes_;
  s.sip_rate_hz = static_cast<double>(sip_times_.size());
  s.last_sip_age_s = last_sip_time_ < 0 ? -1 : clock_() - last_sip_time_;
  return s;
}

}  // namespace waymark::dev::arcos
