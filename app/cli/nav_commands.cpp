// waymark-cli navigate / map / bench-nav: go-to-goal in the simulator with the laser-built map,
// Dijkstra and DWA; the navigation benchmark over random cluttered worlds.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>
#include <queue>
#include <random>
#include <sstream>

#include <sys/stat.h>

#include <opencv2/imgproc.hpp>

#include "cli/cli_common.h"
#include "cli/commands.h"
#include "cli/sim_mission.h"
#include "common/json.h"
#include "plan/navigator.h"
#include "sim/scip_server.h"
#include "sim/sim_nav.h"
#include "sim/simulation.h"

namespace waymark::cli {
namespace {

using sim::kFootprintPadding;

// The world rasterised on a 5 cm grid: a cell is blocked within `inflate` of a wall or obstacle.
struct Raster {
  Raster(const sim::World& w, double inflate) : origin(w.bounds.x, w.bounds.y) {
    const int cols = static_cast<int>(std::ceil(w.bounds.width / res));
    const int rows = static_cast<int>(std::ceil(w.bounds.height / res));
    blocked.create(rows, cols, CV_8U);
    for (int y = 0; y < rows; ++y)
      for (int x = 0; x < cols; ++x)
        blocked.at<uint8_t>(y, x) =
            sim::worldClearance(w, origin + cv::Point2d((x + 0.5) * res, (y + 0.5) * res)) <=
                    inflate
                ? 255
                : 0;
  }
  cv::Point cell(cv::Point2d p) const {
    return {static_cast<int>((p.x - origin.x) / res), static_cast<int>((p.y - origin.y) / res)};
  }
  double shortest(cv::Point2d a, cv::Point2d b) const;

  static constexpr double res = 0.05;
  cv::Point2d origin;
  cv::Mat blocked;
};

// Shortest collision-free path length on the raster, or −1: 8-connected Dijkstra, then the cell
// path pulled tight by line-of-sight shortcuts (an octile grid path is up to 8 % too long).
double Raster::shortest(cv::Point2d a, cv::Point2d b) const {
  const cv::Point s = cell(a), g = cell(b);
  const int w = blocked.cols, h = blocked.rows;
  std::vector<double> d(static_cast<size_t>(w) * h, 1e18);
  std::vector<int> parent(d.size(), -1);
  using It = std::pair<double, int>;
  std::priority_queue<It, std::vector<It>, std::greater<It>> q;
  auto ok = [&](int x, int y) {
    return x >= 0 && y >= 0 && x < w && y < h && !blocked.at<uint8_t>(y, x);
  };
  if (!ok(s.x, s.y) || !ok(g.x, g.y)) return -1;
  const int si = s.y * w + s.x, gi = g.y * w + g.x;
  d[si] = 0;
  q.push({0, si});
  while (!q.empty()) {
    auto [c, i] = q.top();
    q.pop();
    if (c > d[i]) continue;
    if (i == gi) break;
    const int x = i % w, y = i / w;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if ((!dx && !dy) || !ok(x + dx, y + dy)) continue;
        const double nc = c + ((dx && dy) ? M_SQRT2 : 1.0);
        const int j = (y + dy) * w + x + dx;
        if (nc < d[j]) {
          d[j] = nc;
          parent[j] = i;
          q.push({nc, j});
        }
      }
  }
  if (d[gi] > 1e17) return -1;
  std::vector<cv::Point2d> cells;
  for (int i = gi; i >= 0; i = parent[i]) cells.push_back({i % w + 0.5, i / w + 0.5});
  auto visible = [&](cv::Point2d a, cv::Point2d b) {
    const int n = std::max(1, static_cast<int>(cv::norm(b - a) * 4));
    for (int k = 0; k <= n; ++k) {
      const cv::Point2d p = a + (b - a) * (static_cast<double>(k) / n);
      if (!ok(static_cast<int>(p.x), static_cast<int>(p.y))) return false;
    }
    return true;
  };
  double len = 0;
  for (size_t i = 0; i + 1 < cells.size();) {
    size_t j = i + 1;
    while (j + 1 < cells.size() && visible(cells[i], cells[j + 1])) ++j;
    len += cv::norm(cells[j] - cells[i]);
    i = j;
  }
  return len * res;
}

/// The paper's corridor test: a box appears on the planned path, halfway along, after planning.
/// Only a box that leaves the goal reachable (the benchmark measures avoidance, not dead ends),
/// and not within 0.8 m of the goal or the robot.
void dropBoxOnPath(const plan::PlanResult& plan, cv::Point2d goal, cv::Point2d robot,
                   double robot_radius_m, sim::World& live) {
  const auto& path = plan.path;
  double along = 0;
  const double half = plan.length_m * 0.5;
  for (size_t i = 1; i < path.size(); ++i) {
    const double seg = cv::norm(path[i] - path[i - 1]);
    if (along + seg < half) {
      along += seg;
      continue;
    }
    const cv::Point2d b = path[i - 1] + (path[i] - path[i - 1]) * ((half - along) / seg);
    if (cv::norm(b - goal) <= 0.8 || cv::norm(b - robot) <= 0.8) return;
    sim::World trial = live;
    trial.obstacles.push_back({{{b.x - 0.2, b.y - 0.2},
                                {b.x + 0.2, b.y - 0.2},
                                {b.x + 0.2, b.y + 0.2},
                                {b.x - 0.2, b.y + 0.2}},
                               true});
    const Raster r(trial, robot_radius_m + kFootprintPadding + Raster::res);
    if (r.shortest(robot, goal) > 0) live = trial;
    return;
  }
}

}  // namespace

MissionResult runMission(sim::World world, cv::Point2d start, double start_yaw, cv::Point2d goal,
                         std::optional<double> goal_yaw, const MissionOptions& o) {
  MissionResult r;
  world.robot.x = start.x;
  world.robot.y = start.y;
  world.robot.yaw_deg = start_yaw * 180 / M_PI;
  sim::Simulation sim(world);
  sim::SimRobot& robot = sim.robot();
  robot.enable(true);
  plan::Navigator nav(sim::navigatorParamsFor(world), world.bounds);
  nav.setGoal(goal, goal_yaw);
  std::mt19937_64 rng(o.seed);
  const double dt = 0.01;
  bool dropped = !o.drop_box;
  sim::World* live = const_cast<sim::World*>(&sim.world());
  size_t next_goal = 0;
  cv::Point2d last(start);
  int ticks = 0;
  for (double t = 0; t < o.timeout_s; t += dt, ++ticks) {
    const sim::Pose2 q = robot.truePose();
    const map::Scan* scan = nullptr;
    map::Scan taken;
    if (ticks % 10 == 0) {
      taken = sim::simulatedScan(*live, q, &rng);
      scan = &taken;
      nav.addScan(taken, sim::laserPose(*live, q));
      const plan::NavCommand cmd = nav.update(t, {q.x, q.y, q.th}, robot.v(), robot.w());
      if (!dropped && nav.lastPlan().path.size() >= 2 && nav.lastPlan().length_m > 1.5) {
        dropBoxOnPath(nav.lastPlan(), goal, {q.x, q.y}, world.robot.radius_m, *live);
        dropped = true;
      }
      if (cmd.state == plan::NavState::kReached) {
        if (next_goal < o.then.size()) {
          goal = o.then[next_goal++];
          nav.setGoal(goal);
          continue;
        }
        r.reached = true;
        r.outcome = "reached";
        r.time_s = t;
        break;
      }
      if (cmd.state == plan::NavState::kFailed) {
        r.outcome = "failed: " + cmd.reason;
        r.time_s = t;
        break;
      }
      robot.setVelocity(cmd.v);
      robot.setRotVelocity(cmd.w);
    }
    if (o.on_step && !o.on_step(t, sim, nav, scan)) {
      r.outcome = "stopped";
      r.time_s = t;
      break;
    }
    sim.step(dt);
    const sim::Pose2 n = robot.truePose();
    r.travelled_m += cv::norm(cv::Point2d(n.x, n.y) - last);
    last = {n.x, n.y};
    r.min_clearance_m =
        std::min(r.min_clearance_m, sim::worldClearance(*live, last) - world.robot.radius_m);
  }
  if (r.outcome.empty()) {
    r.outcome = "timeout";
    r.time_s = o.timeout_s;
  }
  r.collisions = robot.collisions();
  r.plan_ms = nav.planTimesMs();
  r.dwa_ms = nav.dwaTimesMs();
  // Map agreement over the cells the laser observed.
  const map::OccupancyGrid& g = nav.grid();
  long agree = 0;
  for (int y = 0; y < g.height(); ++y)
    for (int x = 0; x < g.width(); ++x) {
      const map::CellState st = g.state(x, y);
      if (st == map::CellState::kUnknown) continue;
      const bool truth = sim::worldClearance(*live, g.centreOf({x, y})) <= g.resolution() * 0.75;
      agree += (st == map::CellState::kOccupied) == truth;
      ++r.observed_cells;
    }
  r.map_agreement = r.observed_cells ? static_cast<double>(agree) / r.observed_cells : 0;
  if (!o.save_map.empty()) {
    const Status st = g.save(o.save_map);
    if (!st) r.outcome += " (map not saved: " + st.text() + ")";
  }
  return r;
}

std::vector<cv::Point2d> lawnmowerRoute(const sim::World& world, double step) {
  std::vector<cv::Point2d> route;
  const cv::Rect2d b = world.bounds;
  int row = 0;
  for (double y = b.y + 0.8; y < b.y + b.height - 0.6; y += step, ++row)
    for (int i = 0; i < 2; ++i) {
      const double x = (row % 2 == 0) == (i == 0) ? b.x + 0.8 : b.x + b.width - 0.8;
      cv::Point2d p(x, y);
      // 0.6 m from walls and obstacles (to the millimetre: a lane 0.6 m from a wall is kept).
      for (int k = 0; k < 20 && sim::worldClearance(world, p) < 0.599; ++k)
        p.x += (x < b.x + b.width / 2 ? 0.1 : -0.1);
      if (sim::worldClearance(world, p) >= 0.599) route.push_back(p);
    }
  return route;
}

namespace {

// A random cluttered room: 8 × 8 m, boxes of 0.3–0.8 m.
sim::World clutteredWorld(std::mt19937_64& rng) {
  sim::World w = sim::defaultWorld();
  w.name = "cluttered";
  w.bounds = {-0.5, -0.5, 9.0, 9.0};
  w.walls = {{{{0, 0}, {8, 0}, {8, 8}, {0, 8}}, true}};
  w.obstacles.clear();
  w.targets.clear();
  std::uniform_real_distribution<double> u(0.8, 7.2), sz(0.3, 0.8), yaw(0, M_PI);
  for (int i = 0; i < 10; ++i) {
    const double cx = u(rng), cy = u(rng), a = sz(rng), b = sz(rng), t = yaw(rng);
    sim::Polygon p;
    for (auto [dx, dy] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}})
      p.points.push_back({cx + std::cos(t) * dx * a / 2 - std::sin(t) * dy * b / 2,
                          cy + std::sin(t) * dx * a / 2 + std::cos(t) * dy * b / 2});
    w.obstacles.push_back(p);
  }
  return w;
}

bool parsePoint(const std::string& s, double& x, double& y, std::optional<double>& yaw) {
  double v[3];
  const int n = std::sscanf(s.c_str(), "%lf,%lf,%lf", &v[0], &v[1], &v[2]);
  if (n < 2) return false;
  x = v[0];
  y = v[1];
  if (n == 3) yaw = v[2] * M_PI / 180;
  return std::isfinite(x) && std::isfinite(y);
}

}  // namespace

int runNavigate(int argc, char** argv, int first) {
  Args a(argc, argv, first);
  std::string world_path, goal_s, drop;
  bool json = false;
  while (!a.done() && a.error.empty()) {
    if (a.option("--world", &world_path) || a.option("--goal", &goal_s)) continue;
    if (a.flag("--json", json)) continue;
    if (a.option("--drop-box")) {
      drop = "1";
      continue;
    }
    a.error = "unknown argument " + a.peek();
  }
  sim::World world = sim::defaultWorld();
  double gx = 0, gy = 0;
  std::optional<double> gyaw;
  if (a.error.empty() && !parsePoint(goal_s, gx, gy, gyaw))
    a.error = "--goal X,Y[,YAW_DEG] is required";
  loadWorldOption(a, world_path, world);
  if (a.error.empty() && !world.bounds.contains({gx, gy}))
    a.error = "the goal lies outside the world's bounds";
  if (!a.error.empty()) {
    std::cerr << "waymark-cli navigate: " << a.error << "\n";
    return kExitUsage;
  }
  MissionOptions o;
  o.drop_box = !drop.empty();
  const MissionResult r = runMission(world, {world.robot.x, world.robot.y},
                                     world.robot.yaw_deg * M_PI / 180, {gx, gy}, gyaw, o);
  if (json) {
    std::printf(
        "{\"outcome\": %s, \"reached\": %s, \"time_s\": %s, \"path_length_m\": %s, "
        "\"min_clearance_m\": %s, \"collisions\": %d}\n",
        jsonString(r.outcome).c_str(), r.reached ? "true" : "false",
        jsonNumber(r.time_s, 2).c_str(), jsonNumber(r.travelled_m, 3).c_str(),
        jsonNumber(r.min_clearance_m, 3).c_str(), r.collisions);
  } else {
    std::printf("%s after %.1f s: travelled %.2f m, minimum clearance %.3f m, %d collision(s)\n",
                r.outcome.c_str(), r.time_s, r.travelled_m, r.min_clearance_m, r.collisions);
  }
  return r.reached ? kExitOk : kExitSomeFailed;
}

int runMap(int argc, char** argv, int first) {
  Args a(argc, argv, first);
  std::string world_path, out;
  while (!a.done() && a.error.empty()) {
    if (a.option("--world", &world_path) || a.option("--out", &out)) continue;
    a.error = "unknown argument " + a.peek();
  }
  sim::World world = sim::defaultWorld();
  if (a.error.empty() && out.empty()) a.error = "--out DIR is required";
  loadWorldOption(a, world_path, world);
  if (!a.error.empty()) {
    std::cerr << "waymark-cli map: " << a.error << "\n";
    return kExitUsage;
  }
  ::mkdir(out.c_str(), 0755);
  const std::vector<cv::Point2d> route = lawnmowerRoute(world);
  if (route.empty()) {
    std::cerr << "waymark-cli map: the world leaves no room for a route\n";
    return kExitSomeFailed;
  }
  MissionOptions o;
  o.then.assign(route.begin() + 1, route.end());
  o.save_map = out + "/map.yaml";
  o.timeout_s = 60.0 * static_cast<double>(route.size());
  const MissionResult r =
      runMission(world, {world.robot.x, world.robot.y}, world.robot.yaw_deg * M_PI / 180,
                 route.front(), std::nullopt, o);
  std::printf(
      "%s after %.1f s along %zu waypoints: travelled %.1f m, %d collision(s); map agreement "
      "%.2f %% over %ld observed cells; wrote %s/map.yaml and map.pgm\n",
      r.outcome.c_str(), r.time_s, route.size(), r.travelled_m, r.collisions, 100 * r.map_agreement,
      r.observed_cells, out.c_str());
  return r.reached ? kExitOk : kExitSomeFailed;
}

namespace {

/// Dijkstra's time on a 400 × 400 grid (20 × 20 m at 5 cm) with random clutter: 21
/// corner-to-corner plans, each crossing the whole grid.
std::vector<double> timeBigGridPlans(std::mt19937_64& rng) {
  std::vector<double> big_ms;
  map::OccupancyGrid grid(map::GridParams{}, {0, 0}, 400, 400);
  std::uniform_int_distribution<int> ux(0, 399);
  for (int i = 0; i < 300; ++i) {
    const int cx = ux(rng), cy = ux(rng);
    for (int y = cy; y < std::min(400, cy + 8); ++y)
      for (int x = cx; x < std::min(400, cx + 8); ++x) grid.setProbability(x, y, 0.95);
  }
  // Keep the corners free: every timed plan must cross the whole grid.
  for (int y = 0; y < 400; ++y)
    for (int x = 0; x < 400; ++x)
      if ((x < 30 && y < 30) || (x > 369 && y > 369)) grid.setProbability(x, y, 0.05);
  map::Costmap cm;
  cm.setStatic(grid, map::CostmapParams{});
  cm.inflate();
  for (int i = 0; i < 21; ++i) {
    const plan::PlanResult pr =
        planDijkstra(cm, {0.3, 0.3 + 0.05 * i}, {19.7, 19.7 - 0.05 * i}, plan::PlannerParams{});
    if (pr.status) big_ms.push_back(pr.plan_ms);
  }
  return big_ms;
}

}  // namespace

int runBenchNav(int argc, char** argv, int first) {
  Args a(argc, argv, first);
  std::string runs_s = "200", seed_s = "1";
  bool json = false;
  while (!a.done() && a.error.empty()) {
    if (a.option("--runs", &runs_s) || a.option("--seed", &seed_s)) continue;
    if (a.flag("--json", json)) continue;
    a.error = "unknown argument " + a.peek();
  }
  int runs = 0, seed = 0;
  if (a.error.empty() &&
      (!parseInt(runs_s, 1, 100000, runs) || !parseInt(seed_s, 0, 1 << 30, seed)))
    a.error = "--runs and --seed take whole numbers";
  if (!a.error.empty()) {
    std::cerr << "waymark-cli bench-nav: " << a.error << "\n";
    return kExitUsage;
  }
  std::mt19937_64 rng(static_cast<uint64_t>(seed));
  int success = 0, collisions = 0, done_runs = 0;
  std::vector<double> plan_ms, dwa_ms, times, ratios, agreements;
  for (int k = 0; k < runs; ++k) {
    const sim::World w = clutteredWorld(rng);
    // Reachable for the navigator's padded footprint, with a cell to spare.
    const Raster padded(w, w.robot.radius_m + kFootprintPadding + Raster::res);
    std::uniform_real_distribution<double> u(0.6, 7.4), yaw(-M_PI, M_PI);
    cv::Point2d s, g;
    double len = -1;
    for (int tries = 0; tries < 200 && len < 0; ++tries) {
      s = {u(rng), u(rng)};
      g = {u(rng), u(rng)};
      if (cv::norm(s - g) < 2.5 || sim::worldClearance(w, s) < 0.55 ||
          sim::worldClearance(w, g) < 0.55)
        continue;
      len = padded.shortest(s, g);
    }
    if (len < 0) continue;
    // The reference for the path-length ratio: the shortest path for the bare footprint.
    const double shortest = Raster(w, w.robot.radius_m).shortest(s, g);
    MissionOptions o;
    o.drop_box = k % 3 == 0;
    o.seed = static_cast<uint64_t>(k + 1);
    o.timeout_s = 120;
    const MissionResult r = runMission(w, s, yaw(rng), g, std::nullopt, o);
    ++done_runs;
    success += r.reached;
    collisions += r.collisions;
    plan_ms.insert(plan_ms.end(), r.plan_ms.begin(), r.plan_ms.end());
    dwa_ms.insert(dwa_ms.end(), r.dwa_ms.begin(), r.dwa_ms.end());
    agreements.push_back(r.map_agreement);
    if (r.reached) {
      times.push_back(r.time_s);
      ratios.push_back(r.travelled_m / (shortest > 0 ? shortest : len));
    }
    if (!json && !r.reached)
      std::fprintf(stderr, "run %d: %s (start %.2f,%.2f goal %.2f,%.2f)\n", k, r.outcome.c_str(),
                   s.x, s.y, g.x, g.y);
  }
  // Dijkstra on a 400 × 400 grid (20 × 20 m at 5 cm) with random clutter, same run.
  const std::vector<double> big_ms = timeBigGridPlans(rng);
  const double sr = done_runs ? static_cast<double>(success) / done_runs : 0;
  const double mean_time = mean(times), agree = mean(agreements);
  if (json) {
    std::printf(
        "{\"runs\": %d, \"success_rate\": %s, \"collisions\": %d, \"mean_time_s\": %s, "
        "\"path_length_ratio\": %s, \"plan_ms_median\": %s, \"plan_ms_p99\": %s, "
        "\"plan_400_ms_median\": %s, \"plan_400_ms_p99\": %s, \"dwa_ms_median\": %s, "
        "\"dwa_ms_p99\": %s, \"map_agreement\": %s}\n",
        done_runs, jsonNumber(sr, 4).c_str(), collisions, jsonNumber(mean_time, 2).c_str(),
        jsonNumber(median(ratios), 3).c_str(), jsonNumber(median(plan_ms), 3).c_str(),
        jsonNumber(percentile(plan_ms, 99), 3).c_str(), jsonNumber(median(big_ms), 3).c_str(),
        jsonNumber(percentile(big_ms, 99), 3).c_str(), jsonNumber(median(dwa_ms), 3).c_str(),
        jsonNumber(percentile(dwa_ms, 99), 3).c_str(), jsonNumber(agree, 4).c_str());
    return kExitOk;
  }
  std::printf(
      "navigation: %d runs in random cluttered 8x8 m rooms (a box drops on the path after "
      "planning in every third run)\n",
      done_runs);
  std::printf("success %d/%d (%.1f %%, target >= 99 %%), collisions %d (target 0)\n", success,
              done_runs, 100 * sr, collisions);
  std::printf(
      "time to goal mean %.1f s (median %.1f s); path length / shortest collision-free path "
      "(bare footprint, 5 cm grid): median %.3f\n",
      mean_time, median(times), median(ratios));
  std::printf("Dijkstra on the map grid: median %.3f ms, p99 %.3f ms\n", median(plan_ms),
              percentile(plan_ms, 99));
  std::printf(
      "Dijkstra on a 400x400 grid: median %.3f ms, p99 %.3f ms over %zu corner-to-corner "
      "plans (target <= 15 ms median)\n",
      median(big_ms), percentile(big_ms, 99), big_ms.size());
  std::printf("DWA cycle: median %.3f ms, p99 %.3f ms (target <= 5 ms median)\n", median(dwa_ms),
              percentile(dwa_ms, 99));
  std::printf("map agreement over observed cells: %.2f %% (target >= 97 %%)\n", 100 * agree);
  return kExitOk;
}

}  // namespace waymark::cli
