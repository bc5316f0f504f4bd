#include "sim/sonar_sim.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace waymark::sim {
namespace {

double cross(cv::Point2d a, cv::Point2d b) {
  return a.x * b.y - a.y * b.x;
}

// Narrows [lo, hi] (segment parameters) to where cross(d, a + u·e − o) ≥ 0 holds: one side of a
// cone edge. The condition is linear in u.
void keepLeftOf(cv::Point2d d, cv::Point2d f, cv::Point2d e, double& lo, double& hi) {
  const double c0 = cross(d, f), c1 = cross(d, e);  // c0 + u·c1 ≥ 0
  if (std::abs(c1) < 1e-15) {
    if (c0 < 0) lo = 1, hi = 0;
    return;
  }
  const double u = -c0 / c1;
  if (c1 > 0)
    lo = std::max(lo, u);
  else
    hi = std::min(hi, u);
}

}  // namespace

double castSonarCone(const World& world, cv::Point2d o, double th, double half_beam,
                     double* incidence) {
  const cv::Point2d d_lo(std::cos(th - half_beam), std::sin(th - half_beam));
  const cv::Point2d d_hi(std::cos(th + half_beam), std::sin(th + half_beam));
  double best = std::numeric_limits<double>::infinity();
  auto test = [&](const Polygon& poly) {
    const size_t n = poly.points.size();
    for (size_t i = 0; i + 1 < n + (poly.closed ? 1 : 0); ++i) {
      const cv::Point2d a = poly.points[i], b = poly.points[(i + 1) % n];
      const cv::Point2d e = b - a, f = a - o;
      // The part of the segment inside the cone (convex for a beam under 180°): left of its
      // lower edge and right of its upper edge, and in front of the sensor.
      double lo = 0, hi = 1;
      keepLeftOf(d_lo, f, e, lo, hi);
      keepLeftOf(-d_hi, f, e, lo, hi);  // cross(v, d_hi) ≥ 0 is cross(−d_hi, v) ≥ 0
      if (lo > hi) continue;
      const double len2 = e.dot(e);
      const double foot = len2 > 0 ? -f.dot(e) / len2 : 0;
      const double u = std::clamp(foot, lo, hi);
      const cv::Point2d p = f + e * u;        // sensor → nearest point in the cone
      if (p.dot(d_lo + d_hi) <= 0) continue;  // behind the sensor
      const double r = cv::norm(p);
      if (r < best) {
        best = r;
        if (incidence && len2 > 0 && r > 0) {
          const cv::Point2d normal(-e.y, e.x);
          *incidence = std::acos(std::min(1.0, std::abs(normal.dot(p)) / (cv::norm(normal) * r)));
        }
      }
    }
  };
  for (const auto& w : world.walls) test(w);
  for (const auto& ob : world.obstacles) test(ob);
  return best;
}

SonarRing::SonarRing(const World& world, uint64_t seed) : world_(world), rng_(seed) {
  for (const auto& s : world.robot.model.sonars) {
    const size_t bank = static_cast<size_t>(s.index / 8);
    if (bank_units_.size() <= bank) bank_units_.resize(bank + 1);
    bank_units_[bank].push_back(s);
    if (bank < 32) present_ |= 1u << bank;
  }
  for (auto& b : bank_units_)
    std::sort(b.begin(), b.end(), [](const auto& x, const auto& y) { return x.index < y.index; });
  next_in_bank_.assign(bank_units_.size(), 0);
  banks_ = present_;
}

void SonarRing::setBanks(unsigned mask) {
  banks_ = mask & present_;
}

void SonarRing::restart(double now) {
  std::fill(next_in_bank_.begin(), next_in_bank_.end(), 0);
  pending_.clear();
  next_fire_ = now;
  banks_ = present_;
}

double SonarRing::fire(const dev::arcos::RobotModel::Sonar& s, const Pose2& pose) {
  const dev::arcos::RobotModel& m = world_.robot.model;
  const SonarSpec& spec = world_.robot.sonar;
  const double c = std::cos(pose.th), sn = std::sin(pose.th);
  const cv::Point2d o(pose.x + (c * s.x_mm - sn * s.y_mm) / 1000,
                      pose.y + (sn * s.x_mm + c * s.y_mm) / 1000);
  double incidence = 0;
  const double r = castSonarCone(world_, o, pose.th + s.th_deg * M_PI / 180,
                                 m.sonar_beam_deg * M_PI / 360, &incidence);
  const double max_mm = m.sonar_max_range_mm;
  if (!(r * 1000 < max_mm)) return max_mm;
  // An oblique surface reflects the pulse away: no echo comes back.
  if (spec.specular_miss_prob > 0 && incidence > spec.specular_incidence_deg * M_PI / 180 &&
      uniform_(rng_) < spec.specular_miss_prob)
    return max_mm;
  return std::clamp(r * 1000 + noise_(rng_) * spec.noise_mm, 0.0, max_mm);
}

void SonarRing::poll(double now, const Pose2& pose) {
  const double cycle = world_.robot.model.sonar_cycle_ms / 1000.0;
  if (bank_units_.empty() || !(cycle > 0)) return;
  if (now - next_fire_ > 1.0) next_fire_ = now;  // after a pause, fire from now on
  while (next_fire_ <= now + 1e-9) {
    for (size_t b = 0; b < bank_units_.size(); ++b) {
      if (!(banks_ & (1u << b)) || bank_units_[b].empty()) continue;
      const auto& unit = bank_units_[b][next_in_bank_[b]];
      pending_[unit.index] = fire(unit, pose);
      next_in_bank_[b] = (next_in_bank_[b] + 1) % bank_units_[b].size();
    }
    next_fire_ += cycle;
  }
}

std::vector<SonarReading> SonarRing::take() {
  std::vector<SonarReading> out;
  for (const auto& [index, range] : pending_) out.push_back({index, range});
  pending_.clear();
  return out;
}

}  // namespace waymark::sim
