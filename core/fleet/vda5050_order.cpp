// The VDA 5050 vehicle's reading of an order: its fields, its nodes, edges and actions, and the
// standard's rules for them (6.6). What it then does with one is vda5050.cpp.
#include <nlohmann/json.hpp>

#include "fleet/vda5050.h"
#include "fleet/vda5050_internal.h"

namespace waymark::fleet {

using nlohmann::json;
using namespace detail;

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

}  // namespace waymark::fleet
