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

std::vector<uint8_t> encodeConfigPacket(const std::string& type, const std::string& subtype,
                                        const std::string& serial, uint16_t watchdog_ms,
                                        uint16_t max_vel, uint16_t max_rvel) {
  // Field order of the ARCOS config packet as ARIA's reader expects it, up to the watchdog.
  std::vector<uint8_t> d;
  putString(d, type);
  putString(d, subtype);
  putString(d, serial);
  d.push_back(0);           // 4MOTS
  putU16(d, max_rvel);      // RotVelTop
  putU16(d, max_vel);       // TransVelTop
  putU16(d, 300);           // RotAccTop
  putU16(d, 2000);          // TransAccTop
  putU16(d, 1000);          // PwmMax
  putString(d, "Waymark");  // name
  d.push_back(100);         // SipCycle, ms
  d.push_back(0);           // HostBaud index (9600)
  d.push_back(0);           // AuxBaud
  putU16(d, 1);             // HasGripper
  putU16(d, 0);             // FrontSonar
  d.push_back(0);           // RearSonar
  putU16(d, 110);           // LowBattery, 0.1 V
  putU16(d, 16570);         // RevCount
  putU16(d, watchdog_ms);   // Watchdog
  d.push_back(0);           // NormalMPacs
  putU16(d, 110);           // StallVal
  putU16(d, 100);           // StallCount
  putU16(d, 300);           // JoyVel
  putU16(d, 50);            // JoyRVel
  putU16(d, max_rvel);      // RotVelMax
  putU16(d, max_vel);       // TransVelMax
  return encodePacket(kConfigPacket, d);
}

}  // namespace waymark::dev::arcos
