#include "map/occupancy_grid.h"

#include <cmath>
#include <fstream>

#include "common/yaml_io.h"

namespace waymark::map {

const ParamGroup<GridParams>& gridParamGroup() {
  using P = GridParams;
  static const ParamGroup<P> g{
      "grid",
      "Occupancy grid",
      {paramField(&P::resolution_m,
                  {"resolution_m", "Resolution", "m", 0.01, 1, 0.01, "Cell side. Typical 0.05."}),
       paramField(&P::p_hit, {"p_hit", "P(hit)", "", 0.51, 0.99, 0.01,
                              "Occupancy of a beam's end cell. Typical 0.7."}),
       paramField(&P::p_miss, {"p_miss", "P(miss)", "", 0.01, 0.49, 0.01,
                               "Occupancy of a crossed cell. Typical 0.4."}),
       paramField(&P::p_min,
                  {"p_min", "P min", "", 0.001, 0.49, 0.001, "Lower clamp. Typical 0.12."}),
       paramField(&P::p_max,
                  {"p_max", "P max", "", 0.51, 0.999, 0.001, "Upper clamp. Typical 0.97."}),
       paramField(&P::max_range_m, {"max_range_m", "Max range", "m", 0.5, 100, 0.1,
                                    "Beyond: clear only. URG-04LX 5.6."}),
       paramField(&P::occupied_thresh,
                  {"occupied_thresh", "Occupied above", "", 0.5, 1, 0.01, "Typical 0.65."}),
       paramField(&P::free_thresh,
                  {"free_thresh", "Free below", "", 0, 0.5, 0.01, "Typical 0.25."})}};
  return g;
}

OccupancyGrid::OccupancyGrid(GridParams p, cv::Point2d origin, int width, int height)
    : p_(p),
      origin_(origin),
      width_(std::max(1, width)),
      height_(std::max(1, height)),
      lo_(static_cast<size_t>(width_) * height_, 0.f),
      seen_(lo_.size(), 0) {}

double OccupancyGrid::toLogOdds(double p) const {
  return std::log(p / (1 - p));
}

cv::Point OccupancyGrid::cellOf(cv::Point2d w) const {
  return {static_cast<int>(std::floor((w.x - origin_.x) / p_.resolution_m)),
          static_cast<int>(std::floor((w.y - origin_.y) / p_.resolution_m))};
}

cv::Point2d OccupancyGrid::centreOf(cv::Point c) const {
  return {origin_.x + (c.x + 0.5) * p_.resolution_m, origin_.y + (c.y + 0.5) * p_.resolution_m};
}

void OccupancyGrid::ensure(cv::Point2d w) {
  const cv::Point c = cellOf(w);
  if (inside(c.x, c.y)) return;
  // Grow by whole chunks (2 m) so repeated growth stays rare.
  const int chunk = std::max(1, static_cast<int>(std::ceil(2.0 / p_.resolution_m)));
  const int add_l = c.x < 0 ? ((-c.x + chunk - 1) / chunk) * chunk : 0;
  const int add_b = c.y < 0 ? ((-c.y + chunk - 1) / chunk) * chunk : 0;
  const int add_r = c.x >= width_ ? ((c.x - width_ + chunk) / chunk) * chunk : 0;
  const int add_t = c.y >= height_ ? ((c.y - height_ + chunk) / chunk) * chunk : 0;
  const int nw = width_ + add_l + add_r, nh = height_ + add_b + add_t;
  if (static_cast<long long>(nw) * nh > 64LL * 1000 * 1000) return;  // refuse absurd growth
  std::vector<float> lo(static_cast<size_t>(nw) * nh, 0.f);
  std::vector<uint8_t> seen(lo.size(), 0);
  for (int y = 0; y < height_; ++y)
    for (int x = 0; x < width_; ++x) {
      const size_t o = static_cast<size_t>(y) * width_ + x;
      const size_t n = static_cast<size_t>(y + add_b) * nw + (x + add_l);
      lo[n] = lo_[o];
      seen[n] = seen_[o];
    }
  lo_.swap(lo);
  seen_.swap(seen);
  origin_.x -= add_l * p_.resolution_m;
  origin_.y -= add_b * p_.resolution_m;
  width_ = nw;
  height_ = nh;
}

std::vector<cv::Point> lineCells(cv::Point c0, cv::Point c1) {
  std::vector<cv::Point> out;
  const int dx = std::abs(c1.x - c0.x), dy = -std::abs(c1.y - c0.y);
  const int sx = c0.x < c1.x ? 1 : -1, sy = c0.y < c1.y ? 1 : -1;
  int err = dx + dy;
  while (true) {
    out.push_back(c0);
    if (c0 == c1) break;
    const int e2 = 2 * err;
    if (e2 >= dy) {
      err += dy;
      c0.x += sx;
    }
    if (e2 <= dx) {
      err += dx;
      c0.y += sy;
    }
  }
  return out;
}

std::vector<cv::Point> OccupancyGrid::traverse(cv::Point2d a, cv::Point2d b) const {
  return lineCells(cellOf(a), cellOf(b));
}

void OccupancyGrid::integrate(const Scan& scan, const loc::Pose2D& s) {
  const float l_hit = static_cast<float>(toLogOdds(p_.p_hit));
  const float l_miss = static_cast<float>(toLogOdds(p_.p_miss));
  const float l_min = static_cast<float>(toLogOdds(p_.p_min));
  const float l_max = static_cast<float>(toLogOdds(p_.p_max));
  const cv::Point2d o(s.x, s.y);
  ensure(o);
  for (size_t i = 0; i < scan.ranges_m.size(); ++i) {
    const float r = scan.ranges_m[i];
    const bool hit = std::isfinite(r) && r > 0 && r < p_.max_range_m;
    const double d = hit ? r : p_.max_range_m;
    const double a = s.yaw + scan.angle_min + i * scan.angle_increment;
    const cv::Point2d end = o + d * cv::Point2d(std::cos(a), std::sin(a));
    ensure(end);
    const std::vector<cv::Point> cells = traverse(o, end);
    for (size_t k = 0; k < cells.size(); ++k) {
      const cv::Point c = cells[k];
      if (!inside(c.x, c.y)) continue;
      const size_t idx = static_cast<size_t>(c.y) * width_ + c.x;
      const bool last = k + 1 == cells.size();
      lo_[idx] = std::clamp(lo_[idx] + (last && hit ? l_hit : l_miss), l_min, l_max);
      seen_[idx] = 1;
    }
  }
}

double OccupancyGrid::probability(int cx, int cy) const {
  if (!inside(cx, cy)) return 0.5;
  const double l = lo_[static_cast<size_t>(cy) * width_ + cx];
  return 1.0 - 1.0 / (1.0 + std::exp(l));
}

CellState OccupancyGrid::state(int cx, int cy) const {
  if (!inside(cx, cy) || !seen_[static_cast<size_t>(cy) * width_ + cx]) return CellState::kUnknown;
  const double p = probability(cx, cy);
  if (p >= p_.occupied_thresh) return CellState::kOccupied;
  if (p <= p_.free_thresh) return CellState::kFree;
  return CellState::kUnknown;
}

void OccupancyGrid::setProbability(int cx, int cy, double p) {
  if (!inside(cx, cy)) return;
  const size_t i = static_cast<size_t>(cy) * width_ + cx;
  lo_[i] = static_cast<float>(toLogOdds(std::clamp(p, 1e-3, 1 - 1e-3)));
  seen_[i] = 1;
}

Status OccupancyGrid::save(const std::string& yaml_path) const {
  std::string base = yaml_path;
  if (base.size() > 5 && base.compare(base.size() - 5, 5, ".yaml") == 0)
    base.resize(base.size() - 5);
  const std::string pgm = base + ".pgm";
  const std::string pgm_name =
      pgm.substr(pgm.rfind('/') == std::string::npos ? 0 : pgm.rfind('/') + 1);
  std::ofstream p(pgm, std::ios::binary);
  if (!p) return {StatusCode::kIoError, "cannot write", pgm};
  p << "P5\n# Waymark occupancy grid\n" << width_ << " " << height_ << "\n255\n";
  // map_server (negate 0): 254 free (white), 0 occupied (black), 205 unknown — read back with
  // map_server's own thresholds 0.65 / 0.196 (205 → 0.196, not below: unknown).
  for (int y = height_ - 1; y >= 0; --y)
    for (int x = 0; x < width_; ++x) {
      const CellState st = state(x, y);
      p.put(static_cast<char>(st == CellState::kOccupied ? 0 : st == CellState::kFree ? 254 : 205));
    }
  std::ofstream f(yaml_path);
  if (!f) return {StatusCode::kIoError, "cannot write", yaml_path};
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "image: %s\nresolution: %.6f\norigin: [%.6f, %.6f, 0.0]\nnegate: 0\n"
                "occupied_thresh: %.3f\nfree_thresh: %.3f\n",
                pgm_name.c_str(), p_.resolution_m, origin_.x, origin_.y, 0.65, 0.196);
  f << buf;
  return f && p ? Status::ok() : Status{StatusCode::kIoError, "write failed", yaml_path};
}

Status OccupancyGrid::load(const std::string& yaml_path, OccupancyGrid& out) {
  // map_server's map YAML (ROS map_server / nav2_map_server): image, resolution, origin,
  // negate, occupied_thresh, free_thresh.
  YamlFile f;
  Status st = YamlFile::load(yaml_path, f);
  if (!st) return st;
  GridParams p;
  const std::string named = f["image"].requiredText();
  const YamlNode res = f["resolution"];
  p.resolution_m = res.number();
  const std::vector<double> origin = f["origin"].requiredNumbers(2, 3);
  const bool negate = f["negate"].flag(false);
  p.occupied_thresh = f["occupied_thresh"].number(p.occupied_thresh);
  p.free_thresh = f["free_thresh"].number(p.free_thresh);
  if (!(st = f.status())) return st;
  if (!(p.resolution_m > 0 && p.resolution_m < 10))
    return res.fail("expected a resolution above 0 and below 10 m per cell");
  if (named.empty()) return f["image"].fail("expected the map image's file name");
  const std::string image = pathBesideFile(yaml_path, named);
  std::ifstream in(image, std::ios::binary);
  if (!in) return {StatusCode::kNotFound, "map image not found", image};
  std::string magic;
  in >> magic;
  auto next = [&](int& v) {
    while (in >> std::ws && in.peek() == '#') in.ignore(1 << 20, '\n');
    return static_cast<bool>(in >> v);
  };
  int w = 0, h = 0, maxv = 0;
  if (magic != "P5" || !next(w) || !next(h) || !next(maxv) || w <= 0 || h <= 0 || maxv <= 0 ||
      maxv > 255 || static_cast<long long>(w) * h > 64LL * 1000 * 1000)
    return {StatusCode::kCorrupt, "not an 8-bit binary PGM (P5)", image};
  in.get();
  std::vector<uint8_t> px(static_cast<size_t>(w) * h);
  if (!in.read(reinterpret_cast<char*>(px.data()), static_cast<std::streamsize>(px.size())))
    return {StatusCode::kCorrupt, "map image is truncated", image};
  OccupancyGrid g(p, {origin[0], origin[1]}, w, h);
  for (int row = 0; row < h; ++row)
    for (int x = 0; x < w; ++x) {
      const double v = px[static_cast<size_t>(row) * w + x] / static_cast<double>(maxv);
      const double occ = negate ? v : 1.0 - v;  // map_server: dark = occupied
      const int y = h - 1 - row;
      if (occ > p.occupied_thresh)
        g.setProbability(x, y, 0.95);
      else if (occ < p.free_thresh)
        g.setProbability(x, y, 0.05);
    }
  out = std::move(g);
  return Status::ok();
}

}  // namespace waymark::map
