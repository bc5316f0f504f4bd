// A robot played from a script, for client tests that need exact SIP contents: it answers the
// ARCOS handshake by hand with the given identity, then sends the given packets, one every
// `period_ms`. Runs on its own thread; join() waits for the script to end.
#pragma once

#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "arcos/messages.h"
#include "arcos/packet.h"
#include "transport/byte_stream.h"

namespace waymark::testkit {

/// Spins a robot client (its spinOnce, `step_ms` at a time) for `seconds` of wall time.
template <class Client>
void spinFor(Client& c, double seconds, int step_ms = 10) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) c.spinOnce(step_ms);
}

class ScriptedRobot {
 public:
  ScriptedRobot(dev::ByteStream& end, std::string subtype, std::vector<std::vector<uint8_t>> script,
                int period_ms = 20)
      : thread_([&end, subtype = std::move(subtype), script = std::move(script), period_ms] {
          dev::arcos::PacketDecoder d;
          uint8_t buf[256];
          bool opened = false, synced = false;
          while (!opened) {
            const int n = end.read(buf, sizeof buf, 100);
            if (n < 0) return;
            for (const dev::arcos::Packet& p : d.feed(buf, static_cast<size_t>(n))) {
              if (synced && p.id == dev::arcos::kOpen)
                opened = true;
              else if (p.id == 0 || p.id == 1)
                static_cast<void>(end.write(dev::arcos::encodePacket(p.id)));
              else if (p.id == 2) {
                static_cast<void>(
                    end.write(dev::arcos::encodeIdentity("scripted", "Pioneer", subtype)));
                synced = true;
              }
            }
          }
          // (A peer's writes: a client that went away is the test's to notice.)
          for (const auto& packet : script) {
            static_cast<void>(end.write(packet));  // a client gone: the test says so
            std::this_thread::sleep_for(std::chrono::milliseconds(period_ms));
          }
        }) {}
  ~ScriptedRobot() { join(); }
  void join() {
    if (thread_.joinable()) thread_.join();
  }

 private:
  std::thread thread_;
};

}  // namespace waymark::testkit
