#include "record/replay.h"

#include <algorithm>
#include <cmath>

#include "bus/topics.h"
#include "common/stats.h"

namespace waymark::rec {

Status loadRecordedResults(McapReader& r, const std::string& camera, RecordedResults& out) {
  const uint16_t codes_ch = r.channelOf(bus::kCodes.on(camera)),
                 pose_ch = r.channelOf(bus::kCodePose.on(camera)),
                 fused_ch = r.channelOf(bus::kPoseTopic),
                 truth_ch = r.channelOf(bus::kGroundTruthTopic),
                 events_ch = r.channelOf(bus::kMissionEventsTopic);
  if (codes_ch) {
    const auto& md = r.channels().at(codes_ch).metadata;
    const auto it = md.find("pipeline_settings");
    if (it != md.end()) out.settings = it->second;
  }
  std::set<uint16_t> wanted;
  for (uint16_t c : {codes_ch, pose_ch, fused_ch, truth_ch, events_ch})
    if (c) wanted.insert(c);
  if (wanted.empty()) return Status::ok();
  return r.readMessages(
      [&](const McapMessage& m) {
        Header h;
        const uint8_t* p = m.data.data();
        const size_t n = m.data.size();
        bool ok = true;
        if (m.channel_id == codes_ch) {
          std::string cam;
          double ms = 0;
          std::vector<vision::DecodedSymbol> codes;
          ok = decodeDecodedCodes(p, n, h, cam, ms, codes);
          auto& set = out.codes[h.stamp_ns];
          for (const auto& c : codes) set.insert(c.text);
        } else if (m.channel_id == events_ch) {
          bus::MissionEvent e;
          ok = decodeMissionEvent(p, n, h, e);
          if (ok) out.events.push_back({m.log_time, e});
        } else {
          Pose2D pose;
          const bool cov = m.channel_id != truth_ch;
          ok = decodePose(p, n, cov, h, pose);
          auto& into = m.channel_id == pose_ch    ? out.code_pose
                       : m.channel_id == fused_ch ? out.fused
                                                  : out.truth;
          if (ok) into[h.stamp_ns] = pose;
        }
        out.undecodable += !ok;
        return true;
      },
      0, UINT64_MAX, wanted);
}

CameraChannels cameraChannels(const McapReader& r, const std::string& camera) {
  CameraChannels c;
  c.info = r.channelOf(bus::kCameraInfo.on(camera));
  c.image = r.channelOf(bus::kImage.on(camera));
  c.raw = c.image != 0;
  if (!c.raw) c.image = r.channelOf(bus::kCompressedImage.on(camera));
  return c;
}

bool CameraChannels::decode(const McapMessage& m, Header& h, cv::Mat& frame) const {
  return raw ? decodeImage(m.data.data(), m.data.size(), h, frame)
             : decodeCompressedImage(m.data.data(), m.data.size(), h, frame);
}

bool poseAt(const std::map<uint64_t, Pose2D>& poses, uint64_t t, Pose2D& out) {
  const auto hi = poses.lower_bound(t);
  if (hi != poses.end() && hi->first == t) {
    out = hi->second;
    return true;
  }
  if (hi == poses.end() || hi == poses.begin()) return false;
  const auto lo = std::prev(hi);
  if (hi->first - lo->first > 500000000ull) return false;  // a gap: nothing known here
  const double a = static_cast<double>(t - lo->first) / static_cast<double>(hi->first - lo->first);
  out.x = lo->second.x + a * (hi->second.x - lo->second.x);
  out.y = lo->second.y + a * (hi->second.y - lo->second.y);
  out.yaw = lo->second.yaw + a * std::remainder(hi->second.yaw - lo->second.yaw, 2 * M_PI);
  return true;
}

void ReplayScore::frame(uint64_t stamp, const std::set<std::string>& now,
                        const std::optional<Pose2D>& now_pose, double ms) {
  FrameScore f;
  static const std::set<std::string> kNone;
  const auto it = then_.codes.find(stamp);
  const std::set<std::string>& then = it == then_.codes.end() ? kNone : it->second;
  f.then = static_cast<int>(then.size());
  f.now = static_cast<int>(now.size());
  for (const auto& c : now) f.gained += !then.count(c);
  for (const auto& c : then)
    if (!now.count(c)) f.lost.push_back(c);
  auto cm = [](const Pose2D& a, const Pose2D& b) { return 100 * std::hypot(a.x - b.x, a.y - b.y); };
  Pose2D truth, fused;
  const bool has_truth = poseAt(then_.truth, stamp, truth);
  const auto tp = then_.code_pose.find(stamp);
  f.loc_then = tp != then_.code_pose.end();
  if (f.loc_then && has_truth) f.err_then = cm(tp->second, truth);
  f.loc_now = now_pose.has_value();
  if (now_pose) {
    if (has_truth) f.err_now = cm(*now_pose, truth);
    if (f.loc_then) f.disagree = cm(*now_pose, tp->second);
    if (poseAt(then_.fused, stamp, fused)) f.fused = cm(*now_pose, fused);
  }
  f.ms = ms;
  frames_[stamp] = std::move(f);
}

ReplayScore::Summary ReplayScore::summary() const {
  Summary s;
  double sum_then = 0, sum_now = 0, sum_dis = 0, sum_fused = 0;
  long n_then = 0, n_now = 0;
  std::vector<double> ms;
  ms.reserve(frames_.size());
  for (const auto& [stamp, f] : frames_) {
    ++s.frames;
    s.codes_then += f.then;
    s.codes_now += f.now;
    s.gained += f.gained;
    s.lost += static_cast<long>(f.lost.size());
    s.frames_gained += f.gained > 0;
    s.frames_lost += !f.lost.empty();
    for (const auto& c : f.lost) s.lost_at.push_back({stamp, c});
    s.localized_then += f.loc_then;
    s.localized_now += f.loc_now;
    if (f.err_then) {
      sum_then += *f.err_then;
      s.max_cm_then = std::max(s.max_cm_then, *f.err_then);
      ++n_then;
    }
    if (f.err_now) {
      sum_now += *f.err_now;
      s.max_cm_now = std::max(s.max_cm_now, *f.err_now);
      ++n_now;
    }
    if (f.disagree) {
      sum_dis += *f.disagree;
      ++s.disagree_n;
    }
    if (f.fused) {
      sum_fused += *f.fused;
      ++s.fused_n;
    }
    ms.push_back(f.ms);
  }
  s.mean_cm_then = n_then ? sum_then / n_then : 0;
  s.mean_cm_now = n_now ? sum_now / n_now : 0;
  s.disagree_cm_mean = s.disagree_n ? sum_dis / s.disagree_n : 0;
  s.fused_cm_mean = s.fused_n ? sum_fused / s.fused_n : 0;
  s.median_ms = ms.empty() ? 0 : median(ms);
  return s;
}

}  // namespace waymark::rec
