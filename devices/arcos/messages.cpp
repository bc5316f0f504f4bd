#include "arcos/messages.h"

namespace waymark::dev::arcos {
namespace {

void putString(std::vector<uint8_t>& b, const std::string& s) {
  b.insert(b.end(), s.begin(), s.end());
  b.push_back(0);
}

bool getString(const std::vector<uint8_t>& d, size_t& pos, std::string& out) {
  out.clear();
  while (pos < d.size() && d[pos] != 0) out += static_cast<char>(d[pos++]);
  if (pos >= d.size()) return false;
  ++pos;  // the NUL
  return true;
}

}  // namespace

std::vector<uint8_t> encodeSip(const Sip& s) {
  std::vector<uint8_t> d;
  putU16(d, s.xpos & 0x7FFF);
  putU16(d, s.ypos & 0x7FFF);
  putI16(d, s.thpos);
  putI16(d, s.lvel);
  putI16(d, s.rvel);
  d.push_back(s.battery);
  putU16(d, s.stall_bumpers);
  putI16(d, s.control);
  putU16(d, s.flags);
  d.push_back(s.compass);
  d.push_back(static_cast<uint8_t>(s.sonars.size()));
  for (const auto& [idx, range] : s.sonars) {
    d.push_back(idx);
    putU16(d, range);
  }
  if (s.has_gripper || s.has_extended) {
    d.push_back(s.gripstate);
    d.push_back(s.anport);
    d.push_back(s.analog);
    d.push_back(s.digin);
    d.push_back(s.digout);
  }
  if (s.has_extended) {
    putU16(d, s.battery_x10);
    d.push_back(s.charge_state);
    putI16(d, s.rotvel);
    putU16(d, s.fault_flags);
  }
  return encodePacket(s.moving ? kSipMoving : kSipStopped, d);
}

std::optional<Sip> decodeSip(const Packet& p) {
  if (p.id != kSipStopped && p.id != kSipMoving) return std::nullopt;
  Reader r(p.data);
  Sip s;
  s.moving = p.id == kSipMoving;
  s.xpos = r.u16() & 0x7FFF;
  s.ypos = r.u16() & 0x7FFF;
  s.thpos = r.i16();
  s.lvel = r.i16();
  s.rvel = r.i16();
  s.battery = r.u8();
  s.stall_bumpers = r.u16();
  s.control = r.i16();
  s.flags = r.u16();
  s.compass = r.u8();
  const int nsonar = r.u8();
  if (!r.ok()) return std::nullopt;
  for (int i = 0; i < nsonar && r.remaining() >= 3; ++i) {
    const uint8_t idx = r.u8();
    s.sonars.push_back({idx, r.u16()});
  }
  if (r.remaining() >= 5) {
    s.has_gripper = true;
    s.gripstate = r.u8();
    s.anport = r.u8();
    s.analog = r.u8();
    s.digin = r.u8();
    s.digout = r.u8();
  }
  if (r.remaining() >= 7) {
    s.has_extended = true;
    s.battery_x10 = r.u16();
    s.charge_state = r.u8();
    s.rotvel = r.i16();
    s.fault_flags = r.u16();
  }
  return s;
}

std::vector<uint8_t> encodeGripperPacket(const GripperPacket& g) {
  return encodePacket(kGripperPacket, {g.type, g.switches, g.grasp_time});
}

std::optional<GripperPacket> decodeGripperPacket(const Packet& p) {
  if (p.id != kGripperPacket || p.data.size() < 3) return std::nullopt;
  return GripperPacket{p.data[0], p.data[1], p.data[2]};
}

std::vector<uint8_t> encodeIdentity(const std::string& name, const std::string& cls,
                                    const std::string& subtype) {
  std::vector<uint8_t> d;
  putString(d, name);
  putString(d, cls);
  putString(d, subtype);
  return encodePacket(2, d);
}

bool decodeIdentity(const Packet& p, std::string& name, std::string& cls, std::string& subtype) {
  if (p.id != 2) return false;
  size_t pos = 0;
  return getString(p.data, pos, name) && getString(p.data, pos, cls) &&
         getString(p.data, pos, subtype);
}

namespace {

// The config packet's fields after the three strings, in wire order: one list serves both
// directions so encoder and decoder cannot drift apart.
template <class Visit>
void configFields(ConfigPacket& c, Visit&& f) {
  f.u8(c.four_mots);
  f.u16(c.rotvel_top);
  f.u16(c.transvel_top);
  f.u16(c.rotacc_top);
  f.u16(c.transacc_top);
  f.u16(c.pwm_max);
  f.str(c.name);
  f.u8(c.sip_cycle_ms);
  f.u8(c.host_baud);
  f.u8(c.aux_baud);
  f.u16(c.has_gripper);
  f.u16(c.front_sonar);
  f.u8(c.rear_sonar);
  f.u16(c.low_battery);
  f.u16(c.rev_count);
  f.u16(c.watchdog_ms);
  f.u8(c.normal_mpacs);
  f.u16(c.stall_val);
  f.u16(c.stall_count);
  f.u16(c.joy_vel);
  f.u16(c.joy_rvel);
  f.u16(c.rotvel_max);
  f.u16(c.transvel_max);
  f.u16(c.rot_accel);
  f.u16(c.rot_decel);
  f.u16(c.rot_kp);
  f.u16(c.rot_kv);
  f.u16(c.rot_ki);
  f.u16(c.trans_accel);
  f.u16(c.trans_decel);
  f.u16(c.trans_kp);
  f.u16(c.trans_kv);
  f.u16(c.trans_ki);
  f.u8(c.front_bumps);
  f.u8(c.rear_bumps);
  f.u8(c.has_charger);
  f.u8(c.sonar_cycle_ms);
}

struct ConfigWriter {
  std::vector<uint8_t>& d;
  void u8(uint8_t v) { d.push_back(v); }
  void u16(uint16_t v) { putU16(d, v); }
  void str(const std::string& s) { putString(d, s); }
};

struct ConfigReader {
  const std::vector<uint8_t>& d;
  size_t pos;
  int& fields;
  bool ok = true;
  void u8(uint8_t& v) {
    if (!ok || pos + 1 > d.size()) {
      ok = false;
      return;
    }
    v = d[pos++];
    ++fields;
  }
  void u16(uint16_t& v) {
    if (!ok || pos + 2 > d.size()) {
      ok = false;
      return;
    }
    v = static_cast<uint16_t>(d[pos] | (d[pos + 1] << 8));
    pos += 2;
    ++fields;
  }
  void str(std::string& s) {
    if (ok && getString(d, pos, s))
      ++fields;
    else
      ok = false;
  }
};

}  // namespace

std::vector<uint8_t> encodeConfigPacket(const ConfigPacket& c) {
  std::vector<uint8_t> d;
  putString(d, c.type);
  putString(d, c.subtype);
  putString(d, c.serial);
  ConfigPacket copy = c;
  configFields(copy, ConfigWriter{d});
  return encodePacket(kConfigPacket, d);
}

std::optional<ConfigPacket> decodeConfigPacket(const Packet& p) {
  if (p.id != kConfigPacket) return std::nullopt;
  ConfigPacket c;
  size_t pos = 0;
  if (!getString(p.data, pos, c.type) || !getString(p.data, pos, c.subtype) ||
      !getString(p.data, pos, c.serial))
    return std::nullopt;
  configFields(c, ConfigReader{p.data, pos, c.fields});
  return c;
}

std::vector<uint8_t> encodeSimSetPose(int32_t x_mm, int32_t y_mm, int32_t heading_deg) {
  std::vector<uint8_t> d = {0};  // argument type: ignored by simulators, present on the wire
  for (int32_t v : {x_mm, y_mm, heading_deg})
    for (int k = 0; k < 4; ++k)
      d.push_back(static_cast<uint8_t>((static_cast<uint32_t>(v) >> (8 * k)) & 0xFF));
  return encodePacket(kSimSetPose, d);
}

bool decodeSimSetPose(const Packet& p, int32_t& x_mm, int32_t& y_mm, int32_t& heading_deg) {
  if (p.id != kSimSetPose || p.data.size() < 13) return false;
  auto i32 = [&](size_t o) {
    return static_cast<int32_t>(static_cast<uint32_t>(p.data[o]) |
                                (static_cast<uint32_t>(p.data[o + 1]) << 8) |
                                (static_cast<uint32_t>(p.data[o + 2]) << 16) |
                                (static_cast<uint32_t>(p.data[o + 3]) << 24));
  };
  x_mm = i32(1);
  y_mm = i32(5);
  heading_deg = i32(9);
  return true;
}

constexpr int kHostBaudRates[] = {9600, 19200, 38400, 57600, 115200};  // HOSTBAUD's indices

int hostBaudIndex(int baud) {
  for (int i = 0; i < 5; ++i)
    if (kHostBaudRates[i] == baud) return i;
  return -1;
}

int hostBaudRate(int index) {
  return index >= 0 && index < 5 ? kHostBaudRates[index] : 0;
}

namespace {
const std::pair<GripperCmd, const char*> kGripperNames[] = {
    {kGripOpen, "open"},   {kGripClose, "close"},    {kGripStop, "stop"},
    {kLiftUp, "lift_up"},  {kLiftDown, "lift_down"}, {kLiftStop, "lift_stop"},
    {kGripStore, "store"}, {kGripDeploy, "deploy"}};
}  // namespace

const char* gripperCommandName(GripperCmd c) {
  for (const auto& [cmd, name] : kGripperNames)
    if (cmd == c) return name;
  return "";
}

bool gripperCommandFromName(const std::string& name, GripperCmd& c) {
  for (const auto& [cmd, n] : kGripperNames)
    if (name == n) {
      c = cmd;
      return true;
    }
  return false;
}

}  // namespace waymark::dev::arcos
