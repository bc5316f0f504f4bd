// The lab's side of VDA 5050: what a console knows of every vehicle on a broker (from their
// state, visualization, connection and factsheet topics), and the messages a minimal master
// control sends them (instant actions, orders through clicked points). Plain values and JSON text;
// the MQTT client is the console's (console/fleet_link.h).
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace waymark::fleet {

struct FleetNode {
  std::string id;
  uint32_t seq = 0;
  bool released = false, has_position = false;
  double x = 0, y = 0;
};

struct FleetVehicle {
  std::string interface_name, manufacturer, serial;  // its topic levels
  std::string key() const { return manufacturer + "/" + serial; }
  std::string connection;  // ONLINE, OFFLINE, CONNECTIONBROKEN; "" before one came
  bool has_state = false, has_position = false;
  double x = 0, y = 0, theta = 0, vx = 0, omega = 0;
  bool position_initialized = false;
  std::string map_id;
  std::string order_id, last_node_id;
  uint32_t order_update_id = 0, last_node_seq = 0;
  bool driving = false, paused = false;
  std::string estop = "NONE", operating_mode;
  double battery = -1;              // %, -1 unknown
  std::vector<FleetNode> nodes;     // the order's nodes still to traverse (positions as sent)
  std::vector<std::string> errors;  // "errorType (LEVEL): description"
  std::vector<std::pair<std::string, std::string>> actions;  // (actionType actionId, status)
  std::string series;                                        // from the factsheet
  double heard_s = -1;                                       // steady time of its last message
  double state_latency_ms = 0;  // its last state: now − its timestamp
  int colour = 1;               // map::robotColour's index, by arrival
  uint64_t messages = 0;
};

/// "" when `text` is a VDA 5050 timestamp (YYYY-MM-DDTHH:mm:ss[.f…]Z), with its Unix ms.
bool parseVdaTimestamp(const std::string& text, int64_t& unix_ms);

class FleetModel {
 public:
  /// A message off the broker; false when the topic is not a vehicle's
  /// ({interface}/v2/{manufacturer}/{serial}/{state|visualization|connection|factsheet}) or the
  /// payload not a JSON object (the vehicle is then not changed).
  bool take(const std::string& topic, const std::string& payload, double now_s,
            int64_t now_unix_ms);
  const std::map<std::string, FleetVehicle>& vehicles() const { return vehicles_; }
  uint64_t refused() const { return refused_; }

  // --- What the master sends (each with its topic, below the vehicle's levels) ---
  /// An instantActions message of one action (startPause, stopPause, cancelOrder, …).
  std::string instantAction(const FleetVehicle& v, const std::string& action_type, int64_t unix_ms);
  /// A new order from where the vehicle stands through `points` (map frame, m), every node and
  /// edge released. Its orderId is new ("console-<serial>-<n>").
  std::string order(const FleetVehicle& v, const std::vector<std::pair<double, double>>& points,
                    int64_t unix_ms);

 private:
  std::string header(const FleetVehicle& v, const std::string& topic, int64_t unix_ms);
  std::map<std::string, FleetVehicle> vehicles_;
  std::map<std::string, uint32_t> header_ids_;  // per vehicle and topic
  uint64_t refused_ = 0;
  uint32_t orders_ = 0;
};

}  // namespace waymark::fleet
