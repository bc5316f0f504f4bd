// The Foxglove WebSocket protocol's wire constants (foxglove.websocket.v1), shared by Waymark's
// client (console/foxglove_client.h) and server (agent/foxglove_server.h): the subprotocol, the
// binary messages' opcodes, and their little-endian integers.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace waymark::foxglove {

constexpr const char* kSubprotocol = "foxglove.websocket.v1";
// Server → client.
constexpr uint8_t kMessageData = 0x01, kTime = 0x02, kServiceCallResponse = 0x03;
// Client → server.
constexpr uint8_t kClientMessageData = 0x01, kServiceCallRequest = 0x02;

inline uint32_t u32At(const uint8_t* p) {
  return static_cast<uint32_t>(p[0]) | static_cast<uint32_t>(p[1]) << 8 |
         static_cast<uint32_t>(p[2]) << 16 | static_cast<uint32_t>(p[3]) << 24;
}
inline void putU32(std::vector<uint8_t>& v, uint32_t x) {
  for (int i = 0; i < 4; ++i) v.push_back(static_cast<uint8_t>(x >> (8 * i)));
}

}  // namespace waymark::foxglove
