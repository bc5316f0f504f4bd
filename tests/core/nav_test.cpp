// Mapping and planning pieces: log-odds and ray traversal, map_server files, costmap_2d
// inflation, Dijkstra against brute force, DWA limits and collision-free choices.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>

#include "map/costmap.h"
#include "map/occupancy_grid.h"
#include "plan/dijkstra.h"
#include "plan/dwa.h"

namespace waymark {
namespace {

TEST(OccupancyGrid, RayTraversalIsContiguousAndEndsInTheHitCell) {
  map::OccupancyGrid g(map::GridParams{}, {0, 0}, 100, 100);
  const auto cells = g.traverse({0.52, 0.51}, {3.01, 1.27});
  ASSERT_GE(cells.size(), 2u);
  EXPECT_EQ(cells.front(), g.cellOf({0.52, 0.51}));
  EXPECT_EQ(cells.back(), g.cellOf({3.01, 1.27}));
  for (size_t i = 1; i < cells.size(); ++i) {
    EXPECT_LE(std::abs(cells[i].x - cells[i - 1].x), 1);
    EXPECT_LE(std::abs(cells[i].y - cells[i - 1].y), 1);
  }
}

TEST(OccupancyGrid, LogOddsUpdatesMarkHitsClearMissesAndGrow) {
  map::GridParams p;
  map::OccupancyGrid g(p, {0, 0}, 20, 20);
  map::Scan s;
  s.angle_min = 0;
  s.angle_increment = 0;
  s.ranges_m = {2.0f};
  for (int i = 0; i < 3; ++i) g.integrate(s, {0.5, 0.5, 0});
  const cv::Point hit = g.cellOf({2.5, 0.5}), mid = g.cellOf({1.5, 0.5});
  // Three hits: l = 3·logit(0.7); three misses: 3·logit(0.4).
  const double l_hit = 3 * std::log(0.7 / 0.3), l_miss = 3 * std::log(0.4 / 0.6);
  EXPECT_NEAR(g.probability(hit.x, hit.y), 1 - 1 / (1 + std::exp(l_hit)), 1e-5);
  EXPECT_NEAR(g.probability(mid.x, mid.y), 1 - 1 / (1 + std::exp(l_miss)), 1e-5);
  EXPECT_EQ(g.state(hit.x, hit.y), map::CellState::kOccupied);
  EXPECT_EQ(g.state(mid.x, mid.y), map::CellState::kFree);
  // A max-range (no return) beam clears but marks nothing, and the grid grows to hold it.
  s.ranges_m = {0.0f};
  g.integrate(s, {0.5, 0.5, M_PI / 2});
  const cv::Point far = g.cellOf({0.5, 0.5 + 5.0});
  EXPECT_TRUE(g.inside(far.x, far.y));
  EXPECT_NE(g.state(far.x, far.y), map::CellState::kOccupied);
}

TEST(OccupancyGrid, MapServerFilesRoundTripAndAHandWrittenPairLoads) {
  map::OccupancyGrid g(map::GridParams{}, {-1.0, 2.0}, 6, 4);
  g.setProbability(1, 0, 0.95);
  g.setProbability(2, 3, 0.05);
  const std::string yaml = testing::TempDir() + "/wm_map.yaml";
  ASSERT_TRUE(g.save(yaml));
  map::OccupancyGrid back;
  ASSERT_TRUE(map::OccupancyGrid::load(yaml, back));
  EXPECT_EQ(back.width(), 6);
  EXPECT_NEAR(back.origin().x, -1.0, 1e-9);
  EXPECT_EQ(back.state(1, 0), map::CellState::kOccupied);
  EXPECT_EQ(back.state(2, 3), map::CellState::kFree);
  EXPECT_EQ(back.state(0, 0), map::CellState::kUnknown);
  // A map_server pair as a person writes it: a 3×2 PGM, top row first.
  const std::string dir = testing::TempDir();
  std::ofstream(dir + "/hand.pgm", std::ios::binary) << "P5\n# hand made\n3 2\n255\n"
                                                     << std::string("\x00\xfe\xcd\xfe\xfe\x00", 6);
  std::ofstream(dir + "/hand.yaml") << "image: hand.pgm\nresolution: 0.1\norigin: [1.0, 2.0, 0.0]\n"
                                       "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
  map::OccupancyGrid h;
  ASSERT_TRUE(map::OccupancyGrid::load(dir + "/hand.yaml", h));
  EXPECT_EQ(h.state(0, 1), map::CellState::kOccupied);  // top-left pixel = highest row
  EXPECT_EQ(h.state(2, 0), map::CellState::kOccupied);
  EXPECT_EQ(h.state(2, 1), map::CellState::kUnknown);
  EXPECT_EQ(h.state(1, 0), map::CellState::kFree);
  std::ofstream(dir + "/bad.yaml") << "image: missing.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n";
  EXPECT_EQ(map::OccupancyGrid::load(dir + "/bad.yaml", h).code(), StatusCode::kNotFound);
  std::ofstream(dir + "/bad.yaml") << "image: hand.pgm\nresolution: -1\norigin: [0, 0, 0]\n";
  EXPECT_FALSE(map::OccupancyGrid::load(dir + "/bad.yaml", h));
}

TEST(Costmap, InflationFollowsTheCostmap2dFormula) {
  map::CostmapParams p;  // 0.55 m, scaling 10, inscribed 0.26
  EXPECT_EQ(map::inflatedCost(0, p), map::kLethalCost);
  EXPECT_EQ(map::inflatedCost(0.2, p), map::kInscribedCost);
  for (double d : {0.3, 0.4, 0.5})
    EXPECT_EQ(map::inflatedCost(d, p), static_cast<uint8_t>(252 * std::exp(-10 * (d - 0.26))));
  EXPECT_EQ(map::inflatedCost(0.6, p), 0);
  map::OccupancyGrid g(map::GridParams{}, {0, 0}, 40, 40);
  g.setProbability(20, 20, 0.95);
  map::Costmap cm;
  cm.setStatic(g, p);
  cm.inflate();
  EXPECT_EQ(cm.cost(20, 20), map::kLethalCost);
  EXPECT_EQ(cm.cost(24, 20), map::kInscribedCost);  // 0.20 m
  EXPECT_EQ(cm.cost(26, 20), map::inflatedCost(0.30, p));
  EXPECT_EQ(cm.cost(35, 20), 0);
}

TEST(Dijkstra, MatchesBruteForceOnSmallRandomGrids) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 20; ++trial) {
    map::GridParams gp;
    gp.resolution_m = 0.1;
    map::OccupancyGrid g(gp, {0, 0}, 12, 10);
    for (int i = 0; i < 18; ++i) g.setProbability(rng() % 12, rng() % 10, 0.95);
    map::CostmapParams cp;
    cp.footprint_radius_m = 0.05;
    cp.inflation_radius_m = 0.25;
    map::Costmap cm;
    cm.setStatic(g, cp);
    cm.inflate();
    const cv::Point2d start(0.05, 0.05), goal(1.15, 0.95);
    plan::PlannerParams pp;
    pp.smooth = false;
    const plan::PlanResult r = planDijkstra(cm, start, goal, pp);
    // Bellman–Ford over the same graph.
    const int w = cm.width(), h = cm.height();
    std::vector<double> d(w * h, 1e18);
    const int gi = cm.cellOf(goal).y * w + cm.cellOf(goal).x;
    const int si = cm.cellOf(start).y * w + cm.cellOf(start).x;
    auto ok = [&](int x, int y, int i) { return i == si || cm.cost(x, y) < map::kInscribedCost; };
    if (!ok(cm.cellOf(goal).x, cm.cellOf(goal).y, gi)) continue;
    d[gi] = 0;
    for (int it = 0; it < w * h; ++it)
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
          for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
              const int nx = x + dx, ny = y + dy;
              if ((!dx && !dy) || nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
              const int i = y * w + x, j = ny * w + nx;
              if (!ok(nx, ny, j) || d[i] > 1e17) continue;
              const double c = ((dx && dy) ? M_SQRT2 : 1.0) *
                               (pp.neutral_cost + pp.cost_factor * cm.cost(nx, ny));
              d[j] = std::min(d[j], d[i] + c);
            }
    if (d[si] > 1e17) {
      EXPECT_FALSE(r.status) << trial;
      continue;
    }
    ASSERT_TRUE(r.status) << trial;
    EXPECT_NEAR(r.potential[si], d[si], 1e-2 * d[si]) << trial;
    EXPECT_NEAR(r.path.back().x, goal.x, 1e-9);
  }
}

TEST(Dwa, RespectsTheDynamicWindowAndNeverPicksACollidingTrajectory) {
  map::OccupancyGrid g(map::GridParams{}, {0, 0}, 80, 80);
  for (int y = 0; y < 80; ++y) g.setProbability(50, y, 0.95);  // a wall at x = 2.5 m
  map::Costmap cm;
  cm.setStatic(g, map::CostmapParams{});
  cm.inflate();
  plan::DwaParams p;
  plan::DwaPlanner dwa(p);
  plan::DwaInput in;
  in.pose = {1.95, 2.0, 0};
  in.v = 0.3;
  in.w = 0;
  in.path = {{1.95, 2.0}, {3.5, 2.0}};  // straight through the wall
  in.goal = {3.5, 2.0};
  const plan::DwaOutput out = dwa.step(cm, in);
  EXPECT_LE(out.v, in.v + p.acc_vel_mps2 * p.controller_dt_s + 1e-9);
  EXPECT_GE(out.v, in.v - p.acc_vel_mps2 * p.controller_dt_s - 1e-9);
  EXPECT_LE(std::abs(out.w), p.acc_rot_radps2 * p.controller_dt_s + 1e-9);
  int rejected = 0;
  for (const auto& t : out.samples) {
    bool hits = false;
    for (const auto& q : t.poses) hits = hits || cm.costAt({q.x, q.y}) >= map::kInscribedCost;
    if (hits) {
      EXPECT_FALSE(t.valid);
      ++rejected;
    }
  }
  EXPECT_GT(rejected, 0);
  for (const auto& q : out.best.poses) EXPECT_LT(cm.costAt({q.x, q.y}), map::kInscribedCost);
}

}  // namespace
}  // namespace waymark
