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

#include "bus/topics.h"
#include "cli/cli_common.h"
#include "cli/commands.h"
#include "cli/sim_mission.h"
#include "common/json.h"
#include "record/mcap_reader.h"
#include "record/replay.h"

namespace waymark::cli {

namespace {

/// The replay's score: as JSON, or as a table with the first codes lost.
void printReplay(const std::string& path, const rec::ReplayScore::Summary& s,
                 const std::string& then_settings, const std::string& settings, long bad,
                 uint64_t t_start, bool json) {
  if (json) {
    std::printf(
        "{\"file\": %s, \"frames\": %ld, \"settings_then\": %s, \"settings_now\": %s, "
        "\"codes_then\": %ld, \"codes_now\": %ld, \"gained\": %ld, \"lost\": %ld, "
        "\"frames_gained\": %ld, \"frames_lost\": %ld, \"localized_then\": %ld, \"localized_now\": "
        "%ld, "
        "\"mean_cm_then\": %s, \"mean_cm_now\": %s, \"max_cm_now\": %s, \"disagreement_cm_mean\": "
        "%s, "
        "\"median_ms_now\": %s, \"undecodable_messages\": %ld}\n",
        jsonString(path).c_str(), s.frames, jsonString(then_settings).c_str(),
        jsonString(settings).c_str(), s.codes_then, s.codes_now, s.gained, s.lost, s.frames_gained,
        s.frames_lost, s.localized_then, s.localized_now, jsonNumber(s.mean_cm_then, 3).c_str(),
        jsonNumber(s.mean_cm_now, 3).c_str(), jsonNumber(s.max_cm_now, 3).c_str(),
        jsonNumber(s.disagree_cm_mean, 3).c_str(), jsonNumber(s.median_ms, 3).c_str(), bad);
  } else {
    std::printf("replay of %s: %ld ceiling frames; recorded with '%s', replayed with '%s'\n",
                path.c_str(), s.frames, then_settings.c_str(), settings.c_str());
    std::printf("%-6s %8s %10s %12s %11s\n", "", "codes", "localized", "mean_err_cm", "max_err_cm");
    std::printf("%-6s %8ld %10ld %12.3f %11.3f\n", "then", s.codes_then, s.localized_then,
                s.mean_cm_then, s.max_cm_then);
    std::printf("%-6s %8ld %10ld %12.3f %11.3f\n", "now", s.codes_now, s.localized_now,
                s.mean_cm_now, s.max_cm_now);
    std::printf(
        "codes gained %ld (in %ld frames), lost %ld (in %ld frames); pose now vs then: mean %.3f "
        "cm "
        "over %zu frames; pipeline + pose now: median %.3f ms\n",
        s.gained, s.frames_gained, s.lost, s.frames_lost, s.disagree_cm_mean,
        static_cast<size_t>(s.disagree_n), s.median_ms);
    for (size_t i = 0; i < std::min<size_t>(5, s.lost_at.size()); ++i)
      std::printf("lost at %.3f s: %s\n", (s.lost_at[i].first - t_start) * 1e-9,
                  s.lost_at[i].second.c_str());
    if (bad) std::printf("%ld message(s) could not be decoded\n", bad);
  }
}

}  // namespace

int runReplay(int argc, char** argv, int first) {
  Args a(argc, argv, first);
  std::string path, world_path, profile;
  bool bench = false, json = false, paper = false;
  while (!a.done() && a.error.empty()) {
    if (a.option("--world", &world_path) || a.option("--profile", &profile)) continue;
    if (a.flag("--bench", bench)) continue;
    if (a.flag("--json", json)) continue;
    if (a.flag("--paper", paper)) continue;
    a.file(path);
  }
  if (a.error.empty() && path.empty()) a.error = "FILE is required";
  if (a.error.empty() && !bench)
    a.error = "--bench is required (to replay in the console: waymark --replay FILE)";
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
  // The frames as recorded: raw, or compressed (png, jpeg) by image_transport's convention.
  const rec::CameraChannels ch = rec::cameraChannels(r, "ceiling_camera");
  if (!ch.ok()) {
    std::cerr
        << "waymark-cli replay: " << path
        << ": no /ceiling_camera/image_raw (or image_raw/compressed) and camera_info to replay\n";
    return kExitSomeFailed;
  }
  // What the recording says: the codes and code poses of each frame, the ground truth.
  rec::RecordedResults then;
  st = rec::loadRecordedResults(r, "ceiling_camera", then);
  long bad = then.undecodable;
  // The frames, decoded and localized again.
  const loc::LandmarkMap landmarks = landmarkMapOf(world);
  loc::PoseParams pp;
  pp.ceiling_height_m = world.ceiling_height_m;
  loc::CameraInfo info;
  bool have_info = false;
  rec::ReplayScore score(then);
  const uint64_t t_start = r.statistics().start_time;
  st = r.readMessages(
      [&](const rec::McapMessage& m) {
        rec::Header h;
        if (m.channel_id == ch.info) {
          have_info = rec::decodeCameraInfo(m.data.data(), m.data.size(), h, info) || have_info;
          return true;
        }
        cv::Mat image;
        if (!ch.decode(m, h, image) || image.channels() != 1 || !have_info) {
          ++bad;
          return true;
        }
        const auto t0 = std::chrono::steady_clock::now();
        const vision::PipelineTrace trace = vision::runQrPipeline(image, vp);
        const loc::PoseEstimate e = loc::poseFromCodesFull(
            loc::observationsFrom(trace.decoded), info, world.ceiling_camera.mount, &landmarks, pp);
        const double ms =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                .count();
        std::set<std::string> now_set;
        for (const auto& c : trace.decoded) now_set.insert(c.text);
        score.frame(h.stamp_ns, now_set,
                    e.status ? std::optional<rec::Pose2D>(e.pose) : std::nullopt, ms);
        return true;
      },
      0, UINT64_MAX, {ch.info, ch.image});
  const rec::ReplayScore::Summary s = score.summary();
  const std::string& then_settings = then.settings;
  for (const std::string& p : r.problems())
    std::fprintf(stderr, "waymark-cli replay: %s: %s\n", path.c_str(), p.c_str());
  printReplay(path, s, then_settings, settings, bad, t_start, json);
  return st && r.problems().empty() && bad == 0 ? kExitOk : kExitSomeFailed;
}

}  // namespace waymark::cli
