// waymark-cli survey: the landmark map from the robot's own views. From a recording (the console's
// or `record`'s) or from a drive in the simulator; one or more codes anchored, every other code's
// pose and σ estimated (core/survey). Writes the map (YAML, with the σ) and a report; against the
// truth when it is known (the simulator, or a recording of it).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

#include "cli/cli_common.h"
#include "cli/commands.h"
#include "cli/sim_mission.h"
#include "cli/survey_drive.h"
#include "common/json.h"
#include "survey/survey.h"

namespace waymark::cli {

namespace {

struct SurveyOptions {
  DriveOptions drive{"180"};
  std::string route, out, report;
  bool json = false, world_given = false;
  survey::SurveyParams params;
};

bool readOptions(int argc, char** argv, int first, SurveyOptions& o, sim::World& world) {
  Args a(argc, argv, first);
  std::string tape_s, anchor_s;
  while (!a.done() && a.error.empty()) {
    if (a.option("--anchor", &anchor_s)) {
      survey::Anchor an;
      if (const Status st = survey::parseAnchor(anchor_s, an); !st) a.error = st.message();
      o.params.anchors.push_back(an);
      continue;
    }
    if (o.drive.take(a) || a.option("--route", &o.route) || a.option("--out", &o.out) ||
        a.option("--report", &o.report) || a.option("--payload-sigma-cm", &tape_s))
      continue;
    if (a.flag("--json", o.json)) continue;
    a.file(o.drive.recording);
  }
  o.drive.check(a);
  if (a.error.empty() && !tape_s.empty() &&
      !parseDouble(tape_s, 0.01, 1000, o.params.payload_sigma_m))
    a.error = "--payload-sigma-cm takes 0.01..1000";
  o.params.payload_sigma_m /= 100;
  if (a.error.empty() && o.drive.recording.empty() == o.route.empty())
    a.error = "give a recording (REC.mcap) or --route lawnmower, not both";
  if (a.error.empty() && !o.route.empty() && o.route != "lawnmower")
    a.error = "--route takes lawnmower";
  o.world_given = !o.drive.world_path.empty();
  loadWorldOption(a, o.drive.world_path, world);
  if (!a.error.empty()) {
    std::cerr << "waymark-cli survey: " << a.error << "\n";
    return false;
  }
  return true;
}

/// The surveyed codes against the world's, in the anchor's frame.
struct Truth {
  int n = 0;
  double mean_cm = 0, max_cm = 0, mean_yaw_deg = 0, max_yaw_deg = 0;
  double nrms_xy = 0, nrms_yaw = 0;  // RMS of the errors over their σ
  /// The map's shape: the errors left after the rigid transform that best fits the surveyed
  /// codes onto the world's (a map turned or shifted as a whole guides a robot as well).
  double shape_mean_cm = 0, shape_max_cm = 0;
};

Truth compare(const survey::SurveyResult& r, const loc::LandmarkMap& truth,
              std::vector<std::string>& rows) {
  Truth t;
  double sum_z2 = 0, sum_zy2 = 0;
  for (const survey::SurveyedCode& c : r.codes) {
    const loc::Landmark* w = truth.find(c.id);
    if (!w || c.anchored) continue;
    const double dx = c.landmark.x - w->x, dy = c.landmark.y - w->y;
    const double e = 100 * std::hypot(dx, dy);
    const double ey = std::abs(std::remainder(c.landmark.yaw_rad - w->yaw_rad, 2 * M_PI));
    ++t.n;
    t.mean_cm += e;
    t.max_cm = std::max(t.max_cm, e);
    t.mean_yaw_deg += ey * 180 / M_PI;
    t.max_yaw_deg = std::max(t.max_yaw_deg, ey * 180 / M_PI);
    if (c.landmark.sigma_x > 0 && c.landmark.sigma_y > 0 && c.landmark.sigma_yaw_rad > 0) {
      sum_z2 += std::pow(dx / c.landmark.sigma_x, 2) + std::pow(dy / c.landmark.sigma_y, 2);
      sum_zy2 += std::pow(ey / c.landmark.sigma_yaw_rad, 2);
    }
    char buf[160];
    std::snprintf(buf, sizeof buf, "%5ld %9.2f %9.3f %9.2f %9.2f", c.id, e * 10, ey * 180 / M_PI,
                  dx / std::max(c.landmark.sigma_x, 1e-9), dy / std::max(c.landmark.sigma_y, 1e-9));
    rows.push_back(buf);
  }
  std::vector<cv::Point2d> from, to;
  for (const survey::SurveyedCode& c : r.codes)
    if (const loc::Landmark* w = truth.find(c.id)) {
      from.push_back({c.landmark.x, c.landmark.y});
      to.push_back({w->x, w->y});
    }
  if (from.size() >= 2) {
    const loc::Pose2D fit = loc::rigidFit(from, to, std::vector<double>(from.size(), 1.0));
    const double cs = std::cos(fit.yaw), sn = std::sin(fit.yaw);
    for (size_t i = 0; i < from.size(); ++i) {
      const cv::Point2d m(fit.x + cs * from[i].x - sn * from[i].y,
                          fit.y + sn * from[i].x + cs * from[i].y);
      const double e = 100 * cv::norm(m - to[i]);
      t.shape_mean_cm += e / from.size();
      t.shape_max_cm = std::max(t.shape_max_cm, e);
    }
  }
  if (t.n) {
    t.mean_cm /= t.n;
    t.mean_yaw_deg /= t.n;
    t.nrms_xy = std::sqrt(sum_z2 / (2.0 * t.n));
    t.nrms_yaw = std::sqrt(sum_zy2 / t.n);
  }
  return t;
}

void printReport(std::ostream& o, const survey::SurveyResult& r, const std::string& source) {
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "survey of %s: %d frames, %zu codes from %d sightings; odometry scale %+.4f %%, "
                "turn scale %+.4f %%; variance factor %.3f; solved in %.0f ms (%d iterations) + "
                "covariance %.0f ms\n",
                source.c_str(), r.frames, r.codes.size(), r.sightings, 100 * r.odo_scale,
                100 * r.odo_yaw_scale, r.variance_factor, r.solve_ms, r.iterations,
                r.covariance_ms);
  o << buf;
  std::snprintf(buf, sizeof buf, "%5s %9s %9s %8s %7s %7s %8s %6s %6s %8s %8s  %s\n", "id", "x_m",
                "y_m", "yaw_deg", "sx_mm", "sy_mm", "syaw_deg", "views", "sides", "rms_mm",
                "max_mm", "anchor / payload / advice");
  o << buf;
  for (const survey::SurveyedCode& c : r.codes) {
    std::string tail = c.anchored ? "anchor" : "";
    if (c.payload) {
      const double d = std::hypot(c.payload->x - c.landmark.x, c.payload->y - c.landmark.y);
      char p[64];
      std::snprintf(p, sizeof p, "%spayload %.1f cm off", tail.empty() ? "" : "; ", 100 * d);
      tail += p;
    }
    if (!c.advice.empty()) tail += (tail.empty() ? "" : "; ") + c.advice;
    if (c.outlier_views) tail += "; " + std::to_string(c.outlier_views) + " outlier view(s)";
    std::snprintf(
        buf, sizeof buf, "%5ld %9.4f %9.4f %8.3f %7.2f %7.2f %8.3f %6d %6d %8.2f %8.2f  %s\n", c.id,
        c.landmark.x, c.landmark.y, c.landmark.yaw_rad * 180 / M_PI, 1000 * c.landmark.sigma_x,
        1000 * c.landmark.sigma_y, c.landmark.sigma_yaw_rad * 180 / M_PI, c.views, c.sides,
        1000 * c.rms_m, 1000 * c.max_m, tail.c_str());
    o << buf;
  }
  for (const std::string& n : r.notes) o << "note: " << n << "\n";
}

}  // namespace

int runSurvey(int argc, char** argv, int first) {
  SurveyOptions opt;
  sim::World world = sim::defaultWorld();
  if (!readOptions(argc, argv, first, opt, world)) return kExitUsage;
  vision::QrPipelineParams vp;
  std::string settings;
  if (!pipelineSettings(false, opt.drive.profile, vp, settings)) return kExitUsage;
  std::vector<DrivenFrame> driven;
  loc::CameraInfo cam;
  const auto t0 = std::chrono::steady_clock::now();
  if (!collectFrames(opt.drive, world, vp, driven, cam)) return kExitSomeFailed;
  const double drive_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // The codes' sizes are the world's (the sheets printed); their poses are what is surveyed.
  const loc::LandmarkMap truth = landmarkMapOf(world);
  const std::vector<survey::Frame> frames =
      surveyFrames(driven, cam, world.ceiling_camera.mount, world.ceiling_height_m, &truth);
  const survey::SurveyResult r = survey::solveSurvey(frames, opt.params);
  if (!r.status) {
    std::cerr << "waymark-cli survey: " << r.status.text() << "\n";
    for (const std::string& n : r.notes) std::cerr << "  " << n << "\n";
    return kExitSomeFailed;
  }
  const std::string source = opt.drive.recording.empty()
                                 ? "a " + std::to_string(static_cast<int>(opt.drive.duration)) +
                                       " s lawnmower drive in " + world.name
                                 : opt.drive.recording;
  std::ostringstream report;
  printReport(report, r, source);
  report << "frames decoded in " << static_cast<int>(drive_s) << " s\n";
  // Against the truth: the simulator's codes (a drive, or a recording of the simulator).
  bool has_truth = opt.drive.recording.empty() || opt.world_given;
  if (!opt.drive.recording.empty() && !has_truth)
    for (const DrivenFrame& d : driven) has_truth = has_truth || d.has_truth;
  Truth t;
  if (has_truth) {
    std::vector<std::string> rows;
    t = compare(r, truth, rows);
    report << "\nagainst the world's codes (" << t.n << " surveyed, anchors left out):\n"
           << "   id    err_mm   yaw_deg      zx        zy\n";
    for (const std::string& row : rows) report << row << "\n";
    char buf[640];
    std::snprintf(buf, sizeof buf,
                  "position error: mean %.3f cm, max %.3f cm; yaw error: mean %.3f deg, max %.3f "
                  "deg; errors over sigma: RMS %.2f (position), %.2f (yaw)\n"
                  "the map's shape (after the best rigid fit onto the world's codes): mean %.3f "
                  "cm, max %.3f cm\n"
                  "targets (issue 32): mean <= 1.0 cm, max <= 3 cm, yaw <= 0.5 deg, RMS of "
                  "errors over sigma 0.7..1.4\n",
                  t.mean_cm, t.max_cm, t.mean_yaw_deg, t.max_yaw_deg, t.nrms_xy, t.nrms_yaw,
                  t.shape_mean_cm, t.shape_max_cm);
    report << buf;
  }
  if (!opt.out.empty()) {
    if (const Status st = r.map().save(opt.out); !st) {
      std::cerr << "waymark-cli survey: " << st.text() << "\n";
      return kExitSomeFailed;
    }
    report << "map written to " << opt.out << "\n";
  }
  if (!opt.report.empty()) {
    std::ofstream f(opt.report);
    f << report.str();
    if (!f) {
      std::cerr << "waymark-cli survey: cannot write " << opt.report << "\n";
      return kExitSomeFailed;
    }
  }
  if (opt.json) {
    std::printf(
        "{\"frames\": %d, \"codes\": %zu, \"sightings\": %d, \"solve_ms\": %s, \"odo_scale\": %s, "
        "\"turn_scale\": %s, \"truth\": %s, \"mean_cm\": %s, \"max_cm\": %s, \"mean_yaw_deg\": "
        "%s, \"max_yaw_deg\": %s, \"nrms_xy\": %s, \"nrms_yaw\": %s, \"shape_mean_cm\": %s, "
        "\"shape_max_cm\": %s}\n",
        r.frames, r.codes.size(), r.sightings, jsonNumber(r.solve_ms, 1).c_str(),
        jsonNumber(r.odo_scale, 6).c_str(), jsonNumber(r.odo_yaw_scale, 6).c_str(),
        has_truth ? "true" : "false", jsonNumber(t.mean_cm, 4).c_str(),
        jsonNumber(t.max_cm, 4).c_str(), jsonNumber(t.mean_yaw_deg, 4).c_str(),
        jsonNumber(t.max_yaw_deg, 4).c_str(), jsonNumber(t.nrms_xy, 3).c_str(),
        jsonNumber(t.nrms_yaw, 3).c_str(), jsonNumber(t.shape_mean_cm, 4).c_str(),
        jsonNumber(t.shape_max_cm, 4).c_str());
  } else {
    std::cout << report.str();
  }
  return kExitOk;
}

}  // namespace waymark::cli
