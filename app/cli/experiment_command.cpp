// waymark-cli experiment wall: the paper's wall-target experiment re-run in the simulator, both
// servo controllers over the same random starts, printed beside the paper's figures.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <random>
#include <sstream>

#include "cli/cli_common.h"
#include "cli/commands.h"
#include "cli/sim_mission.h"
#include "common/json.h"
#include "servo/mission_driver.h"
#include "sim/wall_trial.h"

namespace waymark::cli {

namespace {

struct Summary {
  std::string controller;
  int trials = 0, identified = 0, reached = 0, grasped = 0, acted = 0, data_errors = 0, reads = 0;
  long raw_modules = 0, raw_errors = 0;
  double read_ms = 0, marker_ms = 0;
  int frames = 0;
  std::vector<double> align_s;
  std::vector<std::string> failures;

  void add(const sim::WallTrialResult& r, int k) {
    ++trials;
    identified += r.identified;
    reached += r.reached;
    grasped += r.grasped;
    acted += r.acted;
    data_errors += r.data_error;
    reads += r.read_images;
    read_ms += r.read_ms_total;
    marker_ms += r.marker_ms_total;
    frames += r.frames;
    raw_modules += r.raw_modules;
    raw_errors += r.raw_module_errors;
    if (r.time_to_align_s >= 0) align_s.push_back(r.time_to_align_s);
    if (!r.acted) failures.push_back("trial " + std::to_string(k) + ": " + r.reason);
  }
  double rate(int n) const { return trials ? double(n) / trials : 0; }
  double rawRate() const { return raw_modules ? double(raw_errors) / raw_modules : 0; }
  double dataRate() const {
    return identified + data_errors ? double(data_errors) / (identified + data_errors) : 0;
  }
  double msPerImage() const { return reads ? read_ms / reads : 0; }
  std::string json() const {
    std::ostringstream o;
    o << "{\"controller\": " << jsonString(controller) << ", \"trials\": " << trials
      << ", \"identification_success_rate\": " << jsonNumber(rate(identified), 4)
      << ", \"raw_module_error_rate\": " << jsonNumber(rawRate(), 5)
      << ", \"data_error_rate\": " << jsonNumber(dataRate(), 4)
      << ", \"ms_per_image\": " << jsonNumber(msPerImage(), 3)
      << ", \"marker_ms_per_frame\": " << jsonNumber(frames ? marker_ms / frames : 0, 3)
      << ", \"mission_success_rate\": " << jsonNumber(rate(acted), 4)
      << ", \"reached_rate\": " << jsonNumber(rate(reached), 4)
      << ", \"grasped_rate\": " << jsonNumber(rate(grasped), 4)
      << ", \"median_time_to_align_s\": " << jsonNumber(align_s.empty() ? -1 : median(align_s), 2)
      << "}";
    return o.str();
  }
};

/// --set group.key=value on the marker, servo and mission tables; false (with `error`) when the
/// key is unknown, the value is not a number or lies outside the row's range.
template <class P>
bool setRow(const ParamGroup<P>& g, P& target, const std::string& key, double v, std::string& error,
            bool& found) {
  for (const auto& spec : g.specs) {
    if (g.key + "." + spec.info.key != key) continue;
    found = true;
    if (!(v >= spec.info.min && v <= spec.info.max)) {
      error = key + " must lie in [" + jsonNumber(spec.info.min, 6) + ", " +
              jsonNumber(spec.info.max, 6) + "]";
      return false;
    }
    spec.set(target, v);
    return true;
  }
  return true;
}

bool applySetting(const std::string& kv, marker::MarkerParams& mk, servo::MissionParams& mp,
                  std::string& error) {
  const size_t eq = kv.find('=');
  if (eq == std::string::npos) {
    error = "--set takes group.key=value";
    return false;
  }
  const std::string key = kv.substr(0, eq), val = kv.substr(eq + 1);
  char* end = nullptr;
  const double v = std::strtod(val.c_str(), &end);
  if (val.empty() || *end != '\0' || !std::isfinite(v)) {
    error = "--set " + key + ": '" + val + "' is not a number";
    return false;
  }
  bool found = false;
  if (!setRow(marker::markerParamGroup(), mk, key, v, error, found) ||
      !setRow(servo::servoParamGroup(), mp.servo, key, v, error, found) ||
      !setRow(servo::missionParamGroup(), mp, key, v, error, found))
    return false;
  if (!found) error = "--set: no parameter " + key + " (marker.*, servo.*, mission.*)";
  return found;
}

/// The same random starts for every controller: 0.5–2 m from the code, sideways up to 0.35 × that
/// distance, heading ±25° off the target (it may start outside the view: SEARCH finds it),
/// exposure 0.6–1.6 ms (lighting).
std::vector<sim::WallTrialSpec> randomStarts(int trials, int seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(0, 1);
  std::vector<sim::WallTrialSpec> specs(trials);
  for (int k = 0; k < trials; ++k) {
    auto& s = specs[k];
    s.distance_m = 0.5 + 1.5 * U(rng);
    s.lateral_m = (2 * U(rng) - 1) * 0.35 * s.distance_m;
    s.heading_deg = (2 * U(rng) - 1) * 25;
    s.exposure_ms = 0.6 + U(rng);
    s.seed = seed * 1000003ull + k;
  }
  return specs;
}

/// The experiment's table: the paper's figures beside each controller's.
void printTable(const std::vector<Summary>& sums) {
  std::printf("%-28s %14s", "", "paper (2012)");
  for (const auto& s : sums) std::printf(" %14s", s.controller.c_str());
  std::printf("\n%-28s %14s", "trials", "179");
  for (const auto& s : sums) std::printf(" %14d", s.trials);
  std::printf("\n%-28s %14s", "identification successes", "135 (75.4%)");
  for (const auto& s : sums) {
    char b[32];
    std::snprintf(b, sizeof b, "%d (%.1f%%)", s.identified, 100 * s.rate(s.identified));
    std::printf(" %14s", b);
  }
  std::printf("\n%-28s %14s", "data error after RS", "4.038%");
  for (const auto& s : sums) std::printf(" %13.3f%%", 100 * s.dataRate());
  std::printf("\n%-28s %14s", "raw module error (pre-RS)", "-");
  for (const auto& s : sums) std::printf(" %13.3f%%", 100 * s.rawRate());
  std::printf("\n%-28s %14s", "ms per image (identify)", "400");
  for (const auto& s : sums) std::printf(" %14.2f", s.msPerImage());
  std::printf("\n%-28s %14s", "marker ms per frame", "-");
  for (const auto& s : sums) std::printf(" %14.2f", s.frames ? s.marker_ms / s.frames : 0);
  std::printf("\n%-28s %14s", "reached (aligned)", "-");
  for (const auto& s : sums) std::printf(" %13.1f%%", 100 * s.rate(s.reached));
  std::printf("\n%-28s %14s", "grasped", "-");
  for (const auto& s : sums) std::printf(" %13.1f%%", 100 * s.rate(s.grasped));
  std::printf("\n%-28s %14s", "mission success (acted)", "-");
  for (const auto& s : sums) std::printf(" %13.1f%%", 100 * s.rate(s.acted));
  std::printf("\n%-28s %14s", "median time to align (s)", "-");
  for (const auto& s : sums) std::printf(" %14.1f", s.align_s.empty() ? -1 : median(s.align_s));
  std::printf("\n");
}

}  // namespace

int runExperiment(int argc, char** argv, int first) {
  Args a(argc, argv, first);
  std::string what, trials_s, seed_s, controller = "both", world_path;
  bool json = false, failures = false;
  std::vector<std::string> settings;
  if (!a.done()) what = a.next();
  while (!a.done() && a.error.empty()) {
    if (a.option("--trials", &trials_s) || a.option("--seed", &seed_s) ||
        a.option("--controller", &controller) || a.option("--world", &world_path))
      continue;
    if (a.flag("--json", json)) continue;
    if (a.flag("--failures", failures)) continue;
    std::string kv;
    if (a.option("--set", &kv)) {
      settings.push_back(kv);
      continue;
    }
    a.error = "unknown argument " + a.peek();
  }
  int trials = 179, seed = 1;
  if (a.error.empty() && what != "wall") a.error = "only 'experiment wall' exists";
  if (a.error.empty() && !trials_s.empty() && !parseInt(trials_s, 1, 100000, trials))
    a.error = "--trials takes 1–100000";
  if (a.error.empty() && !seed_s.empty() && !parseInt(seed_s, 0, 1 << 30, seed))
    a.error = "--seed takes a whole number";
  if (a.error.empty() && controller != "paper" && controller != "proportional" &&
      controller != "both")
    a.error = "--controller is paper, proportional or both";
  sim::World world = sim::defaultWorld();
  loadWorldOption(a, world_path, world);
  if (a.error.empty() && world.targets.empty()) a.error = "the world has no wall target";
  if (!a.error.empty()) {
    std::cerr << "waymark-cli experiment: " << a.error << "\n"
              << "usage: waymark-cli experiment wall [--trials 179] [--seed S] [--controller "
                 "paper|proportional|both]\n"
                 "                                   [--world FILE] [--set group.key=value]... "
                 "[--failures] [--json]\n"
                 "--set tunes a row of the marker, servo or mission tables, e.g. --set "
                 "servo.gain_v=1.2\n";
    return kExitUsage;
  }
  const std::vector<sim::WallTrialSpec> specs = randomStarts(trials, seed);
  std::vector<servo::ControllerKind> kinds;
  if (controller != "proportional") kinds.push_back(servo::ControllerKind::kPaper);
  if (controller != "paper") kinds.push_back(servo::ControllerKind::kProportional);
  std::vector<Summary> sums;
  for (auto kind : kinds) {
    Summary s;
    s.controller = servo::controllerName(kind);
    servo::MissionParams mp = sim::wallMissionParams(world, 0, kind);
    marker::MarkerParams mk;
    for (const auto& kv : settings) {
      std::string error;
      if (!applySetting(kv, mk, mp, error)) {
        std::cerr << "waymark-cli experiment: " << error << "\n";
        return kExitUsage;
      }
    }
    mp.servo.controller = kind;
    for (int k = 0; k < trials; ++k) {
      sim::WallTrialSpec spec = specs[k];
      // The paper's controller acts every 200 ms: frames in between would change nothing.
      spec.frame_hz = kind == servo::ControllerKind::kPaper ? 5 : 15;
      s.add(sim::runWallTrial(world, spec, mp, mk), k);
    }
    sums.push_back(std::move(s));
  }
  if (json) {
    // Top-level keys: Waymark's own (proportional) controller when both ran.
    const Summary& main = sums.back();
    std::string body = main.json();
    body.pop_back();
    std::cout << body << ", \"seed\": " << seed
              << ", \"mission_driver\": " << jsonString(servo::MissionDriver::kPath)
              << ", \"controllers\": {";
    for (size_t i = 0; i < sums.size(); ++i)
      std::cout << (i ? ", " : "") << jsonString(sums[i].controller) << ": " << sums[i].json();
    std::cout << "}}\n";
    return kExitOk;
  }
  std::printf("wall-target experiment: %d trials (seed %d), world '%s', 0.5-2 m starts\n", trials,
              seed, world.name.c_str());
  std::printf("mission run by %s\n\n", servo::MissionDriver::kPath);
  printTable(sums);
  if (failures)
    for (const auto& s : sums)
      for (const auto& f : s.failures) std::printf("%s %s\n", s.controller.c_str(), f.c_str());
  return kExitOk;
}

}  // namespace waymark::cli
