#include "survey/map_check.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "loc/pose_filter.h"

namespace waymark::survey {

namespace {

double wrap(double a) {
  return std::remainder(a, 2 * M_PI);
}
constexpr double kDeg = M_PI / 180;

}  // namespace

void MapCheck::reset() {
  last_.clear();
  pairs_.clear();
  flags_.clear();
  flagged_frame_.clear();
  have_prev_ = false;
  s_ = turn_ = 0;
}

void MapCheck::jumped(int discard_frames) {
  last_.clear();
  have_prev_ = false;
  const long since = frame_ - discard_frames;
  for (auto& [key, pr] : pairs_)
    while (!pr.empty() && pr.back().frame > since) pr.pop_back();
  for (auto it = flagged_frame_.begin(); it != flagged_frame_.end();)
    if (it->second > since) {
      flags_.erase(it->first);
      it = flagged_frame_.erase(it);
    } else {
      ++it;
    }
}

void MapCheck::compare(long q, const View& now, long p, const View& then) {
  // Where P says the robot is now: its pose then, carried by the odometry since. Q's offset from
  // its map place is that pose minus the one Q gives (a code d further on puts the robot d back).
  const loc::Pose2D predicted = loc::compose(then.z, loc::between(then.odom, now.odom));
  const cv::Point2d d(predicted.x - now.z.x, predicted.y - now.z.y);
  const double dyaw = wrap(predicted.yaw - now.z.yaw);
  const double ds = now.s - then.s, dturn = now.turn - then.turn;
  const double yaw_drift = p_.odo_yaw_share * dturn + p_.odo_yaw_per_m * ds;
  const double var_m = now.sigma_m * now.sigma_m + then.sigma_m * then.sigma_m +
                       std::pow(p_.odo_share * ds, 2) + std::pow(yaw_drift * ds, 2);
  const double var_yaw = 2 * std::pow(p_.view_sigma_deg * kDeg, 2) + yaw_drift * yaw_drift;
  if (cv::norm(d) > p_.max_offset_m || std::abs(dyaw) > p_.max_yaw_deg * kDeg) return;
  const double sign = q > p ? 1.0 : -1.0;
  Pair& pr = pairs_[{std::min(p, q), std::max(p, q)}];
  pr.push_back({frame_, sign * d, sign * dyaw, var_m, var_yaw});
  if (pr.size() > kMaxComparisons) pr.pop_front();
}

void MapCheck::evaluate(long id, std::vector<MapFlag>& raised) {
  if (flags_.count(id) && flags_[id].position && flags_[id].heading) return;
  struct Say {
    cv::Point2d off;
    double yaw, sd_m, sd_yaw;
  };
  std::vector<Say> says;
  for (const auto& [key, pr] : pairs_) {
    if (pr.size() < 3 || (key.first != id && key.second != id)) continue;
    const long other = key.first == id ? key.second : key.first;
    if (flags_.count(other)) continue;  // a flagged code says nothing about its neighbours
    const double sign = key.second == id ? 1.0 : -1.0;
    Comparison sum;
    for (const Comparison& c : pr) {
      sum.off += c.off;
      sum.yaw += c.yaw;
      sum.var_m += c.var_m;
      sum.var_yaw += c.var_yaw;
    }
    const double n = static_cast<double>(pr.size());
    says.push_back({sign * sum.off / n, sign * sum.yaw / n, std::sqrt(sum.var_m / n),
                    std::sqrt(sum.var_yaw / n)});
  }
  // Position: the neighbours that see it off, all the same way.
  int off = 0, agree = 0;
  cv::Point2d mean(0, 0);
  int yaw_off = 0, yaw_agree = 0;
  double yaw_mean = 0;
  for (const Say& s : says) {
    if (cv::norm(s.off) > std::max(p_.min_offset_m, p_.sigmas * s.sd_m)) {
      ++off;
      mean += s.off;
    } else {
      ++agree;
    }
    if (std::abs(s.yaw) > std::max(p_.min_yaw_deg * kDeg, p_.sigmas * s.sd_yaw)) {
      ++yaw_off;
      yaw_mean += s.yaw;
    } else {
      ++yaw_agree;
    }
  }
  bool same_way = off >= 2;
  if (same_way) {
    mean /= off;
    for (const Say& s : says)
      if (cv::norm(s.off) > std::max(p_.min_offset_m, p_.sigmas * s.sd_m))
        same_way = same_way && s.off.dot(mean) > 0.5 * cv::norm(s.off) * cv::norm(mean);
  }
  bool same_turn = yaw_off >= 2;
  if (same_turn) {
    yaw_mean /= yaw_off;
    for (const Say& s : says)
      if (std::abs(s.yaw) > std::max(p_.min_yaw_deg * kDeg, p_.sigmas * s.sd_yaw))
        same_turn = same_turn && s.yaw * yaw_mean > 0;
  }
  const bool moved = same_way && off > agree, turned = same_turn && yaw_off > yaw_agree;
  MapFlag& f = flags_[id];
  const bool was = f.position || f.heading || f.payload;
  const bool new_position = moved && !f.position, new_heading = turned && !f.heading;
  f.id = id;
  char buf[200];
  if (new_heading) {
    f.heading = true;
    f.turn_deg = yaw_mean / kDeg;
    f.neighbours = std::max(f.neighbours, yaw_off);
    std::snprintf(buf, sizeof buf, "code %ld is turned %.1f° from its heading in the map", id,
                  f.turn_deg);
    f.text = buf;
  } else if (new_position && !f.heading) {
    f.position = true;
    f.offset_m = cv::norm(mean);
    f.towards_deg = std::atan2(mean.y, mean.x) / kDeg;
    f.neighbours = std::max(f.neighbours, off);
    std::snprintf(buf, sizeof buf, "code %ld is %.1f cm from where the map puts it (towards %.0f°)",
                  id, 100 * f.offset_m, f.towards_deg);
    f.text = buf;
  }
  if (new_heading || (new_position && !f.heading)) {
    flagged_frame_[id] = frame_;
    raised.push_back(f);
  } else if (!was) {
    flags_.erase(id);
  }
}

std::vector<MapFlag> MapCheck::frame(const loc::Pose2D& odom,
                                     const std::vector<loc::SingleCodePose>& codes) {
  if (have_prev_) {
    const loc::Pose2D d = loc::between(prev_odom_, odom);
    s_ += std::hypot(d.x, d.y);
    turn_ += std::abs(d.yaw);
  }
  prev_odom_ = odom;
  have_prev_ = true;
  ++frame_;
  std::vector<MapFlag> raised;
  for (const loc::SingleCodePose& c : codes) {
    if (c.payload_off_m > p_.payload_min_m && !flags_.count(c.id)) {
      MapFlag f;
      f.id = c.id;
      f.payload = true;
      f.payload_off_m = c.payload_off_m;
      char buf[160];
      std::snprintf(buf, sizeof buf, "code %ld's payload puts it %.1f cm from where the map does",
                    c.id, 100 * c.payload_off_m);
      f.text = buf;
      flags_[c.id] = f;
      flagged_frame_[c.id] = frame_;
      raised.push_back(f);
    }
  }
  const View now_base{{}, odom, s_, turn_};
  auto viewOf = [&](const loc::SingleCodePose& c) {
    View v = now_base;
    v.z = c.pose;
    v.sigma_m = p_.view_sigma_m + p_.view_sigma_deg * kDeg * c.distance_m;
    return v;
  };
  for (const loc::SingleCodePose& c : codes) {
    const View now = viewOf(c);
    for (const auto& [pid, then] : last_)
      if (pid != c.id && now.s - then.s <= p_.max_gap_m) compare(c.id, now, pid, then);
  }
  for (const loc::SingleCodePose& c : codes) last_[c.id] = viewOf(c);
  // Each code in view and its neighbours: their evidence just changed.
  std::vector<long> touched;
  for (const loc::SingleCodePose& c : codes) {
    touched.push_back(c.id);
    for (const auto& [key, pr] : pairs_)
      if (key.first == c.id)
        touched.push_back(key.second);
      else if (key.second == c.id)
        touched.push_back(key.first);
  }
  std::sort(touched.begin(), touched.end());
  touched.erase(std::unique(touched.begin(), touched.end()), touched.end());
  for (long id : touched) evaluate(id, raised);
  return raised;
}

loc::PoseEstimate MapCheck::downWeighted(const loc::PoseEstimate& e) const {
  if (flags_.empty() || !e.status) return e;
  bool any = false;
  for (long id : e.used_ids) any = any || flags_.count(id);
  if (!any) return e;
  loc::PoseEstimate out = e;
  std::vector<loc::Pose2D> trusted;
  double worst_m = 0, worst_rad = 0;
  for (const loc::SingleCodePose& c : e.single) {
    const auto it = flags_.find(c.id);
    if (it == flags_.end()) {
      trusted.push_back(c.pose);
      continue;
    }
    worst_m = std::max({worst_m, it->second.offset_m, it->second.payload_off_m});
    worst_rad = std::max(worst_rad, std::abs(it->second.turn_deg) * kDeg);
  }
  if (!trusted.empty()) {
    double x = 0, y = 0, c = 0, s = 0;
    for (const loc::Pose2D& q : trusted) {
      x += q.x;
      y += q.y;
      c += std::cos(q.yaw);
      s += std::sin(q.yaw);
    }
    out.pose = {x / trusted.size(), y / trusted.size(), std::atan2(s, c)};
    out.used_ids.clear();
    for (const loc::SingleCodePose& q : e.single)
      if (!flags_.count(q.id)) out.used_ids.push_back(q.id);
    out.codes_used = static_cast<int>(out.used_ids.size());
    return out;
  }
  // Only flagged codes in view: a turned code misplaces the pose by its turn over the distance
  // to it (up to a metre here) as well.
  const double m = std::max(worst_m, worst_rad * 1.0);
  out.covariance(0, 0) += m * m;
  out.covariance(1, 1) += m * m;
  out.covariance(2, 2) += worst_rad * worst_rad + std::pow(0.5 * kDeg, 2);
  return out;
}

}  // namespace waymark::survey
