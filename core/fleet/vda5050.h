// A VDA 5050 (version 2.1) vehicle: the order and its updates, the actions, and the messages a
// vehicle publishes (state, visualization, connection, factsheet), as plain values and JSON text.
// No MQTT and no devices here: the agent carries the messages over the broker (agent/vda_link.h)
// and the commands this gives to the robot's own services.
//
// What it does, from the standard's text (../shared/vda5050/VDA5050_EN.md):
// - orders (6.6): nodes and edges, the base (released) and the horizon; the first node of a new
//   order must be trivially reachable (the vehicle stands within its deviation range); an update
//   (same orderId, higher orderUpdateId) is stitched onto the decision point, or onto lastNodeId
//   once the base is done; an update with a lower orderUpdateId is refused ("orderUpdateError"),
//   the same one ignored; a malformed order is refused ("validationError"), one the vehicle
//   cannot carry out ("orderError": an action it lacks, a trajectory, another map). Refusal
//   warnings stay until an order is accepted.
// - traversal (6.10.2): a node counts as traversed when navigation reaches it, or when the
//   vehicle passes within its allowedDeviationXY; its actions then start, its nodeState and the
//   edge before it go, and lastNodeId/lastNodeSequenceId follow. The vehicle never drives onto
//   an edge that is not released: it stands at the decision point until the base grows.
// - actions (6.8, 6.11, 6.12): node actions pick (the wall-target grasp) and drop (lower and
//   open the gripper); instant actions cancelOrder, startPause, stopPause, initPosition,
//   stateRequest, factsheetRequest. Blocking types: a SOFT or HARD action holds the vehicle
//   still until it ends; a HARD one also waits for the others and makes them wait.
// - safety: a latched E-STOP (from any console) drives nothing and shows as safetyState.eStop
//   REMOTE; the order is kept, and the vehicle goes on once the motors are enabled again.
#pragma once

#include <cstdint>
#include <deque>
#include <map>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "plan/navigator.h"
#include "servo/gripper_request.h"
#include "servo/mission.h"

namespace waymark::fleet {

/// The protocol version this vehicle speaks (the header's "version").
inline constexpr const char* kVdaVersion = "2.1.0";
/// What an order may hold (the factsheet's protocolLimits say the same); past them it is a
/// validationError.
inline constexpr size_t kMaxOrderNodes = 1000, kMaxElementActions = 16, kMaxIdLen = 128;
/// A node position past this (m) from the map's origin is on no map of a building.
inline constexpr double kMaxCoordinateM = 1e4;

/// Who the vehicle is on the broker: {interfaceName}/v2/{manufacturer}/{serialNumber}/{topic}.
struct VdaIdentity {
  std::string interface_name = "uagv", manufacturer = "waymark", serial_number = "wm-0001";
  std::string topic(const std::string& name) const;
};
/// "" when `s` may stand in a topic level (6.3: A-Z a-z 0-9 _ . : -), else why not.
std::string checkTopicLevel(const std::string& what, const std::string& s);
/// The header's timestamp: ISO 8601, UTC, milliseconds ("2026-12-25T03:40:03.120Z").
std::string vdaTimestamp(int64_t unix_ms);

/// What the vehicle senses now (the agent reads it from the console's services each tick).
struct VehicleSense {
  double t = 0;                                 // steady seconds
  bool pose_valid = false;                      // the ceiling codes placed it (else odometry only)
  double x = 0, y = 0, theta = 0, sigma_m = 1;  // map frame, m and rad; σ of the position
  double v = 0, w = 0;                          // measured velocities
  bool link_ok = false, estop_latched = false, teleop_held = false;
  plan::NavState nav = plan::NavState::kIdle;
  bool mission_active = false;
  servo::MissionState mission_state = servo::MissionState::kIdle;
  std::string mission_reason;
  bool gripper_present = false, paddles_open = false, lift_down = false;
  double battery_v = 0;
};

/// What the vehicle asks of the robot after a tick or a message.
struct VehicleCommands {
  std::optional<double> goal_x, goal_y, goal_yaw;  // drive there (navigation)
  bool stop = false;                               // cancel navigation
  std::string stop_why;
  bool start_pick = false;  // the wall-target mission
  bool end_pick = false;    // end the mission (the grasp is done, or the order was cancelled)
  std::string end_pick_why;
  std::optional<bool> pause_mission;
  std::vector<servo::GripperRequest> gripper;
  bool state_due = false, factsheet_due = false;  // publish now
  std::vector<std::string> log;                   // for the agent's log
};

/// The robot's model, for the factsheet.
struct VehicleModel {
  std::string series = "p3dx-sh";
  double speed_max_mps = 0.75, accel_mps2 = 0.3, decel_mps2 = 0.6, rot_speed_max_radps = 1.7;
  double width_m = 0.425, length_m = 0.511, length_front_m = 0.21, height_m = 0.65;
  bool gripper = true;
};

class VdaVehicle {
 public:
  struct Config {
    VdaIdentity id;
    std::string map_id = "default";  // the landmark map's name: nodePosition.mapId
    /// A node counts as reached within this (m) when its allowedDeviationXY is 0 or absent; also
    /// how near the first node of a new order the vehicle must stand.
    double default_deviation_m = 0.3;
    double pick_timeout_s = 400, drop_timeout_s = 15;
    double nav_retry_s = 3;  // a navigation that failed is tried again after this
    double state_period_s = 30;
  };
  explicit VdaVehicle(Config c);

  /// An order message (the payload as it came off the broker).
  void onOrder(const std::string& payload, const VehicleSense& s, VehicleCommands& out);
  /// An instantActions message.
  void onInstantActions(const std::string& payload, const VehicleSense& s, VehicleCommands& out);
  /// A message refused before it was read (too large): a validationError naming the topic.
  void refuseMessage(const std::string& topic, const std::string& why, VehicleCommands& out);
  /// One control cycle: traversal, actions, driving.
  void tick(const VehicleSense& s, VehicleCommands& out);

  /// The messages, each with its topic's next headerId. state: every call makes one; the agent
  /// sends it when stateChanged() or stateDue().
  std::string state(const VehicleSense& s, int64_t unix_ms);
  std::string visualization(const VehicleSense& s, int64_t unix_ms);
  std::string connection(const std::string& connection_state, int64_t unix_ms);
  std::string factsheet(const VehicleModel& m, int64_t unix_ms);
  /// True when the state's content (not the position, velocity or battery) changed since the
  /// last state() or the state period passed.
  bool stateDue(const VehicleSense& s) const;

  // For tests and the log.
  const std::string& orderId() const { return order_id_; }
  const std::string& lastNodeId() const { return last_node_id_; }
  bool paused() const { return paused_; }
  size_t nodeStates() const { return nodes_.size(); }
  /// The action's status ("" when the vehicle holds no such action).
  std::string actionStatus(const std::string& action_id) const;

 private:
  struct Param {
    std::string key;
    std::string json;  // the value as JSON text
  };
  struct Action {
    std::string id, type, blocking, description;
    std::vector<Param> params;
    std::string status = "WAITING", result;
    bool instant = false;
    double started = 0;
    int substep = 0;
  };
  struct Node {
    std::string id, description;
    uint32_t seq = 0;
    bool released = false, has_position = false;
    double x = 0, y = 0, deviation = 0;
    std::optional<double> theta;
    std::string position_json;  // nodePosition as it came, for the state
    std::vector<std::string> actions;
  };
  struct Edge {
    std::string id, description, start, end;
    uint32_t seq = 0;
    bool released = false;
    std::vector<std::string> actions;
  };
  struct Error {
    std::string type, level, description;
    std::vector<std::pair<std::string, std::string>> refs;
    bool order_scope = true;  // cleared when an order is accepted
  };
  struct Order {
    std::string id;
    uint32_t update_id = 0;
    std::vector<Node> nodes;
    std::vector<Edge> edges;
    std::vector<Action> actions;
  };

  struct OrderReader;
  /// "" when the header's serialNumber and manufacturer (where given) are this vehicle's.
  std::string addressee(const nlohmann::json& j) const;
  /// Parses and checks an order; false (with the error's type, text and refs) when it fails.
  bool parseOrder(const std::string& payload, Order& o, Error& err) const;
  void accept(Order o, bool stitch, const VehicleSense& s, VehicleCommands& out);
  void refuse(Error e, VehicleCommands& out);
  void traverse(const Node& n, VehicleCommands& out);
  void startInstant(Action a, const VehicleSense& s, VehicleCommands& out);
  void runActions(const VehicleSense& s, VehicleCommands& out);
  void advance(Action& a, const VehicleSense& s, VehicleCommands& out);
  void finish(Action& a, bool ok, const std::string& result, VehicleCommands& out);
  void drive(const VehicleSense& s, VehicleCommands& out);
  void cancelOrder(Action& a, const VehicleSense& s, VehicleCommands& out);
  bool executing() const;
  bool blocked() const;  // a SOFT or HARD action holds the vehicle
  Action* find(const std::string& id);
  void setError(Error e);
  void clearErrors(const std::string& type);
  std::string body() const;  // the state's content, for stateDue()
  uint32_t nextHeader(const std::string& topic) { return header_ids_[topic]++; }
  std::string header(const std::string& topic, int64_t unix_ms);

  Config cfg_;
  std::map<std::string, uint32_t> header_ids_;
  std::string order_id_;
  uint32_t order_update_id_ = 0;
  std::string last_node_id_;
  uint32_t last_node_seq_ = 0;
  std::deque<Node> nodes_;            // still to traverse, in order (the first is the next)
  std::deque<Edge> edges_;            // still to traverse
  std::vector<Action> actions_;       // the order's and the instant actions', until the next order
  std::vector<std::string> running_;  // node actions triggered and not yet ended, in order
  std::vector<Error> errors_;
  bool paused_ = false;
  bool cancelling_ = false;
  std::string cancel_id_;
  bool goal_sent_ = false;
  bool nav_started_ = false;  // navigation was seen under way since the goal went out
  double goal_sent_t_ = 0;
  double nav_failed_at_ = -1;
  std::optional<std::string> load_;  // what the vehicle holds (pick's object)
  std::string last_body_;
  double last_state_t_ = -1e9;
  bool estop_ = false;
  /// `driving` as the state says it: moving now, or still for less than kStillS.
  static constexpr double kStillS = 0.3;
  bool driving_ = false;
  double still_since_ = -1;
};

}  // namespace waymark::fleet
