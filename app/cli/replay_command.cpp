// waymark-cli replay FILE --bench: the question a tuning console answers — "with these settings,
// would that frame have decoded?" Every recorded ceiling frame is decoded and localized again with
// the settings given, and compared with what the recording says was decoded then, and with the
// simulator's ground truth where it was recorded.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <set>

#include "cli/cli_common.h"
#include "cli/commands.h"
#include "cli/sim_mission.h"
#include "common/json.h"
#include "record/mcap_reader.h"
#include "record/ros_msgs.h"

namespace waymark::cli {
namespace {

struct Side {
  long codes = 0, frames_localized = 0;
  std::vector<double> err_cm, ms;
};

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0 : s / v.size();
}

double maxOf(const std::vector<double>& v) { return v.empty() ? 0 : *std::max_element(v.begin(), v.end()); }

// The ground truth at time t, interpolated between the recorded poses around it.
bool truthAt(const std::map<uint64_t, rec::Pose2D>& truth, uint64_t t, rec::Pose2D& out) {
  const auto hi = truth.lower_bound(t);
  if (hi == truth.end() || hi == truth.begin()) {
    if (hi != truth.end() && hi->first == t) {
      out = hi->second;
      return true;
    }
    return false;
  }
  const auto lo = std::prev(hi);
  if (hi->first - lo->first > 500000000ull) return false;  // a gap: no truth here
  const double a = static_cast<double>(t - lo->first) / static_cast<double>(hi->first - lo->first);
  out.x = lo->second.x + a * (hi->second.x - lo->second.x);
  out.y = lo->second.y + a * (hi->second.y - lo->second.y);
  out.yaw = lo->second.yaw + a * std::remainder(hi->second.yaw - lo->second.yaw, 2 * M_PI);
  return true;
}

}  // namespace

int runReplay(int argc, char** argv, int first) {
  Args a(argc, argv, first);
  std::string path, world_path, profile;
  bool bench = false, json = false, paper = false;
  while (!a.done() && a.error.empty()) {
    if (a.option("--world", &world_path) || a.option("--profile", &profile)) continue;
    if (a.option("--bench")) { bench = true; continue; }
    if (a.option("--json")) { json = true; continue; }
    if (a.option("--paper")) { paper = true; continue; }
    a.file(path);
  }
  if (a.error.empty() && path.empty()) a.error = "FILE is required";
  if (a.error.empty() && !bench) a.error = "--bench is required (replay in the console is not there yet)";
  sim::World world = sim::defaultWorld();
  loadWorldOption(a, world_path, world);
  if (!a.error.empty()) {
    std::cerr << "waymark-cli replay: " << a.error << "\n";
    return kExitUsage;
  }
  vision::QrPipelineParams vp;
  std::string settings;
  if (!pipelineSettings(paper, profile, vp, settings)) return kExitUsage;
  rec::McapReader r;
  Status st = r.open(path);
  if (!st) {
    std::cerr << "waymark-cli replay: " << st.text() << "\n";
    return kExitSomeFailed;
  }
  const uint16_t img_ch = r.channelOf("/ceiling_camera/image_raw"), info_ch = r.channelOf("/ceiling_camera/camera_info"),
                 codes_ch = r.channelOf("/ceiling_camera/codes"), pose_ch = r.channelOf("/ceiling_camera/code_pose"),
                 truth_ch = r.channelOf("/sim/ground_truth");
  if (img_ch == 0 || info_ch == 0) {
    std::cerr << "waymark-cli replay: " << path << ": no /ceiling_camera/image_raw and camera_info to replay\n";
    return kExitSomeFailed;
  }
  // What the recording says: the codes and code poses of each frame, the ground truth.
  std::map<uint64_t, std::set<std::string>> then_codes;
  std::map<uint64_t, rec::Pose2D> then_pose, truth;
  std::string then_settings = "unknown";
  if (codes_ch) {
    const auto md = r.channels().at(codes_ch).metadata.find("pipeline_settings");
    if (md != r.channels().at(codes_ch).metadata.end()) then_settings = md->second;
  }
  long bad = 0;
  st = r.readMessages([&](const rec::McapMessage& m) {
    rec::Header h;
    if (m.channel_id == codes_ch) {
      std::string camera;
      double ms = 0;
      std::vector<vision::DecodedSymbol> codes;
      if (!rec::decodeDecodedCodes(m.data.data(), m.data.size(), h, camera, ms, codes)) return ++bad, true;
      auto& set = then_codes[h.stamp_ns];
      for (const auto& c : codes) set.insert(c.text);
    } else {
      rec::Pose2D p;
      if (!rec::decodePose(m.data.data(), m.data.size(), m.channel_id == pose_ch, h, p)) return ++bad, true;
      (m.channel_id == pose_ch ? then_pose : truth)[h.stamp_ns] = p;
    }
    return true;
  }, 0, UINT64_MAX, {codes_ch, pose_ch, truth_ch});
  // The frames, decoded and localized again.
  const loc::LandmarkMap landmarks = landmarkMapOf(world);
  loc::PoseParams pp;
  pp.ceiling_height_m = world.ceiling_height_m;
  loc::CameraInfo info;
  bool have_info = false;
  Side then, now;
  long frames = 0, gained = 0, lost = 0, frames_lost = 0, frames_gained = 0;
  std::vector<double> disagree_cm;
  std::vector<std::pair<double, std::string>> lost_at;  // seconds into the recording, code
  const uint64_t t_start = r.statistics().start_time;
  st = r.readMessages([&](const rec::McapMessage& m) {
    rec::Header h;
    if (m.channel_id == info_ch) {
      have_info = rec::decodeCameraInfo(m.data.data(), m.data.size(), h, info) || have_info;
      return true;
    }
    cv::Mat image;
    if (!rec::decodeImage(m.data.data(), m.data.size(), h, image) || image.channels() != 1 || !have_info) {
      ++bad;
      return true;
    }
    ++frames;
    const auto t0 = std::chrono::steady_clock::now();
    const vision::PipelineTrace trace = vision::runQrPipeline(image, vp);
    const loc::PoseEstimate e =
        loc::poseFromCodesFull(loc::observationsFrom(trace.decoded), info, world.ceiling_camera.mount, &landmarks, pp);
    now.ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    std::set<std::string> now_set;
    for (const auto& c : trace.decoded) now_set.insert(c.text);
    const std::set<std::string>& then_set = then_codes[h.stamp_ns];
    now.codes += static_cast<long>(now_set.size());
    then.codes += static_cast<long>(then_set.size());
    long g = 0, l = 0;
    for (const auto& c : now_set) g += !then_set.count(c);
    for (const auto& c : then_set)
      if (!now_set.count(c)) {
        ++l;
        lost_at.push_back({(h.stamp_ns - t_start) * 1e-9, c});
      }
    gained += g;
    lost += l;
    frames_gained += g > 0;
    frames_lost += l > 0;
    rec::Pose2D gt;
    const bool has_truth = truthAt(truth, h.stamp_ns, gt);
    const auto tp = then_pose.find(h.stamp_ns);
    if (tp != then_pose.end()) {
      ++then.frames_localized;
      if (has_truth) then.err_cm.push_back(100 * std::hypot(tp->second.x - gt.x, tp->second.y - gt.y));
    }
    if (e.status) {
      ++now.frames_localized;
      if (has_truth) now.err_cm.push_back(100 * std::hypot(e.pose.x - gt.x, e.pose.y - gt.y));
      if (tp != then_pose.end())
        disagree_cm.push_back(100 * std::hypot(e.pose.x - tp->second.x, e.pose.y - tp->second.y));
    }
    return true;
  }, 0, UINT64_MAX, {info_ch, img_ch});
  for (const std::string& p : r.problems()) std::fprintf(stderr, "waymark-cli replay: %s: %s\n", path.c_str(), p.c_str());
  if (json) {
    std::printf("{\"file\": %s, \"frames\": %ld, \"settings_then\": %s, \"settings_now\": %s, "
                "\"codes_then\": %ld, \"codes_now\": %ld, \"gained\": %ld, \"lost\": %ld, "
                "\"frames_gained\": %ld, \"frames_lost\": %ld, \"localized_then\": %ld, \"localized_now\": %ld, "
                "\"mean_cm_then\": %s, \"mean_cm_now\": %s, \"max_cm_now\": %s, \"disagreement_cm_mean\": %s, "
                "\"median_ms_now\": %s, \"undecodable_messages\": %ld}\n",
                jsonString(path).c_str(), frames, jsonString(then_settings).c_str(), jsonString(settings).c_str(),
                then.codes, now.codes, gained, lost, frames_gained, frames_lost, then.frames_localized,
                now.frames_localized, jsonNumber(mean(then.err_cm), 3).c_str(), jsonNumber(mean(now.err_cm), 3).c_str(),
                jsonNumber(maxOf(now.err_cm), 3).c_str(), jsonNumber(mean(disagree_cm), 3).c_str(),
                jsonNumber(median(now.ms), 3).c_str(), bad);
  } else {
    std::printf("replay of %s: %ld ceiling frames; recorded with '%s', replayed with '%s'\n", path.c_str(),
                frames, then_settings.c_str(), settings.c_str());
    std::printf("%-6s %8s %10s %12s %11s\n", "", "codes", "localized", "mean_err_cm", "max_err_cm");
    std::printf("%-6s %8ld %10ld %12.3f %11.3f\n", "then", then.codes, then.frames_localized, mean(then.err_cm),
                maxOf(then.err_cm));
    std::printf("%-6s %8ld %10ld %12.3f %11.3f\n", "now", now.codes, now.frames_localized, mean(now.err_cm),
                maxOf(now.err_cm));
    std::printf("codes gained %ld (in %ld frames), lost %ld (in %ld frames); pose now vs then: mean %.3f cm "
                "over %zu frames; pipeline + pose now: median %.3f ms\n",
                gained, frames_gained, lost, frames_lost, mean(disagree_cm), disagree_cm.size(), median(now.ms));
    for (size_t i = 0; i < std::min<size_t>(5, lost_at.size()); ++i)
      std::printf("lost at %.3f s: %s\n", lost_at[i].first, lost_at[i].second.c_str());
    if (bad) std::printf("%ld message(s) could not be decoded\n", bad);
  }
  return st && r.problems().empty() && bad == 0 ? kExitOk : kExitSomeFailed;
}

}  // namespace waymark::cli
