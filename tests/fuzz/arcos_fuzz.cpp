// libFuzzer: the ARCOS packet decoder fed in chunks, with and without its clock, and every typed
// decoder on what it frames (SIP, config, identity, gripper, SIM_SET_POSE, integer arguments).
#include <algorithm>
#include <cstdint>

#include "arcos/messages.h"
#include "arcos/packet.h"

using namespace waymark::dev::arcos;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  PacketDecoder timed, untimed;
  timed.setTiming(size && data[0] & 1 ? 10.0 / 9600 : 0);
  double t = 0;
  for (size_t i = 0; i < size;) {
    const size_t n = std::min<size_t>(1 + data[i] % 23, size - i);
    t += (data[i] % 7) * 0.011;  // gaps of 0–66 ms between chunks
    std::vector<Packet> all = timed.feed(data + i, n, t);
    const std::vector<Packet> more = untimed.feed(data + i, n);
    all.insert(all.end(), more.begin(), more.end());
    for (const Packet& p : all) {
      (void)decodeSip(p);
      (void)decodeConfigPacket(p);
      (void)decodeGripperPacket(p);
      (void)intArgument(p.data);
      std::string a, b, c;
      (void)decodeIdentity(p, a, b, c);
      int32_t x, y, h;
      (void)decodeSimSetPose(p, x, y, h);
      // Whatever is framed must frame again the same way.
      if (p.data.size() + 1 <= kMaxSendBody) {
        const auto again = encodePacket(p.id, p.data);
        PacketDecoder d;
        const auto back = d.feed(again.data(), again.size());
        if (back.size() != 1 || back[0].id != p.id || back[0].data != p.data) __builtin_trap();
      }
    }
    i += n;
  }
  (void)timed.expire(t + 1.0);
  return 0;
}
