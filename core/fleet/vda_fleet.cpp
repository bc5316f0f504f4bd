#include "fleet/vda_fleet.h"

#include <cmath>
#include <cstdio>
#include <ctime>
#include <nlohmann/json.hpp>

#include "fleet/vda5050.h"

namespace waymark::fleet {

using nlohmann::json;

namespace {

double number(const json& j, const char* key, double fallback = 0) {
  return j.contains(key) && j[key].is_number() && std::isfinite(j[key].get<double>())
             ? j[key].get<double>()
             : fallback;
}
std::string text(const json& j, const char* key) {
  return j.contains(key) && j[key].is_string() ? j[key].get<std::string>() : "";
}
bool flag(const json& j, const char* key) {
  return j.contains(key) && j[key].is_boolean() && j[key].get<bool>();
}
uint32_t count(const json& j, const char* key) {
  return j.contains(key) && j[key].is_number_unsigned()
             ? static_cast<uint32_t>(std::min<uint64_t>(j[key].get<uint64_t>(), 0xffffffffu))
             : 0;
}

void readPosition(const json& j, FleetVehicle& v) {
  if (!j.contains("agvPosition") || !j["agvPosition"].is_object()) return;
  const json& p = j["agvPosition"];
  v.has_position = true;
  v.x = number(p, "x");
  v.y = number(p, "y");
  v.theta = number(p, "theta");
  v.map_id = text(p, "mapId");
  v.position_initialized = flag(p, "positionInitialized");
  if (j.contains("velocity") && j["velocity"].is_object()) {
    v.vx = number(j["velocity"], "vx");
    v.omega = number(j["velocity"], "omega");
  }
}

void readState(const json& j, FleetVehicle& v) {
  v.has_state = true;
  v.order_id = text(j, "orderId");
  v.order_update_id = count(j, "orderUpdateId");
  v.last_node_id = text(j, "lastNodeId");
  v.last_node_seq = count(j, "lastNodeSequenceId");
  v.driving = flag(j, "driving");
  v.paused = flag(j, "paused");
  v.operating_mode = text(j, "operatingMode");
  if (j.contains("safetyState") && j["safetyState"].is_object())
    v.estop = text(j["safetyState"], "eStop");
  v.battery = j.contains("batteryState") && j["batteryState"].is_object()
                  ? number(j["batteryState"], "batteryCharge", -1)
                  : -1;
  v.nodes.clear();
  for (const json& n : j.value("nodeStates", json::array())) {
    if (!n.is_object()) continue;
    FleetNode fn;
    fn.id = text(n, "nodeId");
    fn.seq = count(n, "sequenceId");
    fn.released = flag(n, "released");
    if (n.contains("nodePosition") && n["nodePosition"].is_object()) {
      fn.has_position = true;
      fn.x = number(n["nodePosition"], "x");
      fn.y = number(n["nodePosition"], "y");
    }
    v.nodes.push_back(fn);
  }
  v.errors.clear();
  for (const json& e : j.value("errors", json::array()))
    if (e.is_object())
      v.errors.push_back(
          text(e, "errorType") + " (" + text(e, "errorLevel") + ")" +
          (text(e, "errorDescription").empty() ? "" : ": " + text(e, "errorDescription")));
  v.actions.clear();
  for (const json& a : j.value("actionStates", json::array()))
    if (a.is_object())
      v.actions.push_back(
          {text(a, "actionType") + " " + text(a, "actionId"), text(a, "actionStatus")});
  readPosition(j, v);
}

}  // namespace

bool parseVdaTimestamp(const std::string& t, int64_t& unix_ms) {
  int Y, M, D, h, m;
  double s;
  char z = 0;
  if (std::sscanf(t.c_str(), "%4d-%2d-%2dT%2d:%2d:%lf%c", &Y, &M, &D, &h, &m, &s, &z) != 7 ||
      z != 'Z' || M < 1 || M > 12 || D < 1 || D > 31 || h > 23 || m > 59 || s < 0 || s >= 61)
    return false;
  std::tm tm{};
  tm.tm_year = Y - 1900;
  tm.tm_mon = M - 1;
  tm.tm_mday = D;
  tm.tm_hour = h;
  tm.tm_min = m;
  const int64_t secs = static_cast<int64_t>(timegm(&tm));
  unix_ms = secs * 1000 + static_cast<int64_t>(std::llround(s * 1000));
  return true;
}

bool FleetModel::take(const std::string& topic, const std::string& payload, double now_s,
                      int64_t now_unix_ms) {
  // {interface}/v2/{manufacturer}/{serial}/{topic}
  std::vector<std::string> levels;
  size_t start = 0;
  for (size_t i = 0; i <= topic.size(); ++i)
    if (i == topic.size() || topic[i] == '/') {
      levels.push_back(topic.substr(start, i - start));
      start = i + 1;
    }
  if (levels.size() != 5 || levels[1] != "v2") return false;
  const std::string& kind = levels[4];
  if (kind != "state" && kind != "visualization" && kind != "connection" && kind != "factsheet")
    return false;
  const json j = json::parse(payload, nullptr, false);
  if (j.is_discarded() || !j.is_object()) {
    ++refused_;
    return false;
  }
  const std::string key = levels[2] + "/" + levels[3];
  auto [it, fresh] = vehicles_.try_emplace(key);
  FleetVehicle& v = it->second;
  if (fresh) {
    v.interface_name = levels[0];
    v.manufacturer = levels[2];
    v.serial = levels[3];
    v.colour = static_cast<int>(vehicles_.size());
  }
  v.heard_s = now_s;
  ++v.messages;
  if (kind == "state") {
    readState(j, v);
    int64_t t = 0;
    if (parseVdaTimestamp(text(j, "timestamp"), t))
      v.state_latency_ms = static_cast<double>(now_unix_ms - t);
  } else if (kind == "visualization") {
    readPosition(j, v);
  } else if (kind == "connection") {
    v.connection = text(j, "connectionState");
  } else if (j.contains("typeSpecification") && j["typeSpecification"].is_object()) {
    v.series = text(j["typeSpecification"], "seriesName");
  }
  return true;
}

std::string FleetModel::header(const FleetVehicle& v, const std::string& topic, int64_t unix_ms) {
  json h;
  h["headerId"] = header_ids_[v.key() + "/" + topic]++;
  h["timestamp"] = vdaTimestamp(unix_ms);
  h["version"] = kVdaVersion;
  h["manufacturer"] = v.manufacturer;
  h["serialNumber"] = v.serial;
  return h.dump();
}

std::string FleetModel::instantAction(const FleetVehicle& v, const std::string& action_type,
                                      int64_t unix_ms) {
  json m = json::parse(header(v, "instantActions", unix_ms));
  m["actions"] = {{{"actionType", action_type},
                   {"actionId", "console-" + action_type + "-" + std::to_string(unix_ms)},
                   {"blockingType", "NONE"}}};
  return m.dump();
}

std::string FleetModel::order(const FleetVehicle& v,
                              const std::vector<std::pair<double, double>>& points,
                              int64_t unix_ms) {
  json m = json::parse(header(v, "order", unix_ms));
  m["orderId"] =
      "console-" + v.serial + "-" + std::to_string(unix_ms) + "-" + std::to_string(++orders_);
  m["orderUpdateId"] = 0;
  json nodes = json::array(), edges = json::array();
  const std::string map_id = v.map_id.empty() ? "default" : v.map_id;
  auto node = [&](const std::string& id, double x, double y) {
    const uint32_t seq = static_cast<uint32_t>(2 * nodes.size());
    nodes.push_back({{"nodeId", id},
                     {"sequenceId", seq},
                     {"released", true},
                     {"nodePosition", {{"x", x}, {"y", y}, {"mapId", map_id}}},
                     {"actions", json::array()}});
  };
  node("here", v.x, v.y);  // where the vehicle stands: trivially reachable
  for (size_t i = 0; i < points.size(); ++i) {
    const std::string prev = nodes.back()["nodeId"], id = "p" + std::to_string(i + 1);
    node(id, points[i].first, points[i].second);
    edges.push_back({{"edgeId", prev + "-" + id},
                     {"sequenceId", 2 * i + 1},
                     {"released", true},
                     {"startNodeId", prev},
                     {"endNodeId", id},
                     {"actions", json::array()}});
  }
  m["nodes"] = nodes;
  m["edges"] = edges;
  return m.dump();
}

}  // namespace waymark::fleet
