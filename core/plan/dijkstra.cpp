#include "plan/dijkstra.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <queue>

namespace waymark::plan {

const ParamGroup<PlannerParams>& plannerParamGroup() {
  using P = PlannerParams;
  static const ParamGroup<P> g{
      "planner",
      "Global planner (Dijkstra)",
      {paramField(&P::neutral_cost, {"neutral_cost", "Neutral cost", "", 1, 253, 1,
                                     "Cost of a free step. navfn 50."}),
       paramField(&P::cost_factor, {"cost_factor", "Cost factor", "", 0, 5, 0.05,
                                    "Weight of inflated cost. navfn 0.8."}),
       paramField(&P::allow_unknown, {"allow_unknown", "Allow unknown", "bool", 0, 1, 1,
                                      "Plan through unknown space."}),
       paramField(&P::smooth, {"smooth", "Smooth", "bool", 0, 1, 1, "Shortcut the grid path."})}};
  return g;
}

bool lineOfSight(const map::Costmap& cm, cv::Point2d a, cv::Point2d b) {
  const double len = cv::norm(b - a);
  const int n = std::max(1, static_cast<int>(std::ceil(len / (cm.resolution() * 0.5))));
  for (int i = 0; i <= n; ++i) {
    const uint8_t c = cm.costAt(a + (b - a) * (static_cast<double>(i) / n));
    if (c >= map::kInscribedCost && c != map::kUnknownCost) return false;
  }
  return true;
}

PlanResult planDijkstra(const map::Costmap& cm, cv::Point2d start, cv::Point2d goal,
                        const PlannerParams& p) {
  const auto t0 = std::chrono::steady_clock::now();
  PlanResult r;
  const int w = cm.width(), h = cm.height();
  const cv::Point s = cm.cellOf(start), g = cm.cellOf(goal);
  auto in = [&](cv::Point c) { return c.x >= 0 && c.y >= 0 && c.x < w && c.y < h; };
  if (!in(s) || !in(g)) {
    r.status = {StatusCode::kInvalidArgument, "start or goal outside the map", "planner"};
    return r;
  }
  // A robot that has come within its inscribed radius of an obstacle may still leave: inscribed
  // (not lethal) cells within that radius of the start stay passable.
  const double escape = cm.params().footprint_radius_m / cm.resolution() + 1;
  auto passable = [&](int x, int y) {
    const uint8_t c = cm.cost(x, y);
    if (c == map::kUnknownCost) return p.allow_unknown;
    if (c == map::kInscribedCost) return std::hypot(x - s.x, y - s.y) <= escape;
    return c < map::kInscribedCost;
  };
  if (!passable(g.x, g.y)) {
    r.status = {StatusCode::kNotFound, "the goal lies in an obstacle or its inflation", "planner"};
    return r;
  }
  const float inf = std::numeric_limits<float>::infinity();
  r.potential.assign(static_cast<size_t>(w) * h, inf);
  using Item = std::pair<float, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  r.potential[static_cast<size_t>(g.y) * w + g.x] = 0;
  open.push({0.f, g.y * w + g.x});
  static const int dx[8] = {1, -1, 0, 0, 1, 1, -1, -1}, dy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  static const float step[8] = {1, 1, 1, 1, 1.41421356f, 1.41421356f, 1.41421356f, 1.41421356f};
  const int target = s.y * w + s.x;
  while (!open.empty()) {
    const auto [d, idx] = open.top();
    open.pop();
    if (d > r.potential[idx]) continue;
    ++r.expanded;
    if (idx == target) break;
    const int x = idx % w, y = idx / w;
    for (int k = 0; k < 8; ++k) {
      const int nx = x + dx[k], ny = y + dy[k];
      if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
      const int ni = ny * w + nx;
      // The start cell is always enterable: the robot may stand in inflation near a wall.
      if (ni != target && !passable(nx, ny)) continue;
      const uint8_t c = cm.cost(nx, ny);
      const float cell = static_cast<float>(
          p.neutral_cost + p.cost_factor * (c == map::kUnknownCost ? 0 : std::min<int>(c, 252)));
      const float nd = d + step[k] * cell;
      if (nd < r.potential[ni]) {
        r.potential[ni] = nd;
        open.push({nd, ni});
      }
    }
  }
  if (!std::isfinite(r.potential[target])) {
    r.status = {StatusCode::kNotFound, "no path from start to goal", "planner"};
    r.plan_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return r;
  }
  // Steepest descent on the potential from the start to the goal.
  std::vector<cv::Point2d> cells = {start};
  cv::Point c = s;
  for (int guard = 0; c != g && guard < w * h; ++guard) {
    cv::Point best = c;
    float bp = r.potential[static_cast<size_t>(c.y) * w + c.x];
    for (int k = 0; k < 8; ++k) {
      const cv::Point n(c.x + dx[k], c.y + dy[k]);
      if (!in(n)) continue;
      const float pn = r.potential[static_cast<size_t>(n.y) * w + n.x];
      if (pn < bp) {
        bp = pn;
        best = n;
      }
    }
    if (best == c) break;
    c = best;
    cells.push_back(cm.centreOf(c));
  }
  cells.back() = goal;
  if (p.smooth && cells.size() > 2) {
    std::vector<cv::Point2d> sm = {cells.front()};
    size_t i = 0;
    while (i + 1 < cells.size()) {
      size_t j = i + 1;  // extend the shortcut while the line of sight holds
      while (j + 1 < cells.size() && lineOfSight(cm, cells[i], cells[j + 1])) ++j;
      sm.push_back(cells[j]);
      i = j;
    }
    cells = std::move(sm);
  }
  r.path = std::move(cells);
  for (size_t i = 1; i < r.path.size(); ++i) r.length_m += cv::norm(r.path[i] - r.path[i - 1]);
  r.status = Status::ok();
  r.plan_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace waymark::plan
