// An MQTT 3.1.1 client (libmosquitto) for the fleet: the agent's VDA 5050 vehicle and the
// console's fleet view. It connects asynchronously and again after every loss (1–5 s apart), on
// libmosquitto's own thread; subscribes again at each connect; hands every message to a callback
// on that thread; and publishes from any thread. mqtts:// is TLS, with a CA file or the system's
// authorities.
#pragma once

#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "common/status.h"

struct mosquitto;
struct mosquitto_message;

namespace waymark::dev {

/// Splits mqtt://HOST[:PORT] and mqtts://HOST[:PORT] (1883 and 8883 by default); "" when it is
/// one, else why not.
std::string parseMqttUrl(const std::string& url, std::string& host, uint16_t& port, bool& tls);

class MqttClient {
 public:
  struct Options {
    std::string url, client_id, ca_file;
    int keepalive_s = 15;
    std::vector<std::string> subscriptions;  // topic filters, QoS 0
    /// The last will (empty topic: none), QoS 1, retained.
    std::string will_topic, will_payload;
  };
  struct Hooks {
    std::function<void(const std::string& topic, const std::string& payload, bool retained)>
        message;
    std::function<void()> connected;  // after the subscriptions went out
    /// The connection ended: `expected` when stop() ended it.
    std::function<void(bool expected)> disconnected;
    std::function<void(const std::string&)> warn;
    /// A message past kMaxPayload, dropped unread.
    std::function<void(const std::string& topic, size_t bytes)> too_large;
  };
  /// Messages past this are dropped unread (counted): a hostile or broken publisher.
  static constexpr size_t kMaxPayload = 1u << 20;

  MqttClient() = default;
  ~MqttClient();
  MqttClient(const MqttClient&) = delete;
  MqttClient& operator=(const MqttClient&) = delete;
  /// Starts connecting; an error only for what cannot work at all (the URL, TLS files).
  Status start(Options o, Hooks h);
  /// Publishes (false when not connected or refused); any thread.
  bool publish(const std::string& topic, const std::string& payload, int qos, bool retain);
  /// Waits (at most `timeout_s`) until what was published is on the wire.
  void flush(double timeout_s);
  /// A clean DISCONNECT (no last will), and the thread ends.
  void stop();
  bool connected() const { return connected_; }
  uint64_t tooLarge() const { return too_large_; }

 private:
  static void onConnect(mosquitto* m, void* self, int rc);
  static void onDisconnect(mosquitto* m, void* self, int rc);
  static void onMessage(mosquitto* m, void* self, const mosquitto_message* msg);
  Options opt_;
  Hooks hooks_;
  mosquitto* mq_ = nullptr;
  std::atomic<bool> connected_{false}, stopping_{false};
  std::atomic<uint64_t> too_large_{0};
};

}  // namespace waymark::dev
