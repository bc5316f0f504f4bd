#include "fleet/vda5050.h"

#include "common/parse.h"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <nlohmann/json.hpp>

namespace waymark::fleet {

using nlohmann::json;

namespace {

constexpr double kPi = 3.14159265358979323846;

bool terminal(const std::string& status) {
  return status == "FINISHED" || status == "FAILED";
}
bool still(const VehicleSense& s) {
  return std::fabs(s.v) < 0.01 && std::fabs(s.w) < 0.02;
}
double wrapAngle(double a) {
  return std::atan2(std::sin(a), std::cos(a));
}

/// Reads a required field of a type; "" when it is there, else what is wrong.
template <class T>
std::string need(const json& j, const char* key, T& out, const std::string& where) {
  if (!j.is_object() || !j.contains(key)) return where + key + " is missing";
  const json& v = j.at(key);
  if constexpr (std::is_same_v<T, std::string>) {
    if (!v.is_string()) return where + key + " is not a string";
  } else if constexpr (std::is_same_v<T, bool>) {
    if (!v.is_boolean()) return where + key + " is not a boolean";
  } else if constexpr (std::is_same_v<T, uint32_t>) {
    if (!v.is_number_unsigned() || v.get<uint64_t>() > 0xffffffffull)
      return where + key + " is not a uint32";
  } else {
    if (!v.is_number() || !std::isfinite(v.get<double>())) return where + key + " is not a number";
  }
  out = v.get<T>();
  return "";
}

/// The optional number `key` of j (nullopt when absent); `bad` is set when it is not a number.
std::optional<double> optNumber(const json& j, const char* key, std::string& bad,
                                const std::string& where) {
  if (!j.contains(key)) return std::nullopt;
  if (!j.at(key).is_number() || !std::isfinite(j.at(key).get<double>())) {
    bad = where + key + " is not a number";
    return std::nullopt;
  }
  return j.at(key).get<double>();
}

const char* kSupportedNodeActions[] = {"pick", "drop"};
const char* kSupportedInstantActions[] = {"cancelOrder",  "startPause",   "stopPause",
                                          "initPosition", "stateRequest", "factsheetRequest"};

template <size_t N>
bool among(const std::string& s, const char* (&list)[N]) {
  return std::find_if(std::begin(list), std::end(list), [&](const char* c) { return s == c; }) !=
         std::end(list);
}

}  // namespace

std::string VdaIdentity::topic(const std::string& name) const {
  return interface_name + "/v2/" + manufacturer + "/" + serial_number + "/" + name;
}

std::string checkTopicLevel(const std::string& what, const std::string& s) {
  if (s.empty()) return what + " is empty";
  for (const char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == ':' ||
          c == '-'))
      return what + " '" + s + "' may hold only A-Z a-z 0-9 _ . : - (VDA 5050 6.3)";
  return "";
}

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

VdaVehicle::VdaVehicle(Config c) : cfg_(std::move(c)) {}

std::string VdaVehicle::header(const std::string& topic, int64_t unix_ms) {
  json h;
  h["headerId"] = nextHeader(topic);
  h["timestamp"] = vdaTimestamp(unix_ms);
  h["version"] = kVdaVersion;
  h["manufacturer"] = cfg_.id.manufacturer;
  h["serialNumber"] = cfg_.id.serial_number;
  return h.dump();
}

// --- Orders ---

/// Reads an order's nodes, edges and actions, noting the first thing wrong (why), and the
/// actions and fields this vehicle cannot use.
struct VdaVehicle::OrderReader {
  Order& o;
  const std::string& map_id;
  std::string why;
  std::vector<std::string> unsupported, unusable;

  void check(const std::string& w) {
    if (why.empty() && !w.empty()) why = w;
  }
  void checkId(const std::string& id, const std::string& what) {
    if (id.empty()) check(what + " is empty");
    if (id.size() > kMaxIdLen) check(what + " is longer than " + std::to_string(kMaxIdLen));
  }
  void actions(const json& owner, const std::string& where, std::vector<std::string>& ids) {
    if (!owner.contains("actions") || !owner["actions"].is_array()) {
      check(where + "actions must be an array");
      return;
    }
    if (owner["actions"].size() > kMaxElementActions)
      check(where + "actions: more than " + std::to_string(kMaxElementActions));
    for (size_t k = 0; k < owner["actions"].size() && why.empty(); ++k) {
      const json& a = owner["actions"][k];
      const std::string aw = where + "actions[" + std::to_string(k) + "].";
      Action act;
      check(need(a, "actionType", act.type, aw));
      check(need(a, "actionId", act.id, aw));
      check(need(a, "blockingType", act.blocking, aw));
      checkId(act.id, aw + "actionId");
      for (const Action& other : o.actions)
        if (other.id == act.id) check(aw + "actionId " + act.id + " is not unique in the order");
      if (!why.empty()) return;
      if (act.blocking != "NONE" && act.blocking != "SOFT" && act.blocking != "HARD")
        check(aw + "blockingType must be NONE, SOFT or HARD");
      if (a.contains("actionDescription") && a["actionDescription"].is_string())
        act.description = a["actionDescription"];
      if (a.contains("actionParameters") && !a["actionParameters"].is_array())
        check(aw + "actionParameters must be an array");
      for (const json& p : a.value("actionParameters", json::array()))
        if (!p.is_object() || !p.contains("key") || !p["key"].is_string() || !p.contains("value"))
          check(aw + "actionParameters hold {key, value} objects");
        else
          act.params.push_back({p["key"], p["value"].dump()});
      // Node actions only: pick and drop.
      if (!among(act.type, kSupportedNodeActions) || where.rfind("edges", 0) == 0)
        unsupported.push_back(aw + "actionType");
      ids.push_back(act.id);
      o.actions.push_back(std::move(act));
    }
  }
  void node(const json& n, const std::string& w) {
    Node node;
    check(need(n, "nodeId", node.id, w));
    check(need(n, "sequenceId", node.seq, w));
    check(need(n, "released", node.released, w));
    checkId(node.id, w + "nodeId");
    if (!why.empty()) return;
    if (n.contains("nodeDescription") && n["nodeDescription"].is_string())
      node.description = n["nodeDescription"];
    if (n.contains("nodePosition")) {
      const json& p = n["nodePosition"];
      std::string map;
      check(need(p, "x", node.x, w + "nodePosition."));
      check(need(p, "y", node.y, w + "nodePosition."));
      check(need(p, "mapId", map, w + "nodePosition."));
      node.theta = optNumber(p, "theta", why, w + "nodePosition.");
      node.deviation = optNumber(p, "allowedDeviationXY", why, w + "nodePosition.").value_or(0);
      if (!why.empty()) return;
      if (node.deviation < 0) check(w + "nodePosition.allowedDeviationXY is negative");
      if (node.theta && std::fabs(*node.theta) > kPi + 1e-9)
        check(w + "nodePosition.theta is outside [-pi, pi]");
      if (std::fabs(node.x) > kMaxCoordinateM || std::fabs(node.y) > kMaxCoordinateM)
        check(w + "nodePosition is more than 10 km from the map's origin");
      if (map != map_id) unusable.push_back(w + "nodePosition.mapId");
      node.has_position = true;
      node.position_json = p.dump();
    } else {
      unusable.push_back(w + "nodePosition");  // this vehicle plans its own way: it needs one
    }
    actions(n, w, node.actions);
    o.nodes.push_back(std::move(node));
  }
  void edge(const json& e, size_t i) {
    const std::string w = "edges[" + std::to_string(i) + "].";
    Edge edge;
    check(need(e, "edgeId", edge.id, w));
    check(need(e, "sequenceId", edge.seq, w));
    check(need(e, "released", edge.released, w));
    check(need(e, "startNodeId", edge.start, w));
    check(need(e, "endNodeId", edge.end, w));
    checkId(edge.id, w + "edgeId");
    if (!why.empty()) return;
    if (e.contains("edgeDescription") && e["edgeDescription"].is_string())
      edge.description = e["edgeDescription"];
    if (edge.start != o.nodes[i].id || edge.end != o.nodes[i + 1].id)
      check(w + "runs " + edge.start + "→" + edge.end + ", not " + o.nodes[i].id + "→" +
            o.nodes[i + 1].id);
    if (e.contains("trajectory")) unusable.push_back(w + "trajectory");
    actions(e, w, edge.actions);
    o.edges.push_back(std::move(edge));
  }
  /// The sequence runs 0, 1, 2… over node, edge, node (from the first node's), and the base comes
  /// before the horizon: nothing released after something that is not; an edge released only
  /// between released nodes.
  void sequence() {
    for (size_t i = 0; why.empty() && i < o.nodes.size(); ++i) {
      const std::string n = "nodes[" + std::to_string(i) + "]",
                        e = "edges[" + std::to_string(i) + "]";
      const uint32_t s0 = o.nodes[0].seq;
      if (o.nodes[i].seq != s0 + 2 * i) check(n + ".sequenceId is out of sequence");
      if (i < o.edges.size() && o.edges[i].seq != s0 + 2 * i + 1)
        check(e + ".sequenceId is out of sequence");
      if (i > 0 && o.nodes[i].released && !o.edges[i - 1].released)
        check(n + " is released after an edge that is not");
      if (i < o.edges.size() && o.edges[i].released &&
          !(o.nodes[i].released && o.nodes[i + 1].released))
        check(e + " is released between nodes that are not");
    }
    if (why.empty() && !o.nodes[0].released)
      why = "nodes[0] is not released: the order has no base";
  }
};

std::string VdaVehicle::addressee(const nlohmann::json& j) const {
  for (const auto& [key, mine] :
       {std::pair<const char*, const std::string&>{"serialNumber", cfg_.id.serial_number},
        {"manufacturer", cfg_.id.manufacturer}})
    if (j.contains(key) && (!j[key].is_string() || j[key].get<std::string>() != mine))
      return std::string("the header's ") + key + " is " + j[key].dump() + ", not this vehicle's " +
             mine;
  return "";
}

bool VdaVehicle::parseOrder(const std::string& payload, Order& o, Error& err) const {
  err = {"validationError", "WARNING", "", {{"topic", "order"}}, true};
  const json j = json::parse(payload, nullptr, false);
  if (j.is_discarded() || !j.is_object()) {
    err.description = "the order is not a JSON object";
    return false;
  }
  OrderReader r{o, cfg_.map_id, "", {}, {}};
  uint32_t header_id = 0;
  if (j.contains("headerId")) r.check(need(j, "headerId", header_id, ""));
  if (j.contains("headerId") && r.why.empty())
    err.refs.push_back({"headerId", std::to_string(header_id)});
  r.check(need(j, "orderId", o.id, ""));
  r.checkId(o.id, "orderId");
  r.check(need(j, "orderUpdateId", o.update_id, ""));
  r.check(addressee(j));
  if (r.why.empty() && (!j.contains("nodes") || !j["nodes"].is_array() || j["nodes"].empty()))
    r.why = "nodes must be an array of at least one node";
  if (r.why.empty() && (!j.contains("edges") || !j["edges"].is_array()))
    r.why = "edges must be an array";
  if (r.why.empty() && j["nodes"].size() > kMaxOrderNodes)
    r.why = "more than " + std::to_string(kMaxOrderNodes) + " nodes";
  if (r.why.empty() && j["edges"].size() + 1 != j["nodes"].size())
    r.why = "an order of " + std::to_string(j["nodes"].size()) + " nodes needs " +
            std::to_string(j["nodes"].size() - 1) + " edges, not " +
            std::to_string(j["edges"].size());
  for (size_t i = 0; r.why.empty() && i < j["nodes"].size(); ++i)
    r.node(j["nodes"][i], "nodes[" + std::to_string(i) + "].");
  for (size_t i = 0; r.why.empty() && i < j["edges"].size(); ++i) r.edge(j["edges"][i], i);
  r.sequence();
  if (!r.why.empty()) {
    err.description = r.why;
    return false;
  }
  if (!r.unsupported.empty() || !r.unusable.empty()) {
    err.type = "orderError";
    err.description =
        r.unsupported.empty()
            ? "fields this vehicle cannot use (it plans its own way, on map " + cfg_.map_id + ")"
            : "actions this vehicle cannot carry out (nodes: pick, drop)";
    for (const auto& f : r.unsupported) err.refs.push_back({"field", f});
    for (const auto& f : r.unusable) err.refs.push_back({"field", f});
    err.refs.push_back({"orderId", o.id});
    err.refs.push_back({"orderUpdateId", std::to_string(o.update_id)});
    return false;
  }
  return true;
}

bool VdaVehicle::executing() const {
  if (!nodes_.empty()) return true;
  return std::any_of(actions_.begin(), actions_.end(),
                     [](const Action& a) { return !a.instant && !terminal(a.status); });
}

void VdaVehicle::refuse(Error e, VehicleCommands& out) {
  out.log.push_back("VDA 5050: order refused (" + e.type + "): " + e.description);
  setError(std::move(e));
  out.state_due = true;
}

void VdaVehicle::refuseMessage(const std::string& topic, const std::string& why,
                               VehicleCommands& out) {
  refuse({"validationError", "WARNING", topic + ": " + why, {{"topic", topic}}, topic == "order"},
         out);
}

void VdaVehicle::onOrder(const std::string& payload, const VehicleSense& s, VehicleCommands& out) {
  Order o;
  Error err;
  if (!parseOrder(payload, o, err)) {
    refuse(std::move(err), out);
    return;
  }
  const std::vector<std::pair<std::string, std::string>> refs = {
      {"topic", "order"}, {"orderId", o.id}, {"orderUpdateId", std::to_string(o.update_id)}};
  const Node& first = o.nodes.front();
  if (o.id != order_id_ || order_id_.empty()) {
    if (executing()) {
      refuse({"orderUpdateError", "WARNING",
              "order " + o.id + " came while order " + order_id_ +
                  " still runs: cancel it first (cancelOrder)",
              refs},
             out);
      return;
    }
    const double dev = first.deviation > 0 ? first.deviation : cfg_.default_deviation_m;
    const double d = std::hypot(first.x - s.x, first.y - s.y);
    if (!s.pose_valid || d > dev) {
      char buf[200];
      std::snprintf(buf, sizeof buf,
                    "the first node %s (%.2f, %.2f) is not trivially reachable: the vehicle is "
                    "%s %.2f m away (allowed %.2f m)",
                    first.id.c_str(), first.x, first.y, s.pose_valid ? "" : "not localized,", d,
                    dev);
      auto r = refs;
      r.push_back({"nodeId", first.id});
      refuse({"noRouteError", "WARNING", buf, r}, out);
      return;
    }
    accept(std::move(o), false, s, out);
    return;
  }
  if (o.update_id < order_update_id_) {
    refuse({"orderUpdateError", "WARNING",
            "orderUpdateId " + std::to_string(o.update_id) + " is older than the vehicle's " +
                std::to_string(order_update_id_),
            refs},
           out);
    return;
  }
  if (o.update_id == order_update_id_) return;  // sent again: ignored (6.6.4.3)
  // The first node must be the decision point (the last base node), or once the base is done,
  // the last node traversed.
  std::optional<std::pair<std::string, uint32_t>> stitch_at;
  for (const Node& n : nodes_)
    if (n.released) stitch_at = {n.id, n.seq};
  if (!stitch_at) stitch_at = {last_node_id_, last_node_seq_};  // the base is done
  if (first.id != stitch_at->first || first.seq != stitch_at->second) {
    refuse({"orderUpdateError", "WARNING",
            "the update starts at " + first.id + "/" + std::to_string(first.seq) +
                ", not at the decision point " + stitch_at->first + "/" +
                std::to_string(stitch_at->second),
            refs},
           out);
    return;
  }
  accept(std::move(o), true, s, out);
}

void VdaVehicle::accept(Order o, bool stitch, const VehicleSense& s, VehicleCommands& out) {
  // A new order or an update clears the refusals (6.6.4), and the map of what runs.
  errors_.erase(
      std::remove_if(errors_.begin(), errors_.end(), [](const Error& e) { return e.order_scope; }),
      errors_.end());
  char buf[160];
  std::snprintf(buf, sizeof buf, "VDA 5050: order %s/%u accepted (%zu nodes, %zu edges%s)",
                o.id.c_str(), o.update_id, o.nodes.size(), o.edges.size(),
                stitch ? ", stitched" : "");
  out.log.push_back(buf);
  if (!stitch) {
    actions_.erase(std::remove_if(actions_.begin(), actions_.end(),
                                  [](const Action& a) { return terminal(a.status); }),
                   actions_.end());
    running_.clear();
    nodes_.clear();
    edges_.clear();
    cancel_id_.clear();
  } else {
    // The horizon is replaced; the stitching node keeps what the first order said.
    while (!nodes_.empty() && !nodes_.back().released) nodes_.pop_back();
    while (!edges_.empty() && !edges_.back().released) edges_.pop_back();
  }
  order_id_ = o.id;
  order_update_id_ = o.update_id;
  for (Action& a : o.actions) {
    // The stitching node's actions are the first order's (6.6.2): skip its copies.
    const bool on_stitch =
        stitch && std::find(o.nodes.front().actions.begin(), o.nodes.front().actions.end(), a.id) !=
                      o.nodes.front().actions.end();
    if (!on_stitch && !find(a.id)) actions_.push_back(std::move(a));
  }
  for (size_t i = stitch ? 1 : 0; i < o.nodes.size(); ++i) nodes_.push_back(o.nodes[i]);
  for (Edge& e : o.edges) edges_.push_back(std::move(e));
  if (!stitch) {
    // The first node is where the vehicle stands: traversed at once (6.6.1).
    const Node n = nodes_.front();
    nodes_.pop_front();
    traverse(n, out);
  }
  goal_sent_ = false;  // the next node may have changed
  out.state_due = true;
  drive(s, out);
}

void VdaVehicle::traverse(const Node& n, VehicleCommands& out) {
  last_node_id_ = n.id;
  last_node_seq_ = n.seq;
  if (!edges_.empty() && edges_.front().seq < n.seq) edges_.pop_front();  // the edge left
  for (const std::string& id : n.actions)
    if (Action* a = find(id); a && a->status == "WAITING") running_.push_back(id);
  out.log.push_back("VDA 5050: node " + n.id + " traversed");
  out.state_due = true;
}

// --- Actions ---

VdaVehicle::Action* VdaVehicle::find(const std::string& id) {
  for (Action& a : actions_)
    if (a.id == id) return &a;
  return nullptr;
}

std::string VdaVehicle::actionStatus(const std::string& action_id) const {
  for (const Action& a : actions_)
    if (a.id == action_id) return a.status;
  return "";
}

void VdaVehicle::setError(Error e) {
  for (Error& old : errors_)
    if (old.type == e.type) {
      old = std::move(e);
      return;
    }
  errors_.push_back(std::move(e));
}

void VdaVehicle::clearErrors(const std::string& type) {
  errors_.erase(std::remove_if(errors_.begin(), errors_.end(),
                               [&](const Error& e) { return e.type == type; }),
                errors_.end());
}

bool VdaVehicle::blocked() const {
  for (const std::string& id : running_)
    for (const Action& a : actions_)
      if (a.id == id && a.blocking != "NONE" && !terminal(a.status)) return true;
  return false;
}

void VdaVehicle::finish(Action& a, bool ok, const std::string& result, VehicleCommands& out) {
  a.status = ok ? "FINISHED" : "FAILED";
  a.result = result;
  out.log.push_back("VDA 5050: " + a.type + " " + a.id + " " + a.status +
                    (result.empty() ? "" : ": " + result));
  out.state_due = true;
}

void VdaVehicle::onInstantActions(const std::string& payload, const VehicleSense& s,
                                  VehicleCommands& out) {
  const json j = json::parse(payload, nullptr, false);
  auto refuseInstant = [&](const std::string& why) {
    setError({"validationError",
              "WARNING",
              "instantActions: " + why,
              {{"topic", "instantActions"}},
              true});
    out.state_due = true;
  };
  if (j.is_discarded() || !j.is_object() || !j.contains("actions") || !j["actions"].is_array()) {
    refuseInstant("not an object with an actions array");
    return;
  }
  if (const std::string why = addressee(j); !why.empty()) {
    refuseInstant(why);
    return;
  }
  // A message read well ends the warnings the instant actions before it caused.
  errors_.erase(std::remove_if(errors_.begin(), errors_.end(),
                               [](const Error& e) {
                                 return e.type == "instantActionError" ||
                                        e.type == "noOrderToCancel" ||
                                        (e.type == "validationError" && !e.refs.empty() &&
                                         e.refs.front().second == "instantActions");
                               }),
                errors_.end());
  for (const json& a : j["actions"]) {
    Action act;
    act.instant = true;
    std::string why = need(a, "actionType", act.type, "actions[].");
    if (why.empty()) why = need(a, "actionId", act.id, "actions[].");
    if (why.empty()) why = need(a, "blockingType", act.blocking, "actions[].");
    if (why.empty() && (act.id.empty() || act.id.size() > kMaxIdLen))
      why = "actions[].actionId is empty or longer than " + std::to_string(kMaxIdLen);
    if (!why.empty()) {
      refuseInstant(why);
      continue;
    }
    for (const json& p : a.value("actionParameters", json::array()))
      if (p.is_object() && p.contains("key") && p["key"].is_string() && p.contains("value"))
        act.params.push_back({p["key"], p["value"].dump()});
    startInstant(std::move(act), s, out);
  }
}

void VdaVehicle::startInstant(Action a, const VehicleSense& s, VehicleCommands& out) {
  if (find(a.id)) return;  // sent again
  actions_.push_back(a);
  Action& act = actions_.back();
  out.state_due = true;
  auto param = [&](const char* key) -> std::optional<json> {
    for (const Param& p : act.params)
      if (p.key == key) return json::parse(p.json, nullptr, false);
    return std::nullopt;
  };
  if (!among(act.type, kSupportedInstantActions)) {
    finish(act, false, "not an instant action of this vehicle", out);
    setError({"instantActionError",
              "WARNING",
              act.type + " is not supported as an instant action",
              {{"actionId", act.id}, {"actionType", act.type}},
              true});
    return;
  }
  if (act.type == "stateRequest") {
    finish(act, true, "", out);
  } else if (act.type == "factsheetRequest") {
    out.factsheet_due = true;
    finish(act, true, "", out);
  } else if (act.type == "startPause") {
    paused_ = true;
    out.pause_mission = true;
    if (goal_sent_) {
      out.stop = true;
      out.stop_why = "VDA 5050: paused";
      goal_sent_ = false;
    }
    act.status = "RUNNING";  // FINISHED once it stands still
  } else if (act.type == "stopPause") {
    paused_ = false;
    out.pause_mission = false;
    finish(act, true, "", out);
    drive(s, out);
  } else if (act.type == "cancelOrder") {
    cancelOrder(act, s, out);
  } else if (act.type == "initPosition") {
    // A value may come as any JSON type (7.2): numbers also as strings that hold one.
    auto number = [&](const char* key) -> std::optional<double> {
      const auto v = param(key);
      double d = 0;
      if (v && v->is_number()) return v->get<double>();
      if (v && v->is_string() &&
          parseDouble(v->get<std::string>(), -kMaxCoordinateM, kMaxCoordinateM, d))
        return d;
      return std::nullopt;
    };
    const auto x = number("x"), y = number("y"), th = number("theta");
    const auto map = param("mapId"), last = param("lastNodeId");
    if (!x || !y || !th || !map || !last || !map->is_string() || !last->is_string()) {
      finish(act, false, "needs x, y, theta (numbers), mapId and lastNodeId (strings)", out);
    } else if (executing()) {
      finish(act, false, "an order runs", out);
    } else if (map->get<std::string>() != cfg_.map_id) {
      finish(act, false, "the vehicle's map is " + cfg_.map_id, out);
    } else if (!s.pose_valid) {
      finish(act, false, "no ceiling code seen yet: the pose comes from the codes", out);
    } else {
      // The pose is the ceiling codes': it is checked against them, not overridden.
      const double d = std::hypot(*x - s.x, *y - s.y);
      const double dth = std::fabs(wrapAngle(*th - s.theta));
      if (d > 0.5 || dth > 30 * kPi / 180) {
        char buf[200];
        std::snprintf(buf, sizeof buf,
                      "the ceiling codes put the vehicle at (%.2f, %.2f, %.0f°), %.2f m and %.0f° "
                      "away",
                      s.x, s.y, s.theta * 180 / kPi, d, dth * 180 / kPi);
        finish(act, false, buf, out);
      } else {
        // A node of the order's keeps its sequenceId; any other node has none in this order.
        if (last->get<std::string>() != last_node_id_) last_node_seq_ = 0;
        last_node_id_ = last->get<std::string>();
        finish(act, true, "", out);
      }
    }
  }
}

void VdaVehicle::cancelOrder(Action& a, const VehicleSense& s, VehicleCommands& out) {
  if (order_id_.empty() || (!executing() && !cancelling_) || !cancel_id_.empty()) {
    finish(a, false, "no order to cancel", out);
    setError({"noOrderToCancel",
              "WARNING",
              "cancelOrder came with no order running",
              {{"actionId", a.id}},
              true});
    return;
  }
  cancel_id_ = a.id;
  cancelling_ = true;
  a.status = "RUNNING";
  nodes_.clear();
  edges_.clear();
  out.stop = true;
  out.stop_why = "VDA 5050: order " + order_id_ + " cancelled";
  goal_sent_ = false;
  for (Action& o : actions_) {
    if (o.instant || terminal(o.status)) continue;
    if (o.status == "WAITING" || o.type == "drop") {
      finish(o, false, "the order was cancelled", out);
    } else if (o.type == "pick") {
      out.end_pick = true;
      out.end_pick_why = "VDA 5050: order cancelled";
      finish(o, false, "the order was cancelled", out);
    }
  }
  running_.clear();
  clearErrors("navigationError");
  static_cast<void>(s);
}

void VdaVehicle::advance(Action& a, const VehicleSense& s, VehicleCommands& out) {
  if (a.status == "WAITING") {
    a.status = "INITIALIZING";
    a.started = s.t;
    a.substep = 0;
    out.state_due = true;
    if (a.type == "pick") {
      if (!s.gripper_present) {
        finish(a, false, "the robot reports no gripper", out);
        return;
      }
      if (s.mission_active) {
        finish(a, false, "a wall-target mission already runs", out);
        return;
      }
      out.start_pick = true;
    }
    return;
  }
  if (a.type == "pick") {
    if (s.t - a.started > cfg_.pick_timeout_s) {
      out.end_pick = true;
      out.end_pick_why = "VDA 5050: pick timed out";
      finish(a, false, "timed out", out);
      return;
    }
    if (a.status == "INITIALIZING") {
      if (s.mission_active) {
        a.status = "RUNNING";
        out.state_due = true;
      } else if (s.t - a.started > 5) {
        finish(a, false, "the wall-target mission did not start", out);
      }
      return;
    }
    if (s.mission_state == servo::MissionState::kAct) {
      // Holding the object: the pick is done. What the code says next is the master's to decide.
      out.end_pick = true;
      out.end_pick_why = "VDA 5050: pick done";
      std::string load = "load";
      for (const Param& p : a.params)
        if (const json v = json::parse(p.json, nullptr, false); p.key == "loadId" && v.is_string())
          load = v.get<std::string>();
      load_ = load;
      finish(a, true, "holding " + load, out);
    } else if (!s.mission_active) {
      const std::string why = s.mission_reason.empty() ? "the mission ended" : s.mission_reason;
      finish(a, false, why, out);
      setError({"pickFailed", "WARNING", why, {{"actionId", a.id}}, true});
    }
  } else if (a.type == "drop") {
    if (s.t - a.started > cfg_.drop_timeout_s) {
      finish(a, false, "the gripper did not open in time", out);
      return;
    }
    if (a.substep == 0) {
      if (!s.gripper_present) {
        finish(a, false, "the robot reports no gripper", out);
        return;
      }
      a.status = "RUNNING";
      out.state_due = true;
      out.gripper.push_back(servo::GripperRequest::kLiftDown);
      a.substep = 1;
    } else if (a.substep == 1 && s.lift_down) {
      out.gripper.push_back(servo::GripperRequest::kOpen);
      a.substep = 2;
    } else if (a.substep == 2 && s.paddles_open) {
      load_.reset();
      finish(a, true, "", out);
    }
  }
}

void VdaVehicle::runActions(const VehicleSense& s, VehicleCommands& out) {
  // Instant actions that wait for the vehicle to stand still.
  for (Action& a : actions_) {
    if (!a.instant || terminal(a.status)) continue;
    if (a.type == "startPause" && !driving_) finish(a, true, "", out);
  }
  if (cancelling_ && !driving_ && !s.mission_active) {
    cancelling_ = false;
    if (Action* c = find(cancel_id_)) finish(*c, true, "", out);
  }
  if (paused_ || estop_) return;  // actions pause with the vehicle (the mission holds)
  // Node actions in their order: a HARD one runs alone; the others run side by side.
  bool hard_running = false;
  for (const std::string& id : running_) {
    Action* a = find(id);
    if (!a || terminal(a->status)) continue;
    if (a->status != "WAITING") hard_running |= a->blocking == "HARD";
  }
  bool before_unfinished = false;
  for (const std::string& id : running_) {
    Action* a = find(id);
    if (!a || terminal(a->status)) continue;
    if (a->status == "WAITING") {
      if (hard_running) break;
      if (a->blocking == "HARD" && before_unfinished) break;
    }
    advance(*a, s, out);
    before_unfinished = true;
    if (a->blocking == "HARD" && !terminal(a->status)) break;
  }
  running_.erase(std::remove_if(running_.begin(), running_.end(),
                                [&](const std::string& id) {
                                  const Action* a = find(id);
                                  return !a || terminal(a->status);
                                }),
                 running_.end());
}

// --- Driving ---

void VdaVehicle::drive(const VehicleSense& s, VehicleCommands& out) {
  const bool may_drive = !paused_ && !cancelling_ && !estop_ && !blocked() && s.link_ok &&
                         !s.teleop_held && !nodes_.empty() && nodes_.front().released &&
                         !edges_.empty() && edges_.front().released;
  if (!may_drive) {
    if (goal_sent_ && !estop_) {
      out.stop = true;
      out.stop_why = "VDA 5050: holding";
    }
    goal_sent_ = false;
    return;
  }
  const Node& n = nodes_.front();
  // Passing within the node's deviation range counts (6.10.2); with no range, navigation's
  // arrival there. Not an arrival: a "reached" read before this goal went out (the last one's).
  const double d = std::hypot(n.x - s.x, n.y - s.y);
  const bool passed = n.deviation > 0 && s.pose_valid && d <= n.deviation && !n.theta;
  if (goal_sent_ && s.nav == plan::NavState::kActive) nav_started_ = true;
  // What navigation says is about this goal once it was seen under way, or a second after the
  // goal went out (a plan that fails at once is never seen under way).
  const bool nav_current = goal_sent_ && (nav_started_ || s.t - goal_sent_t_ > 1.0);
  const bool arrived = nav_current && s.nav == plan::NavState::kReached &&
                       d <= std::max(n.deviation, cfg_.default_deviation_m);
  if (passed || arrived) {
    const Node done = n;
    nodes_.pop_front();
    goal_sent_ = false;
    clearErrors("navigationError");
    traverse(done, out);
    runActions(s, out);  // its actions start now
    drive(s, out);       // on to the next node, if the base allows
    return;
  }
  if (nav_current && (s.nav == plan::NavState::kFailed || s.nav == plan::NavState::kStopped)) {
    if (nav_failed_at_ < 0) {
      nav_failed_at_ = s.t;
      setError({"navigationError",
                "WARNING",
                "navigation to node " + n.id + " " + plan::navStateName(s.nav) + ": trying again",
                {{"nodeId", n.id}},
                true});
      out.state_due = true;
    }
    if (s.t - nav_failed_at_ < cfg_.nav_retry_s) return;
    goal_sent_ = false;
  }
  if (!goal_sent_) {
    nav_failed_at_ = -1;
    out.goal_x = n.x;
    out.goal_y = n.y;
    if (n.theta) out.goal_yaw = *n.theta;
    goal_sent_ = true;
    goal_sent_t_ = s.t;
    nav_started_ = false;
  }
}

void VdaVehicle::tick(const VehicleSense& s, VehicleCommands& out) {
  // driving: true as soon as the vehicle moves, false once it has stood still for a moment (a
  // change publishes a state; DWA's slow moments are not stops).
  if (!still(s)) {
    driving_ = true;
    still_since_ = -1;
  } else if (driving_) {
    if (still_since_ < 0) still_since_ = s.t;
    if (s.t - still_since_ >= kStillS) driving_ = false;
  }
  if (s.estop_latched != estop_) {
    estop_ = s.estop_latched;
    out.state_due = true;
    // The E-STOP cancelled navigation and the mission: a pick under way failed with it.
    if (estop_) {
      goal_sent_ = false;
      for (Action& a : actions_)
        if (a.type == "pick" && (a.status == "RUNNING" || a.status == "INITIALIZING"))
          finish(a, false, "E-STOP", out);
      out.log.push_back("VDA 5050: E-STOP: the order holds until the motors are on again");
    }
  }
  runActions(s, out);
  drive(s, out);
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
