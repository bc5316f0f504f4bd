// The agent's VDA 5050 side: the vehicle (core's fleet::VdaVehicle) on an MQTT broker
// (devices' MqttClient, libmosquitto). It subscribes to
// {interface}/v2/{manufacturer}/{serial}/order and …/instantActions, and publishes …/state (on
// every event and at least every 30 s), …/visualization (10 Hz), …/connection (ONLINE at connect,
// OFFLINE at a clean stop, and CONNECTIONBROKEN as the broker's last will; QoS 1, retained) and
// …/factsheet (retained, at connect and on factsheetRequest). QoS 0 for the rest, as the standard
// says (6.2).
//
// The vehicle drives with the console's own services: navigation to each node, the wall-target
// mission for pick, the gripper for drop. The broker's loss changes nothing on the robot: it goes
// on to the end of its released base and stops there; the client connects again, and the
// vehicle reports ONLINE and its state.
#pragma once

#include <atomic>
#include <deque>
#include <mutex>
#include <string>
#include <thread>
#include <utility>

#include "common/status.h"
#include "console/console_controller.h"
#include "fleet/vda5050.h"
#include "transport/mqtt_client.h"

namespace waymark::agent {

class VdaLink {
 public:
  struct Options {
    std::string url;      // mqtt://HOST[:PORT] or mqtts://HOST[:PORT]
    std::string ca_file;  // mqtts: the CA that signed the broker's certificate ("" = system's)
    fleet::VdaIdentity id;
    std::string map_id = "default";
    int keepalive_s = 15;  // the standard suggests about 15 s (6.14)
  };
  /// "" when the options hold, else why not (the URL, the topic levels).
  static std::string check(const Options& o);

  VdaLink(console::ConsoleController& c, Options o);
  ~VdaLink();
  VdaLink(const VdaLink&) = delete;
  VdaLink& operator=(const VdaLink&) = delete;
  /// Starts connecting (asynchronously: a broker that is not up yet is tried again) and the
  /// vehicle's loop.
  Status start();
  /// OFFLINE, then a clean disconnect (no last will).
  void stop();

 private:
  void loop();
  fleet::VehicleSense sense() const;
  void carryOut(const fleet::VehicleCommands& cmd, const fleet::VehicleSense& s);
  void publish(const std::string& topic, const std::string& payload, int qos, bool retain);
  void publishFactsheet();

  console::ConsoleController& c_;
  Options opt_;
  dev::MqttClient mqtt_;
  fleet::VdaVehicle vehicle_;
  std::thread thread_;
  std::atomic<bool> running_{false};
  std::atomic<bool> connected_event_{false};  // set by the MQTT thread, taken by the loop
  std::mutex mu_;                             // the inbox
  /// (topic's last level, payload); a payload refused by size: (level + kTooLarge, "").
  std::deque<std::pair<std::string, std::string>> inbox_;
};

}  // namespace waymark::agent
