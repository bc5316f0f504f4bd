#include "console/fleet_link.h"

#include <algorithm>
#include <chrono>

#include "common/stats.h"

namespace waymark::console {

Status FleetLink::start(const Options& o) {
  opt_ = o;
  dev::MqttClient::Options mo;
  mo.url = o.url;
  mo.ca_file = o.ca_file;
  mo.keepalive_s = 15;
  for (const char* t : {"state", "visualization", "connection", "factsheet"})
    mo.subscriptions.push_back(o.interface_name + "/v2/+/+/" + t);
  dev::MqttClient::Hooks h;
  h.message = [this](const std::string& topic, const std::string& payload, bool) {
    std::lock_guard<std::mutex> lock(mu_);
    ++messages_;
    ++stats_.messages;
    const size_t before = model_.vehicles().size();
    if (model_.take(topic, payload, steadySeconds(), unixMs()) && topic.size() > 6 &&
        topic.compare(topic.size() - 6, 6, "/state") == 0 &&
        stats_.state_latency_ms.size() < 100000) {
      const std::string key = topic.substr(0, topic.rfind('/'));
      const std::string mkey = key.substr(key.find("/v2/") + 4);
      if (const auto it = model_.vehicles().find(mkey); it != model_.vehicles().end())
        stats_.state_latency_ms.push_back(it->second.state_latency_ms);
    }
    if (model_.vehicles().size() > before && log_)
      log_(LogLine::kInfo, "fleet: a vehicle on the broker: " + topic.substr(0, topic.rfind('/')));
  };
  h.connected = [this] {
    if (log_) log_(LogLine::kInfo, "fleet: on the broker " + opt_.url);
  };
  h.disconnected = [this](bool expected) {
    if (!expected && log_)
      log_(LogLine::kWarning, "fleet: lost the broker " + opt_.url + "; connecting again");
  };
  h.warn = [this](const std::string& w) {
    if (log_) log_(LogLine::kWarning, "fleet: " + w);
  };
  if (Status st = mqtt_.start(mo, h); !st) return {st.code(), "fleet: " + st.message()};
  return Status::ok();
}

std::vector<fleet::FleetVehicle> FleetLink::vehicles() const {
  std::lock_guard<std::mutex> lock(mu_);
  std::vector<fleet::FleetVehicle> out;
  for (const auto& [key, v] : model_.vehicles()) out.push_back(v);
  std::sort(out.begin(), out.end(), [](const fleet::FleetVehicle& a, const fleet::FleetVehicle& b) {
    return a.colour < b.colour;
  });
  return out;
}

FleetLink::Stats FleetLink::takeStats() {
  std::lock_guard<std::mutex> lock(mu_);
  Stats s = std::move(stats_);
  stats_ = {};
  return s;
}

uint64_t FleetLink::messages() const {
  std::lock_guard<std::mutex> lock(mu_);
  return messages_;
}

bool FleetLink::sendTo(const fleet::FleetVehicle& v, const std::string& topic,
                       const std::string& payload, const std::string& what) {
  const std::string to = v.interface_name + "/v2/" + v.manufacturer + "/" + v.serial + "/" + topic;
  if (!mqtt_.publish(to, payload, 0, false)) {
    if (log_) log_(LogLine::kWarning, "fleet: " + what + " not sent: not on the broker");
    return false;
  }
  if (log_) log_(LogLine::kInfo, "fleet: " + what + " sent to " + v.key());
  return true;
}

bool FleetLink::instant(const std::string& key, const std::string& action_type) {
  std::string payload;
  fleet::FleetVehicle v;
  {
    std::lock_guard<std::mutex> lock(mu_);
    const auto it = model_.vehicles().find(key);
    if (it == model_.vehicles().end()) {
      if (log_) log_(LogLine::kWarning, "fleet: no vehicle " + key);
      return false;
    }
    v = it->second;
    payload = model_.instantAction(v, action_type, unixMs());
  }
  return sendTo(v, "instantActions", payload, action_type);
}

int FleetLink::pauseAll() {
  int n = 0;
  for (const fleet::FleetVehicle& v : vehicles()) n += instant(v.key(), "startPause");
  return n;
}

bool FleetLink::sendOrder(const std::string& key,
                          const std::vector<std::pair<double, double>>& points) {
  std::string payload;
  fleet::FleetVehicle v;
  {
    std::lock_guard<std::mutex> lock(mu_);
    const auto it = model_.vehicles().find(key);
    if (it == model_.vehicles().end() || !it->second.has_position) {
      if (log_) log_(LogLine::kWarning, "fleet: no position yet for " + key + ": no order sent");
      return false;
    }
    v = it->second;
    payload = model_.order(v, points, unixMs());
  }
  return sendTo(v, "order", payload, "an order of " + std::to_string(points.size() + 1) + " nodes");
}

}  // namespace waymark::console
