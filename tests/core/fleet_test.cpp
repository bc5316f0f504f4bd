// The VDA 5050 vehicle's order logic (core/fleet) against a robot simulated here in a few lines:
// it moves to the goal it was given at a fixed speed. The messages themselves are checked
// against the standard's schemas by an independent master (tests/interop/vda5050/master.py).
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "fleet/vda5050.h"
#include "map/map_scene.h"

using namespace waymark;
using nlohmann::json;

namespace {

struct Robot {
  fleet::VehicleSense s;
  std::optional<std::pair<double, double>> goal;
  Robot() {
    s.pose_valid = true;
    s.link_ok = true;
    s.x = 1;
    s.y = 1;
    s.sigma_m = 0.01;
    s.battery_v = 12.5;
    s.gripper_present = true;
  }
  /// Carries the commands out, then moves 0.1 s at 0.5 m/s towards the goal.
  void step(const fleet::VehicleCommands& c) {
    if (c.stop) {
      goal.reset();
      s.nav = plan::NavState::kStopped;
    }
    if (c.goal_x) {
      goal = {{*c.goal_x, *c.goal_y}};
      s.nav = plan::NavState::kActive;
    }
    s.t += 0.1;
    s.v = 0;
    if (goal && !s.estop_latched) {
      const double dx = goal->first - s.x, dy = goal->second - s.y, d = std::hypot(dx, dy);
      if (d < 0.05) {
        s.nav = plan::NavState::kReached;
        goal.reset();
      } else {
        const double k = std::min(0.05, d) / d;
        s.x += dx * k;
        s.y += dy * k;
        s.v = 0.5;
      }
    }
  }
};

json header() {
  return {{"headerId", 1},
          {"timestamp", "2026-12-25T00:00:00.00Z"},
          {"version", "2.1.0"},
          {"manufacturer", "waymark"},
          {"serialNumber", "wm-0001"}};
}

json node(const std::string& id, int seq, double x, double y, bool released,
          json actions = json::array()) {
  return {{"nodeId", id},
          {"sequenceId", seq},
          {"released", released},
          {"nodePosition", {{"x", x}, {"y", y}, {"mapId", "default"}}},
          {"actions", actions}};
}

std::string order(const std::string& id, int update, const std::vector<json>& nodes) {
  json o = header();
  o["orderId"] = id;
  o["orderUpdateId"] = update;
  o["nodes"] = nodes;
  o["edges"] = json::array();
  for (size_t i = 0; i + 1 < nodes.size(); ++i)
    o["edges"].push_back({{"edgeId", "e" + std::to_string(i)},
                          {"sequenceId", nodes[i]["sequenceId"].get<int>() + 1},
                          {"released", nodes[i + 1]["released"]},
                          {"startNodeId", nodes[i]["nodeId"]},
                          {"endNodeId", nodes[i + 1]["nodeId"]},
                          {"actions", json::array()}});
  return o.dump();
}

std::string instant(const std::string& type, const std::string& id) {
  json m = header();
  m["actions"] = {{{"actionType", type}, {"actionId", id}, {"blockingType", "NONE"}}};
  return m.dump();
}

json stateOf(fleet::VdaVehicle& v, const Robot& r) {
  return json::parse(v.state(r.s, 0));
}

bool hasError(const json& st, const std::string& type) {
  for (const json& e : st["errors"])
    if (e["errorType"] == type) return true;
  return false;
}

/// Ticks until pred holds (at most n ticks); true when it did.
template <class F>
bool run(fleet::VdaVehicle& v, Robot& r, F pred, int n = 2000) {
  for (int i = 0; i < n; ++i) {
    fleet::VehicleCommands c;
    v.tick(r.s, c);
    r.step(c);
    if (pred()) return true;
  }
  return false;
}

}  // namespace

TEST(VdaVehicle, DrivesTheBaseAndStopsAtTheDecisionPointUntilAnUpdateStitchesOn) {
  fleet::VdaVehicle v({});
  Robot r;
  fleet::VehicleCommands c;
  v.onOrder(order("o1", 0,
                  {node("a", 0, 1, 1, true), node("b", 2, 2, 1, true), node("c", 4, 3, 1, false)}),
            r.s, c);
  r.step(c);
  EXPECT_EQ(v.orderId(), "o1");
  EXPECT_EQ(v.lastNodeId(), "a");
  ASSERT_TRUE(run(v, r, [&] { return v.lastNodeId() == "b"; }));
  // The horizon is not driven: the vehicle stands at b.
  run(
      v, r, [] { return false; }, 100);
  EXPECT_NEAR(r.s.x, 2, 0.06);
  EXPECT_EQ(v.nodeStates(), 1u);
  // An update that does not start at the decision point is refused; one that does is stitched.
  c = {};
  v.onOrder(order("o1", 1, {node("a", 0, 1, 1, true), node("c", 2, 3, 1, true)}), r.s, c);
  EXPECT_TRUE(hasError(stateOf(v, r), "orderUpdateError"));
  c = {};
  v.onOrder(order("o1", 1, {node("b", 2, 2, 1, true), node("c", 4, 3, 1, true)}), r.s, c);
  EXPECT_FALSE(hasError(stateOf(v, r), "orderUpdateError"));
  r.step(c);
  ASSERT_TRUE(run(v, r, [&] { return v.lastNodeId() == "c"; }));
  EXPECT_EQ(v.nodeStates(), 0u);
  const json st = stateOf(v, r);
  EXPECT_EQ(st["lastNodeSequenceId"], 4);
  EXPECT_TRUE(st["edgeStates"].empty());
}

TEST(VdaVehicle, RefusesMalformedOrdersAndOnesItCannotCarryOut) {
  fleet::VdaVehicle v({});
  Robot r;
  fleet::VehicleCommands c;
  v.onOrder("{not json", r.s, c);
  EXPECT_TRUE(hasError(stateOf(v, r), "validationError"));
  json bad = json::parse(order("o", 0, {node("a", 0, 1, 1, true), node("b", 2, 2, 1, true)}));
  bad["edges"] = json::array();
  v.onOrder(bad.dump(), r.s, c);
  EXPECT_TRUE(hasError(stateOf(v, r), "validationError"));
  v.onOrder(
      order(
          "o", 0,
          {node("a", 0, 1, 1, true),
           node("b", 2, 2, 1, true,
                {{{"actionType", "startCharging"}, {"actionId", "x"}, {"blockingType", "HARD"}}})}),
      r.s, c);
  EXPECT_TRUE(hasError(stateOf(v, r), "orderError"));
  // Not where the vehicle stands.
  v.onOrder(order("o", 0, {node("a", 0, 4, 4, true), node("b", 2, 2, 1, true)}), r.s, c);
  EXPECT_TRUE(hasError(stateOf(v, r), "noRouteError"));
  EXPECT_EQ(v.orderId(), "");
  // A good one clears the refusals.
  v.onOrder(order("o", 0, {node("a", 0, 1, 1, true), node("b", 2, 2, 1, true)}), r.s, c);
  EXPECT_EQ(v.orderId(), "o");
  EXPECT_TRUE(stateOf(v, r)["errors"].empty());
}

TEST(VdaVehicle, CancelOrderStopsMidEdgeAndASecondOneFails) {
  fleet::VdaVehicle v({});
  Robot r;
  fleet::VehicleCommands c;
  v.onOrder(order("o2", 0, {node("a", 0, 1, 1, true), node("b", 2, 4, 1, true)}), r.s, c);
  r.step(c);
  ASSERT_TRUE(run(v, r, [&] { return r.s.x > 2; }));
  c = {};
  v.onInstantActions(instant("cancelOrder", "k1"), r.s, c);
  EXPECT_TRUE(c.stop);
  EXPECT_EQ(v.actionStatus("k1"), "RUNNING");
  r.step(c);
  ASSERT_TRUE(run(
      v, r, [&] { return v.actionStatus("k1") == "FINISHED"; }, 50));
  EXPECT_LT(r.s.x, 3.9);
  EXPECT_EQ(v.nodeStates(), 0u);
  EXPECT_EQ(v.orderId(), "o2");  // kept (6.6.3)
  c = {};
  v.onInstantActions(instant("cancelOrder", "k2"), r.s, c);
  EXPECT_EQ(v.actionStatus("k2"), "FAILED");
  EXPECT_TRUE(hasError(stateOf(v, r), "noOrderToCancel"));
}

TEST(VdaVehicle, PauseHoldsTheVehicleAndEStopShowsInTheSafetyState) {
  fleet::VdaVehicle v({});
  Robot r;
  fleet::VehicleCommands c;
  v.onOrder(order("o", 0, {node("a", 0, 1, 1, true), node("b", 2, 4, 1, true)}), r.s, c);
  r.step(c);
  ASSERT_TRUE(run(v, r, [&] { return r.s.x > 1.5; }));
  c = {};
  v.onInstantActions(instant("startPause", "p1"), r.s, c);
  r.step(c);
  ASSERT_TRUE(run(
      v, r, [&] { return v.actionStatus("p1") == "FINISHED"; }, 50));
  const double x = r.s.x;
  run(
      v, r, [] { return false; }, 50);
  EXPECT_DOUBLE_EQ(r.s.x, x);
  EXPECT_TRUE(stateOf(v, r)["paused"]);
  c = {};
  v.onInstantActions(instant("stopPause", "p2"), r.s, c);
  r.step(c);
  ASSERT_TRUE(run(v, r, [&] { return r.s.x > x + 0.3; }));
  // The E-STOP: nothing drives, the state says so; after re-arming the order goes on.
  r.s.estop_latched = true;
  r.goal.reset();
  run(
      v, r, [] { return false; }, 20);
  EXPECT_EQ(stateOf(v, r)["safetyState"]["eStop"], "REMOTE");
  const double held = r.s.x;
  EXPECT_FALSE(r.goal);
  r.s.estop_latched = false;
  ASSERT_TRUE(run(v, r, [&] { return v.lastNodeId() == "b"; }));
  EXPECT_GT(r.s.x, held);
  EXPECT_EQ(stateOf(v, r)["safetyState"]["eStop"], "NONE");
}

TEST(VdaVehicle, APickHoldsTheVehicleUntilTheGraspIsDone) {
  fleet::VdaVehicle v({});
  Robot r;
  fleet::VehicleCommands c;
  const json pick = {{{"actionType", "pick"}, {"actionId", "pk"}, {"blockingType", "HARD"}}};
  v.onOrder(
      order("o", 0,
            {node("a", 0, 1, 1, true), node("b", 2, 2, 1, true, pick), node("c", 4, 3, 1, true)}),
      r.s, c);
  r.step(c);
  bool started = false;
  for (int i = 0; i < 1000 && !started; ++i) {
    c = {};
    v.tick(r.s, c);
    started = c.start_pick;
    r.step(c);
  }
  ASSERT_TRUE(started);
  EXPECT_EQ(v.lastNodeId(), "b");
  r.s.mission_active = true;
  r.s.mission_state = servo::MissionState::kApproach;
  run(
      v, r, [] { return false; }, 30);
  EXPECT_EQ(v.actionStatus("pk"), "RUNNING");
  EXPECT_EQ(v.lastNodeId(), "b");
  EXPECT_NEAR(r.s.x, 2, 0.06);  // HARD: no driving
  r.s.mission_state = servo::MissionState::kAct;
  c = {};
  v.tick(r.s, c);
  EXPECT_TRUE(c.end_pick);
  EXPECT_EQ(v.actionStatus("pk"), "FINISHED");
  r.s.mission_active = false;
  r.step(c);
  ASSERT_TRUE(run(v, r, [&] { return v.lastNodeId() == "c"; }));
  EXPECT_EQ(stateOf(v, r)["loads"].size(), 1u);
}

TEST(VdaVehicle, ANewOrderIsNotTakenAsReachedByTheLastOrdersArrival) {
  // The agent reads the robot once a cycle, then handles messages and ticks on that reading:
  // navigation still says "reached" (the last order's end) when the new order's goal goes out.
  fleet::VdaVehicle v({});
  Robot r;
  fleet::VehicleCommands c;
  v.onOrder(order("o1", 0, {node("a", 0, 1, 1, true), node("b", 2, 2, 1, true)}), r.s, c);
  v.tick(r.s, c);
  r.step(c);
  ASSERT_TRUE(run(v, r, [&] { return v.lastNodeId() == "b"; }));
  run(
      v, r, [] { return false; }, 5);
  ASSERT_EQ(r.s.nav, plan::NavState::kReached);
  c = {};
  v.onOrder(order("o2", 0,
                  {node("m0", 0, r.s.x, r.s.y, true), node("m1", 2, 3, 1, true),
                   node("m2", 4, 3, 2, true)}),
            r.s, c);
  v.tick(r.s, c);
  EXPECT_EQ(v.lastNodeId(), "m0");
  EXPECT_EQ(v.nodeStates(), 2u);
  r.step(c);
  ASSERT_TRUE(run(v, r, [&] { return r.s.x > 2.5; }));
  c = {};
  v.onInstantActions(instant("cancelOrder", "k"), r.s, c);
  EXPECT_EQ(v.actionStatus("k"), "RUNNING");
}

TEST(VdaVehicle, ANodeNavigationCannotReachIsAnErrorAndIsTriedAgain) {
  fleet::VdaVehicle v({});
  Robot r;
  fleet::VehicleCommands c;
  v.onOrder(order("o", 0, {node("a", 0, 1, 1, true), node("b", 2, 2.5, 3.3, true)}), r.s, c);
  // Navigation fails at once, before the vehicle's next reading (a goal inside an obstacle).
  int goals = 0;
  for (int i = 0; i < 60; ++i) {
    goals += c.goal_x.has_value();
    if (c.goal_x) r.s.nav = plan::NavState::kFailed;
    c = {};
    r.s.t += 0.1;
    v.tick(r.s, c);
  }
  EXPECT_TRUE(hasError(stateOf(v, r), "navigationError"));
  EXPECT_GE(goals, 2);  // tried again (every 3 s)
  EXPECT_EQ(v.lastNodeId(), "a");
}

TEST(VdaVehicle, DrivingStartingAndStoppingEachPublishAState) {
  fleet::VdaVehicle v({});
  Robot r;
  fleet::VehicleCommands c;
  v.onOrder(order("o", 0, {node("a", 0, 1, 1, true), node("b", 2, 2, 1, true)}), r.s, c);
  v.state(r.s, 0);
  r.step(c);
  c = {};
  v.tick(r.s, c);
  r.step(c);
  c = {};
  v.tick(r.s, c);  // moving now
  EXPECT_TRUE(v.stateDue(r.s));
  EXPECT_TRUE(stateOf(v, r)["driving"]);
  ASSERT_TRUE(run(v, r, [&] { return v.lastNodeId() == "b"; }));
  v.state(r.s, 0);
  ASSERT_TRUE(run(
      v, r, [&] { return v.stateDue(r.s); }, 10));
  EXPECT_FALSE(stateOf(v, r)["driving"]);
}

TEST(VdaVehicle, OrdersPastTheFactsheetsLimitsOrForAnotherVehicleAreRefused) {
  Robot r;
  auto refused = [&](const std::string& o) {
    fleet::VdaVehicle v({});
    fleet::VehicleCommands c;
    v.onOrder(o, r.s, c);
    return v.orderId().empty() && hasError(stateOf(v, r), "validationError");
  };
  std::vector<json> many{node("a", 0, 1, 1, true)};
  for (int i = 1; i <= 1000; ++i) many.push_back(node("n" + std::to_string(i), 2 * i, 1, 1, true));
  EXPECT_TRUE(refused(order("o", 0, many)));
  EXPECT_TRUE(refused(order("o", 0, {node("a", 0, 1, 1, true), node("", 2, 2, 1, true)})));
  EXPECT_TRUE(refused(
      order("o", 0, {node("a", 0, 1, 1, true), node(std::string(300, 'x'), 2, 2, 1, true)})));
  EXPECT_TRUE(refused(order("o", 0, {node("a", 0, 1, 1, true), node("b", 2, 1e308, 1, true)})));
  const json twice = {{{"actionType", "drop"}, {"actionId", "d"}, {"blockingType", "HARD"}},
                      {{"actionType", "drop"}, {"actionId", "d"}, {"blockingType", "HARD"}}};
  EXPECT_TRUE(refused(order("o", 0, {node("a", 0, 1, 1, true), node("b", 2, 2, 1, true, twice)})));
  json other = json::parse(order("o", 0, {node("a", 0, 1, 1, true), node("b", 2, 2, 1, true)}));
  other["serialNumber"] = "other-sn";
  EXPECT_TRUE(refused(other.dump()));
  // The same message to this vehicle is taken.
  other["serialNumber"] = "wm-0001";
  EXPECT_FALSE(refused(other.dump()));
}

TEST(VdaVehicle, AnInstantActionsWarningEndsWithTheNextGoodMessage) {
  fleet::VdaVehicle v({});
  Robot r;
  fleet::VehicleCommands c;
  v.onInstantActions(instant("fooBarAction", "f"), r.s, c);
  EXPECT_TRUE(hasError(stateOf(v, r), "instantActionError"));
  v.onInstantActions(instant("stateRequest", "s"), r.s, c);
  EXPECT_FALSE(hasError(stateOf(v, r), "instantActionError"));
}

TEST(NearestFree, AClickInAnObstacleMovesToTheNearestFreeCellClearOfIt) {
  map::MapScene m;
  m.resolution_m = 0.05;
  m.grid_origin = {0, 0};
  m.grid = cv::Mat(100, 100, CV_8U, cv::Scalar(0));         // 5 m × 5 m, all free
  m.grid(cv::Rect(40, 40, 20, 20)).setTo(cv::Scalar(254));  // a box 2–3 m
  // Free and clear: the point itself.
  auto p = map::nearestFree(m, {1.0, 1.0}, 0.3, 1.0);
  ASSERT_TRUE(p);
  EXPECT_DOUBLE_EQ(p->x, 1.0);
  // Inside the box: moved out, 0.3 m clear of it, the nearest side (x = 2.05 is 0.05 m in).
  p = map::nearestFree(m, {2.05, 2.5}, 0.3, 1.0);
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->x, 2.0 - 0.3, 0.06);
  EXPECT_NEAR(p->y, 2.5, 0.06);
  // In the middle of a 1 m box with a 0.2 m search: nothing near.
  EXPECT_FALSE(map::nearestFree(m, {2.5, 2.5}, 0.3, 0.2));
  // A box seen from one corner only (its far side unknown): a click inside it goes out on the
  // side seen free, not into the unknown inside that is clear of the faces seen.
  map::MapScene seen = m;
  seen.grid(cv::Rect(40, 40, 20, 20)).setTo(cv::Scalar(255));
  seen.grid(cv::Rect(40, 40, 1, 20)).setTo(cv::Scalar(254));  // its left face, x = 2.0
  seen.grid(cv::Rect(40, 40, 20, 1)).setTo(cv::Scalar(254));  // its lower face, y = 2.0
  p = map::nearestFree(seen, {2.3, 2.5}, 0.3, 1.0);
  ASSERT_TRUE(p);
  EXPECT_FALSE(p->x > 2.0 && p->x < 3.0 && p->y > 2.0 && p->y < 3.0)
      << "(" << p->x << ", " << p->y << ") is inside the box";
  // Unknown space is clear (one robot's map is not the building's); off the grid, likewise.
  m.grid(cv::Rect(0, 80, 100, 20)).setTo(cv::Scalar(255));
  p = map::nearestFree(m, {1.0, 4.5}, 0.3, 0.3);
  ASSERT_TRUE(p);
  EXPECT_DOUBLE_EQ(p->y, 4.5);
  p = map::nearestFree(m, {9.0, 9.0}, 0.3, 1.0);
  ASSERT_TRUE(p);
  EXPECT_DOUBLE_EQ(p->x, 9.0);
}
