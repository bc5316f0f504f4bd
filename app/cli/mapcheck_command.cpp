// waymark-cli bench-mapcheck: the map check against codes that moved. The simulator's world has
// codes moved (--move) and turned (--turn) while the map keeps them where they were; the robot
// drives the lawnmower and every ceiling frame goes through localization and the map check. How
// long after the robot first saw each altered code it was flagged, and every code flagged that
// was not altered (a false alarm), in one run. Also on a recording with a map (--map).
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <set>

#include "cli/cli_common.h"
#include "cli/commands.h"
#include "cli/sim_mission.h"
#include "cli/survey_drive.h"
#include "common/json.h"
#include "survey/map_check.h"

namespace waymark::cli {

namespace {

struct CheckOptions {
  DriveOptions drive{"600"};
  std::string map_path;
  bool json = false;
  std::map<long, cv::Point2d> moves;
  std::map<long, double> turns;  // degrees
};

bool parseAlteration(const std::string& s, bool turn, CheckOptions& o) {
  const size_t eq = s.find('=');
  int id = 0;
  if (eq == std::string::npos || !parseInt(s.substr(0, eq), 0, 999999999, id)) return false;
  double a = 0, b = 0;
  char tail = 0;
  if (turn) {
    if (std::sscanf(s.c_str() + eq + 1, "%lf%c", &a, &tail) != 1 || !std::isfinite(a)) return false;
    o.turns[id] = a;
  } else {
    if (std::sscanf(s.c_str() + eq + 1, "%lf,%lf%c", &a, &b, &tail) != 2 || !std::isfinite(a) ||
        !std::isfinite(b))
      return false;
    o.moves[id] = {a, b};
  }
  return true;
}

bool readOptions(int argc_in, char** argv_in, int first, CheckOptions& o, sim::World& world) {
  // --move and --turn, each given any number of times, first.
  std::vector<char*> rest{argv_in, argv_in + first};
  for (int i = first; i < argc_in; ++i) {
    const std::string s = argv_in[i];
    const bool move = s == "--move", turn = s == "--turn";
    if ((move || turn) && i + 1 < argc_in) {
      if (!parseAlteration(argv_in[i + 1], turn, o)) {
        std::cerr << "waymark-cli bench-mapcheck: " << s << " takes "
                  << (turn ? "ID=DEGREES" : "ID=DX,DY (metres)") << ", not " << argv_in[i + 1]
                  << "\n";
        return false;
      }
      ++i;
      continue;
    }
    rest.push_back(argv_in[i]);
  }
  Args a(static_cast<int>(rest.size()), rest.data(), first);
  while (!a.done() && a.error.empty()) {
    if (o.drive.take(a) || a.option("--map", &o.map_path)) continue;
    if (a.flag("--json", o.json)) continue;
    a.file(o.drive.recording);
  }
  o.drive.check(a);
  if (a.error.empty() && !o.drive.recording.empty() && o.map_path.empty())
    a.error = "a recording is checked against a map: --map MAP.yaml";
  loadWorldOption(a, o.drive.world_path, world);
  if (!a.error.empty()) {
    std::cerr << "waymark-cli bench-mapcheck: " << a.error << "\n";
    return false;
  }
  return true;
}

/// The altered codes: when first seen, when flagged; every false alarm. The exit status.
int report(const CheckOptions& opt, const std::vector<DrivenFrame>& driven,
           std::map<long, double>& first_seen, std::map<long, double>& flagged_at,
           std::map<long, std::string>& text) {
  const double t0 = driven.empty() ? 0 : driven.front().t;
  std::set<long> altered;
  for (const auto& [id, m] : opt.moves) altered.insert(id);
  for (const auto& [id, t] : opt.turns) altered.insert(id);
  int caught = 0, false_alarms = 0;
  double worst_delay = 0;
  if (!opt.json)
    std::printf("map check over %.0f s (%zu frames): %zu code(s) altered\n",
                driven.empty() ? 0.0 : driven.back().t - t0, driven.size(), altered.size());
  for (long id : altered) {
    const bool seen = first_seen.count(id), flagged = flagged_at.count(id);
    const double delay = flagged && seen ? flagged_at[id] - first_seen[id] : -1;
    caught += flagged;
    worst_delay = std::max(worst_delay, delay);
    if (!opt.json)
      std::printf("  code %ld (%s): first seen at %s, flagged %s: %s\n", id,
                  opt.moves.count(id) ? "moved" : "turned",
                  seen ? (std::to_string(first_seen[id]).substr(0, 6) + " s").c_str() : "never",
                  flagged ? (std::to_string(delay).substr(0, 5) + " s later").c_str() : "never",
                  flagged ? text[id].c_str() : "-");
  }
  for (const auto& [id, t] : flagged_at)
    if (!altered.count(id)) {
      ++false_alarms;
      if (!opt.json) std::printf("  FALSE ALARM at %.1f s: %s\n", t, text[id].c_str());
    }
  if (opt.json) {
    std::printf(
        "{\"frames\": %zu, \"altered\": %zu, \"caught\": %d, \"worst_delay_s\": %s, "
        "\"false_alarms\": %d}\n",
        driven.size(), altered.size(), caught, jsonNumber(worst_delay, 2).c_str(), false_alarms);
  } else {
    std::printf(
        "caught %d of %zu, the latest %.1f s after the robot first saw it; %d false "
        "alarm(s)\ntargets (issue 32): each flagged within 10 s of driving under it, no "
        "other code flagged in a 10-minute drive\n",
        caught, altered.size(), worst_delay, false_alarms);
  }
  return caught == static_cast<int>(altered.size()) && false_alarms == 0 ? kExitOk
                                                                         : kExitSomeFailed;
}

}  // namespace

int runBenchMapCheck(int argc, char** argv, int first) {
  CheckOptions opt;
  sim::World world = sim::defaultWorld();
  if (!readOptions(argc, argv, first, opt, world)) return kExitUsage;
  loc::LandmarkMap map = landmarkMapOf(world);  // where the codes were put: the map keeps it
  if (!opt.map_path.empty())
    if (const Status st = map.load(opt.map_path); !st) {
      std::cerr << "waymark-cli bench-mapcheck: --map: " << st.text() << "\n";
      return kExitUsage;
    }
  // The world's codes altered after the map was made; their payloads stay as printed.
  for (sim::CeilingLandmark& l : world.landmarks) {
    if (const auto it = opt.moves.find(l.id); it != opt.moves.end()) {
      l.x += it->second.x;
      l.y += it->second.y;
    }
    if (const auto it = opt.turns.find(l.id); it != opt.turns.end()) l.yaw_deg += it->second;
  }
  vision::QrPipelineParams vp;
  std::string settings;
  if (!pipelineSettings(false, opt.drive.profile, vp, settings)) return kExitUsage;
  std::vector<DrivenFrame> driven;
  loc::CameraInfo cam;
  if (!collectFrames(opt.drive, world, vp, driven, cam)) return kExitSomeFailed;
  loc::PoseParams pp;
  pp.ceiling_height_m = world.ceiling_height_m;
  survey::MapCheck check;
  std::map<long, double> first_seen, flagged_at;
  std::map<long, std::string> text;
  const double t0 = driven.empty() ? 0 : driven.front().t;
  for (const DrivenFrame& d : driven) {
    const loc::PoseEstimate e =
        loc::poseFromCodesFull(d.codes, cam, world.ceiling_camera.mount, &map, pp);
    for (const loc::SingleCodePose& c : e.single) first_seen.emplace(c.id, d.t - t0);
    for (const survey::MapFlag& f : check.frame(d.odom, e.single)) {
      flagged_at.emplace(f.id, d.t - t0);
      text[f.id] = f.text;
    }
  }
  return report(opt, driven, first_seen, flagged_at, text);
}

}  // namespace waymark::cli
