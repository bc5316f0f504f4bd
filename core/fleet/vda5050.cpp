#include "fleet/vda5050.h"

#include "common/parse.h"
#include "fleet/vda5050_internal.h"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <nlohmann/json.hpp>

namespace waymark::fleet {

using detail::among;
using detail::kPi;
using detail::kSupportedInstantActions;
using detail::need;
using detail::optNumber;
using detail::still;
using detail::terminal;
using detail::wrapAngle;
using nlohmann::json;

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

VdaVehicle::VdaVehicle(Config c) : cfg_(std::move(c)) {}

// --- Orders ---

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

}  // namespace waymark::fleet
