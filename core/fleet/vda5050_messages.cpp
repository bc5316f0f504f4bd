// The VDA 5050 vehicle's messages: the header, state (and what makes one due), visualization,
// connection and factsheet. The order logic is vda5050.cpp.
#include <algorithm>
#include <cmath>
#include <ctime>
#include <nlohmann/json.hpp>

#include "fleet/vda5050.h"
#include "fleet/vda5050_internal.h"

namespace waymark::fleet {

using detail::wrapAngle;
using nlohmann::json;

std::string vdaTimestamp(int64_t unix_ms) {
  const std::time_t secs = static_cast<std::time_t>(unix_ms / 1000);
  std::tm tm{};
  gmtime_r(&secs, &tm);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900,
                tm.tm_mon + 1, tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec,
                static_cast<int>(unix_ms % 1000));
  return buf;
}

std::string VdaVehicle::header(const std::string& topic, int64_t unix_ms) {
  json h;
  h["headerId"] = nextHeader(topic);
  h["timestamp"] = vdaTimestamp(unix_ms);
  h["version"] = kVdaVersion;
  h["manufacturer"] = cfg_.id.manufacturer;
  h["serialNumber"] = cfg_.id.serial_number;
  return h.dump();
}

// --- Messages ---

std::string VdaVehicle::body() const {
  json b;
  b["driving"] = driving_;
  b["orderId"] = order_id_;
  b["orderUpdateId"] = order_update_id_;
  b["lastNodeId"] = last_node_id_;
  b["lastNodeSequenceId"] = last_node_seq_;
  b["paused"] = paused_;
  json ns = json::array(), es = json::array(), as = json::array(), errs = json::array();
  size_t released_left = 0;
  for (const Node& n : nodes_) {
    json j = {{"nodeId", n.id}, {"sequenceId", n.seq}, {"released", n.released}};
    if (!n.description.empty()) j["nodeDescription"] = n.description;
    if (n.has_position) j["nodePosition"] = json::parse(n.position_json);
    ns.push_back(j);
    released_left += n.released;
  }
  b["newBaseRequest"] = released_left <= 1 && nodes_.size() > released_left;
  for (const Edge& e : edges_) {
    json j = {{"edgeId", e.id}, {"sequenceId", e.seq}, {"released", e.released}};
    if (!e.description.empty()) j["edgeDescription"] = e.description;
    es.push_back(j);
  }
  for (const Action& a : actions_) {
    json j = {{"actionId", a.id}, {"actionType", a.type}, {"actionStatus", a.status}};
    if (!a.description.empty()) j["actionDescription"] = a.description;
    if (!a.result.empty()) j["resultDescription"] = a.result;
    as.push_back(j);
  }
  for (const Error& e : errors_) {
    json refs = json::array();
    for (const auto& [k, v] : e.refs) refs.push_back({{"referenceKey", k}, {"referenceValue", v}});
    json j = {{"errorType", e.type}, {"errorLevel", e.level}, {"errorReferences", refs}};
    if (!e.description.empty()) j["errorDescription"] = e.description;
    errs.push_back(j);
  }
  b["nodeStates"] = ns;
  b["edgeStates"] = es;
  b["actionStates"] = as;
  b["errors"] = errs;
  b["safetyState"] = {{"eStop", estop_ ? "REMOTE" : "NONE"}, {"fieldViolation", false}};
  json loads = json::array();
  if (load_) loads.push_back({{"loadId", *load_}, {"loadPosition", "gripper"}});
  b["loads"] = loads;
  b["maps"] =
      json::array({{{"mapId", cfg_.map_id}, {"mapVersion", "1"}, {"mapStatus", "ENABLED"}}});
  return b.dump();
}

bool VdaVehicle::stateDue(const VehicleSense& s) const {
  return s.t - last_state_t_ >= cfg_.state_period_s || body() != last_body_;
}

namespace {
json position(const VehicleSense& s, const std::string& map_id) {
  // The score: how sure the ceiling codes make the pose (1 within a centimetre, 0 unplaced).
  const double score =
      s.pose_valid ? std::clamp(std::exp(-(s.sigma_m - 0.01) / 0.05), 0.0, 1.0) : 0.0;
  return {{"x", s.x},
          {"y", s.y},
          {"theta", wrapAngle(s.theta)},
          {"mapId", map_id},
          {"positionInitialized", s.pose_valid},
          {"localizationScore", score},
          {"deviationRange", s.pose_valid ? 2 * s.sigma_m : 0.0}};
}
json velocity(const VehicleSense& s) {
  return {{"vx", s.v}, {"vy", 0.0}, {"omega", s.w}};
}
}  // namespace

std::string VdaVehicle::state(const VehicleSense& s, int64_t unix_ms) {
  last_body_ = body();
  last_state_t_ = s.t;
  json j = json::parse(header("state", unix_ms));
  j.update(json::parse(last_body_));
  j["driving"] = driving_;
  j["agvPosition"] = position(s, cfg_.map_id);
  j["velocity"] = velocity(s);
  // A Pioneer's lead-acid pack: 12.8 V full, 11.0 V empty (the simulator reports one too).
  const double charge = std::clamp((s.battery_v - 11.0) / (12.8 - 11.0), 0.0, 1.0) * 100;
  j["batteryState"] = {
      {"batteryCharge", charge}, {"batteryVoltage", s.battery_v}, {"charging", false}};
  j["operatingMode"] = s.teleop_held ? "MANUAL" : "AUTOMATIC";
  j["information"] = json::array();
  return j.dump();
}

std::string VdaVehicle::visualization(const VehicleSense& s, int64_t unix_ms) {
  json j = json::parse(header("visualization", unix_ms));
  j["agvPosition"] = position(s, cfg_.map_id);
  j["velocity"] = velocity(s);
  return j.dump();
}

std::string VdaVehicle::connection(const std::string& connection_state, int64_t unix_ms) {
  json j = json::parse(header("connection", unix_ms));
  j["connectionState"] = connection_state;
  return j.dump();
}

std::string VdaVehicle::factsheet(const VehicleModel& m, int64_t unix_ms) {
  json j = json::parse(header("factsheet", unix_ms));
  j["typeSpecification"] = {
      {"seriesName", "Waymark " + m.series},
      {"seriesDescription",
       "A Pioneer-class differential robot localized by QR codes on the ceiling (Waymark)"},
      {"agvKinematic", "DIFF"},
      {"agvClass", "CARRIER"},
      {"maxLoadMass", m.gripper ? 0.5 : 0.0},
      {"localizationTypes", json::array({"DMC"})},
      {"navigationTypes", json::array({"AUTONOMOUS"})}};
  j["physicalParameters"] = {{"speedMin", 0.0},
                             {"speedMax", m.speed_max_mps},
                             {"accelerationMax", m.accel_mps2},
                             {"decelerationMax", m.decel_mps2},
                             {"heightMax", m.height_m},
                             {"width", m.width_m},
                             {"length", m.length_m}};
  j["protocolLimits"] = {{"maxStringLens", {{"topicSerialLen", 64}, {"idLen", kMaxIdLen}}},
                         {"maxArrayLens",
                          {{"order.nodes", kMaxOrderNodes},
                           {"order.edges", kMaxOrderNodes - 1},
                           {"node.actions", kMaxElementActions},
                           {"edge.actions", kMaxElementActions}}},
                         {"timing",
                          {{"minOrderInterval", 0.1},
                           {"minStateInterval", 0.1},
                           {"defaultStateInterval", cfg_.state_period_s},
                           {"visualizationInterval", 0.1}}}};
  json actions = json::array();
  const std::vector<std::pair<std::string, std::string>> described = {
      {"pick", "The wall-target grasp: servo to the pink-bordered code, read it, close and lift"},
      {"drop", "Lower the gripper and open it"},
      {"cancelOrder", "Stop where the vehicle is; the order's actions fail"},
      {"startPause", "Stand still; the order and a pick hold"},
      {"stopPause", "Go on with the order"},
      {"initPosition",
       "Check a pose against the ceiling codes' and set lastNodeId (the pose is the codes')"},
      {"stateRequest", "Publish the state now"},
      {"factsheetRequest", "Publish this factsheet now"}};
  for (const auto& [type, what] : described) {
    const bool node = type == "pick" || type == "drop";
    json a = {{"actionType", type},
              {"actionDescription", what},
              {"actionScopes", json::array({node ? "NODE" : "INSTANT"})}};
    // No blockingTypes: the 2.1 schema puts its enum on the array itself, so no list validates.
    if (type == "initPosition")
      a["actionParameters"] = {{{"key", "x"}, {"valueDataType", "NUMBER"}},
                               {{"key", "y"}, {"valueDataType", "NUMBER"}},
                               {{"key", "theta"}, {"valueDataType", "NUMBER"}},
                               {{"key", "mapId"}, {"valueDataType", "STRING"}},
                               {{"key", "lastNodeId"}, {"valueDataType", "STRING"}}};
    if (type == "pick")
      a["actionParameters"] = {
          {{"key", "loadId"}, {"valueDataType", "STRING"}, {"isOptional", true}}};
    actions.push_back(a);
  }
  j["protocolFeatures"] = {
      {"optionalParameters",
       {{{"parameter", "order.nodes.nodePosition"}, {"support", "REQUIRED"}},
        {{"parameter", "order.nodes.nodePosition.theta"}, {"support", "SUPPORTED"}},
        {{"parameter", "order.nodes.nodePosition.allowedDeviationXY"}, {"support", "SUPPORTED"}}}},
      {"agvActions", actions}};
  const double f = m.length_front_m, r = m.length_m - m.length_front_m, w = m.width_m / 2;
  j["agvGeometry"] = {{"envelopes2d",
                       {{{"set", "default"},
                         {"polygonPoints",
                          {{{"x", f}, {"y", w}},
                           {{"x", -r}, {"y", w}},
                           {{"x", -r}, {"y", -w}},
                           {{"x", f}, {"y", -w}}}},
                         {"description", "the base's outline, m (x forward)"}}}}};
  j["loadSpecification"] = {
      {"loadPositions", m.gripper ? json::array({"gripper"}) : json::array()}};
  return j.dump();
}

}  // namespace waymark::fleet
