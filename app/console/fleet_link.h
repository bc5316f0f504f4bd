// The console's fleet view (waymark --fleet mqtt://…): every VDA 5050 vehicle on the broker, from
// its state, visualization, connection and factsheet topics (core's fleet::FleetModel), and the
// commands a minimal master control sends them: pause, resume, cancel the order, pause them all,
// and an order through points the operator clicked. Its MQTT client runs on its own thread
// (devices' MqttClient); every method is safe from the GUI thread.
#pragma once

#include <functional>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "common/status.h"
#include "console/robot_link.h"
#include "fleet/vda_fleet.h"
#include "transport/mqtt_client.h"

namespace waymark::console {

class FleetLink {
 public:
  struct Options {
    std::string url, ca_file;
    std::string interface_name = "uagv";
  };
  explicit FleetLink(std::function<void(LogLine::Level, const std::string&)> log)
      : log_(std::move(log)) {}
  ~FleetLink() { stop(); }
  Status start(const Options& o);
  void stop() { mqtt_.stop(); }
  bool connected() const { return mqtt_.connected(); }
  const std::string& url() const { return opt_.url; }

  /// Every vehicle heard of, by key (manufacturer/serial), in the order they came.
  std::vector<fleet::FleetVehicle> vehicles() const;
  /// One instant action to one vehicle (startPause, stopPause, cancelOrder, stateRequest…);
  /// false (logged) when it cannot be sent.
  bool instant(const std::string& key, const std::string& action_type);
  /// startPause to every vehicle heard of; how many it went to.
  int pauseAll();
  /// A new order from where the vehicle stands through `points` (map frame, m).
  bool sendOrder(const std::string& key, const std::vector<std::pair<double, double>>& points);
  uint64_t messages() const;
  /// What came since the last call: messages, and each state's time on the way (its timestamp
  /// to its arrival, ms; the vehicles' clocks are taken as this machine's).
  struct Stats {
    uint64_t messages = 0;
    std::vector<double> state_latency_ms;
  };
  Stats takeStats();

 private:
  bool sendTo(const fleet::FleetVehicle& v, const std::string& topic, const std::string& payload,
              const std::string& what);
  std::function<void(LogLine::Level, const std::string&)> log_;
  Options opt_;
  dev::MqttClient mqtt_;
  mutable std::mutex mu_;
  fleet::FleetModel model_;
  uint64_t messages_ = 0;
  Stats stats_;
};

}  // namespace waymark::console
