#include "survey/survey.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <set>

#include <ceres/ceres.h>

#include "common/parse.h"
#include "loc/pose_filter.h"

namespace waymark::survey {

namespace {

double wrap(double a) {
  return std::remainder(a, 2 * M_PI);
}

template <class T>
T wrapT(const T& a) {
  return ceres::atan2(ceres::sin(a), ceres::cos(a));
}

using loc::between;
using loc::compose;

loc::Pose2D inverse(const loc::Pose2D& a) {
  return between(a, {});
}

cv::Point2d apply(const loc::Pose2D& T, const cv::Point2d& p) {
  const double c = std::cos(T.yaw), s = std::sin(T.yaw);
  return {T.x + c * p.x - s * p.y, T.y + s * p.x + c * p.y};
}

// A sighting's points: the code's points taken through the code's pose to the world and back
// through the robot's pose to its base frame, against where the camera measured them; each in σ.
struct SightingCost {
  const Sighting* s;
  double inv_sigma;
  template <class T>
  bool operator()(const T* robot, const T* code, T* r) const {
    const T cr = ceres::cos(robot[2]), sr = ceres::sin(robot[2]);
    const T cc = ceres::cos(code[2]), sc = ceres::sin(code[2]);
    for (size_t k = 0; k < s->base.size(); ++k) {
      const T wx = code[0] + cc * s->local[k].x - sc * s->local[k].y;
      const T wy = code[1] + sc * s->local[k].x + cc * s->local[k].y;
      const T dx = wx - robot[0], dy = wy - robot[1];
      const double w = std::sqrt(s->weight[k]) * inv_sigma;
      r[2 * k] = (cr * dx + sr * dy - s->base[k].x) * w;
      r[2 * k + 1] = (-sr * dx + cr * dy - s->base[k].y) * w;
    }
    return true;
  }
};

// Odometry between two frames: its chord in the first frame's heading and its turn, corrected by
// the scale errors (odometry = (1 + s) · truth; the chord turns by half the turn's error).
struct OdometryCost {
  double dx, dy, turn;  // the odometry's chord (in frame i) and signed turn
  double inv_sigma_t, inv_sigma_r;
  template <class T>
  bool operator()(const T* a, const T* b, const T* scale, T* r) const {
    const T ca = ceres::cos(a[2]), sa = ceres::sin(a[2]);
    const T px = ca * (b[0] - a[0]) + sa * (b[1] - a[1]);
    const T py = -sa * (b[0] - a[0]) + ca * (b[1] - a[1]);
    const T k = T(1) / (T(1) + scale[0]);
    const T rot = -scale[1] * T(turn / 2);
    const T tx = (ceres::cos(rot) * dx - ceres::sin(rot) * dy) * k;
    const T ty = (ceres::sin(rot) * dx + ceres::cos(rot) * dy) * k;
    r[0] = (px - tx) * inv_sigma_t;
    r[1] = (py - ty) * inv_sigma_t;
    r[2] = wrapT(b[2] - a[2] - T(turn) / (T(1) + scale[1])) * inv_sigma_r;
    return true;
  }
};

struct PriorCost {
  double x, y, yaw, inv_sigma, inv_sigma_yaw;
  template <class T>
  bool operator()(const T* c, T* r) const {
    r[0] = (c[0] - x) * inv_sigma;
    r[1] = (c[1] - y) * inv_sigma;
    r[2] = wrapT(c[2] - T(yaw)) * inv_sigma_yaw;
    return true;
  }
};

struct ScalePrior {
  double inv_sigma;
  template <class T>
  bool operator()(const T* s, T* r) const {
    r[0] = s[0] * inv_sigma;
    r[1] = s[1] * inv_sigma;
    return true;
  }
};

/// The code's pose in the robot's base frame, from its points.
loc::Pose2D codeInRobot(const Sighting& s) {
  return loc::rigidFit(s.local, s.base, s.weight);
}

/// A frame's robot pose from the codes already placed (none placed: false).
bool poseFromPlaced(const Frame& f, const std::map<long, loc::Pose2D>& codes, loc::Pose2D& out) {
  std::vector<cv::Point2d> b, w;
  std::vector<double> wt;
  for (const Sighting& s : f.codes) {
    const auto it = codes.find(s.id);
    if (it == codes.end()) continue;
    for (size_t k = 0; k < s.base.size(); ++k) {
      b.push_back(s.base[k]);
      w.push_back(apply(it->second, s.local[k]));
      wt.push_back(s.weight[k]);
    }
  }
  if (b.empty()) return false;
  out = loc::rigidFit(b, w, wt);
  return true;
}

/// The odometry between two kept frames: chord, signed turn, distance and turn travelled.
struct OdoStep {
  loc::Pose2D delta;
  double turn = 0, dist = 0, abs_turn = 0;
};

/// The problem as Ceres sees it, and what the report needs of it.
struct Graph {
  std::vector<size_t> kept;  // frame indices with codes
  std::vector<std::array<double, 3>> poses;
  std::map<long, std::array<double, 3>> codes;
  std::array<double, 2> scale{0, 0};
  std::vector<OdoStep> steps;  // steps[i]: kept[i] → kept[i+1]
  std::set<long> anchored;
  std::map<long, std::array<double, 3>> given;  // the anchors' poses, as given
};

/// Places every frame and code from the odometry and the codes already placed (a front end),
/// then moves the whole so that the anchor sits where it is given.
Status initialise(const std::vector<Frame>& frames, const SurveyParams& p, Graph& g,
                  std::vector<std::string>& notes) {
  std::map<long, loc::Pose2D> placed;
  loc::Pose2D pose{}, last_odom{};
  bool started = false;
  OdoStep step;
  for (size_t i = 0; i < frames.size(); ++i) {
    const Frame& f = frames[i];
    if (started) {
      const loc::Pose2D d = between(last_odom, f.odom);
      step.dist += std::hypot(d.x, d.y);
      step.turn += d.yaw;
      step.abs_turn += std::abs(d.yaw);
      pose = compose(pose, d);
    }
    last_odom = f.odom;
    if (f.codes.empty()) continue;
    if (!g.kept.empty()) {
      step.delta = between(frames[g.kept.back()].odom, f.odom);
      g.steps.push_back(step);
    }
    step = OdoStep{};
    started = true;
    loc::Pose2D fixed;
    if (poseFromPlaced(f, placed, fixed)) pose = fixed;
    for (const Sighting& s : f.codes)
      if (!placed.count(s.id)) placed[s.id] = compose(pose, codeInRobot(s));
    g.kept.push_back(i);
    g.poses.push_back({pose.x, pose.y, pose.yaw});
  }
  if (g.kept.empty()) return {StatusCode::kNotFound, "no frame saw a landmark code", "survey"};
  // The frame: the first anchor given that was seen, else the first code seen.
  long anchor_id = frames[g.kept.front()].codes.front().id;
  loc::Pose2D anchor_pose{};
  if (const auto& pl = frames[g.kept.front()].codes.front().payload)
    anchor_pose = {pl->x, pl->y, pl->yaw_rad};
  for (const Anchor& a : p.anchors) {
    if (!placed.count(a.id)) {
      notes.push_back("anchor " + std::to_string(a.id) + " was never seen");
      continue;
    }
    g.anchored.insert(a.id);
    if (g.anchored.size() == 1) {
      anchor_id = a.id;
      anchor_pose = a.pose;
    }
  }
  if (!p.anchors.empty() && g.anchored.empty())
    return {StatusCode::kNotFound, "no anchor code was seen", "survey"};
  if (p.anchors.empty()) g.anchored.insert(anchor_id);
  const loc::Pose2D G = compose(anchor_pose, inverse(placed[anchor_id]));
  for (auto& q : g.poses) {
    const loc::Pose2D m = compose(G, {q[0], q[1], q[2]});
    q = {m.x, m.y, m.yaw};
  }
  for (const auto& [id, c] : placed) {
    loc::Pose2D m = compose(G, c);
    for (const Anchor& a : p.anchors)
      if (a.id == id) m = a.pose;
    g.codes[id] = {m.x, m.y, m.yaw};
    if (g.anchored.count(id)) g.given[id] = g.codes[id];
  }
  return Status::ok();
}

double huberScale(const Sighting& s, const SurveyParams& p) {
  return p.robust_sigmas * std::sqrt(2.0 * static_cast<double>(s.base.size()));
}

struct Blocks {
  std::vector<std::pair<ceres::ResidualBlockId, const Sighting*>> sightings;  // with pose index
  std::vector<size_t> sighting_pose;
  std::vector<ceres::ResidualBlockId> odometry;
};

/// Builds the problem with the σ given (points, odometry). The sightings' loss: Huber first (it
/// keeps the problem nearly convex, so that a start a misread put off still comes home), then
/// Cauchy, under which a sighting centimetres off counts for next to nothing.
Blocks build(const std::vector<Frame>& frames, const SurveyParams& p, double point_sigma,
             double odo_factor, bool cauchy, Graph& g, ceres::Problem& problem) {
  Blocks b;
  for (size_t k = 0; k < g.kept.size(); ++k)
    for (const Sighting& s : frames[g.kept[k]].codes) {
      auto* cost = new ceres::AutoDiffCostFunction<SightingCost, ceres::DYNAMIC, 3, 3>(
          new SightingCost{&s, 1.0 / point_sigma}, static_cast<int>(2 * s.base.size()));
      b.sightings.push_back(
          {problem.AddResidualBlock(
               cost,
               cauchy ? static_cast<ceres::LossFunction*>(new ceres::CauchyLoss(huberScale(s, p)))
                      : new ceres::HuberLoss(huberScale(s, p)),
               g.poses[k].data(), g.codes[s.id].data()),
           &s});
      b.sighting_pose.push_back(k);
    }
  for (size_t k = 0; k + 1 < g.kept.size(); ++k) {
    const OdoStep& st = g.steps[k];
    const double sig_t =
        odo_factor * std::sqrt(p.odo_floor_m * p.odo_floor_m +
                               p.odo_sigma_per_sqrt_m * p.odo_sigma_per_sqrt_m * st.dist);
    const double sig_r =
        odo_factor * std::sqrt(p.odo_floor_rad * p.odo_floor_rad +
                               std::pow(p.odo_yaw_sigma_per_sqrt_rad, 2) * st.abs_turn +
                               std::pow(p.odo_yaw_sigma_per_sqrt_m, 2) * st.dist);
    auto* cost = new ceres::AutoDiffCostFunction<OdometryCost, 3, 3, 3, 2>(
        new OdometryCost{st.delta.x, st.delta.y, st.turn, 1 / sig_t, 1 / sig_r});
    b.odometry.push_back(problem.AddResidualBlock(cost, nullptr, g.poses[k].data(),
                                                  g.poses[k + 1].data(), g.scale.data()));
  }
  if (p.odo_scale_prior > 0)
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<ScalePrior, 2, 2>(new ScalePrior{1 / p.odo_scale_prior}),
        nullptr, g.scale.data());
  else
    problem.SetParameterBlockConstant(g.scale.data());
  if (p.payload_sigma_m > 0) {
    std::set<long> done;
    for (size_t k : g.kept)
      for (const Sighting& s : frames[k].codes)
        if (s.payload && done.insert(s.id).second && !g.anchored.count(s.id))
          problem.AddResidualBlock(new ceres::AutoDiffCostFunction<PriorCost, 3, 3>(new PriorCost{
                                       s.payload->x, s.payload->y, s.payload->yaw_rad,
                                       1 / p.payload_sigma_m, 1 / tapeYawSigma(p.payload_sigma_m)}),
                                   nullptr, g.codes[s.id].data());
  }
  // An anchor's pose is given; its views carry the code's shared error, so it sits there to
  // within that error (or exactly, when it is 0).
  for (long id : g.anchored) {
    double* c = g.codes[id].data();
    const auto& a = g.given[id];
    if (p.code_sigma_m > 0 && p.code_sigma_deg > 0)
      problem.AddResidualBlock(
          new ceres::AutoDiffCostFunction<PriorCost, 3, 3>(new PriorCost{
              a[0], a[1], a[2], 1 / p.code_sigma_m, 1 / (p.code_sigma_deg * M_PI / 180)}),
          nullptr, c);
    else
      problem.SetParameterBlockConstant(c);
  }
  return b;
}

/// The residuals (unrobustified) of a set of blocks, one after another.
std::vector<double> residualsOf(ceres::Problem& problem,
                                const std::vector<ceres::ResidualBlockId>& ids) {
  ceres::Problem::EvaluateOptions eo;
  eo.residual_blocks = ids;
  eo.apply_loss_function = false;
  std::vector<double> r;
  problem.Evaluate(eo, nullptr, &r, nullptr, nullptr);
  return r;
}

/// A robust variance factor of a group of blocks: the median of each block's squared residuals
/// over its degrees of freedom, against the median a χ² of as many degrees gives (Wilson and
/// Hilferty's approximation), times the group's share of redundancy. A misread, or a slip, moves
/// a median little where it would move a mean far.
double robustVarianceFactor(ceres::Problem& problem, const std::vector<ceres::ResidualBlockId>& ids,
                            double redundancy) {
  if (ids.empty()) return 1;
  std::vector<double> u;
  u.reserve(ids.size());
  const std::vector<double> r = residualsOf(problem, ids);
  size_t at = 0;
  for (ceres::ResidualBlockId id : ids) {
    const int k = problem.GetCostFunctionForResidualBlock(id)->num_residuals();
    double ss = 0;
    for (int i = 0; i < k; ++i) ss += r[at + i] * r[at + i];
    at += static_cast<size_t>(k);
    const double median_ratio = std::pow(1 - 2.0 / (9 * k), 3);
    u.push_back(ss / (k * median_ratio));
  }
  std::nth_element(u.begin(), u.begin() + u.size() / 2, u.end());
  return u[u.size() / 2] / std::max(redundancy, 1e-3);
}

ceres::Solver::Summary solve(ceres::Problem& problem, const SurveyParams& p) {
  ceres::Solver::Options o;
  o.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  o.max_num_iterations = p.max_iterations;
  o.num_threads = 1;
  o.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(o, &problem, &summary);
  return summary;
}

const char* sideName(int q) {
  static const char* names[4] = {"east", "north", "west", "south"};
  return names[q & 3];
}

/// The per-code report: views, sides, residuals, advice.
void describe(const Graph& g, const Blocks& b, ceres::Problem& problem, const SurveyParams& p,
              double point_sigma, SurveyResult& out) {
  std::map<long, SurveyedCode*> by_id;
  for (SurveyedCode& c : out.codes) by_id[c.id] = &c;
  std::map<long, int> side_mask;
  std::map<long, double> sum_sq;
  std::map<long, size_t> n_pts;
  std::vector<ceres::ResidualBlockId> ids;
  for (const auto& q : b.sightings) ids.push_back(q.first);
  const std::vector<double> r = residualsOf(problem, ids);  // every sighting's, in order
  size_t at = 0;
  for (size_t i = 0; i < b.sightings.size(); ++i) {
    const Sighting& s = *b.sightings[i].second;
    SurveyedCode* c = by_id[s.id];
    ++c->views;
    const auto& q = g.poses[b.sighting_pose[i]];
    const double dx = q[0] - c->landmark.x, dy = q[1] - c->landmark.y;
    if (std::hypot(dx, dy) > 0.15) {
      const int quadrant =
          static_cast<int>(std::floor((std::atan2(dy, dx) + M_PI / 4) / (M_PI / 2)) + 4) & 3;
      side_mask[s.id] |= 1 << quadrant;
    }
    const size_t n = 2 * s.base.size();
    double ss = 0;
    for (size_t k = 0; k < n; ++k) ss += r[at + k] * r[at + k];
    at += n;
    const double huber = huberScale(s, p);
    if (ss > huber * huber) ++c->outlier_views;
    // Residuals are in σ: back to metres, per point (two axes).
    const double m2 = ss * point_sigma * point_sigma;
    sum_sq[s.id] += m2;
    n_pts[s.id] += n / 2;
    c->max_m = std::max(c->max_m, std::sqrt(m2 / (n / 2)));
  }
  for (SurveyedCode& c : out.codes) {
    c.rms_m = n_pts[c.id] ? std::sqrt(sum_sq[c.id] / n_pts[c.id]) : 0;
    const int mask = side_mask[c.id];
    c.sides = __builtin_popcount(static_cast<unsigned>(mask));
    const double sigma = std::max(c.landmark.sigma_x, c.landmark.sigma_y);
    char buf[160];
    if (c.anchored) {
      c.advice = "";
    } else if (c.views < 5) {
      std::snprintf(buf, sizeof buf, "code %ld: seen in %d view(s) only: drive under it", c.id,
                    c.views);
      c.advice = buf;
    } else if (c.sides <= 1) {
      std::snprintf(
          buf, sizeof buf, "code %ld: seen from one side only%s%s: drive past its other side", c.id,
          mask ? " (from the " : "",
          mask ? (std::string(sideName(__builtin_ctz(static_cast<unsigned>(mask)))) + ")").c_str()
               : "");
      c.advice = buf;
    } else if (sigma > 0.01) {
      std::snprintf(buf, sizeof buf, "code %ld: sigma %.1f cm: more views wanted", c.id,
                    100 * sigma);
      c.advice = buf;
    }
  }
}

}  // namespace

std::vector<Sighting> sightingsFrom(const std::vector<loc::CodeObservation>& codes,
                                    const loc::CameraInfo& cam, const loc::Mount& mount,
                                    double ceiling_height_m, const loc::LandmarkMap* sizes,
                                    std::vector<std::string>* notes) {
  std::vector<Sighting> out;
  auto note = [&](const std::string& s) {
    if (notes) notes->push_back(s);
  };
  for (const loc::CodeObservation& c : codes) {
    if (c.mirrored) continue;
    loc::LandmarkPayload pl;
    const Status st = loc::parseLandmarkPayload(c.text, pl);
    if (!st) {
      note(st.message());
      continue;
    }
    Sighting s;
    s.id = pl.id;
    const loc::Landmark* known = sizes ? sizes->find(pl.id) : nullptr;
    if (known) s.size_m = known->size_m;
    if (pl.has_position)
      s.payload =
          loc::Landmark{pl.id, pl.x_cm / 100.0, pl.y_cm / 100.0, pl.yaw_deg * M_PI / 180, s.size_m};
    const loc::SymbolPoints pts = loc::symbolPoints(c, loc::Landmark{pl.id, 0, 0, 0, s.size_m});
    if (!loc::pixelsOnCeiling(pts.px, cam, mount, ceiling_height_m, s.base)) {
      note("landmark " + std::to_string(pl.id) + " is not above the camera");
      continue;
    }
    double side = 0;
    for (int k = 0; k < 4; ++k) side += cv::norm(s.base[k] - s.base[(k + 1) % 4]) / 4;
    if (std::abs(side / s.size_m - 1) > 0.1) {
      note("landmark " + std::to_string(pl.id) + " measures " + std::to_string(side) +
           " m, expected " + std::to_string(s.size_m));
      continue;
    }
    s.local = pts.world;
    s.weight = pts.weight;
    out.push_back(std::move(s));
  }
  return out;
}

Status parseAnchor(const std::string& text, Anchor& out) {
  const size_t eq = text.find('=');
  const Status bad{StatusCode::kInvalidArgument,
                   "an anchor is ID=x,y,yaw (metres, degrees), not '" + text + "'", "anchor"};
  if (eq == std::string::npos) return bad;
  int id = 0;
  if (!parseInt(text.substr(0, eq), 0, 999999999, id)) return bad;
  double v[3];
  char tail = 0;
  if (std::sscanf(text.c_str() + eq + 1, "%lf,%lf,%lf%c", &v[0], &v[1], &v[2], &tail) != 3 ||
      !std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2]))
    return bad;
  out = {id, {v[0], v[1], v[2] * M_PI / 180}};
  return Status::ok();
}

loc::LandmarkMap SurveyResult::map() const {
  loc::LandmarkMap m;
  for (const SurveyedCode& c : codes) m.add(c.landmark);
  return m;
}

namespace {

/// The problem solved, with what the report needs of it.
struct Solved {
  std::unique_ptr<ceres::Problem> problem;
  Blocks b;
  ceres::Solver::Summary summary;
  double point_sigma = 0;
};

/// Solves twice: the second time with each group's σ rescaled by its residuals' spread (variance
/// components: the points' and the odometry's), so that the weights between them are the data's.
Solved solveTwice(const std::vector<Frame>& frames, const SurveyParams& p, Graph& g,
                  SurveyResult& out) {
  Solved s;
  s.point_sigma = p.point_sigma_m;
  double odo_factor = 1;
  const size_t n_codes = g.codes.size(), n_poses = g.poses.size();
  for (int pass = 0; pass < 2; ++pass) {
    s.problem = std::make_unique<ceres::Problem>();
    s.b = build(frames, p, s.point_sigma, odo_factor, pass > 0, g, *s.problem);
    s.summary = solve(*s.problem, p);
    out.iterations += static_cast<int>(s.summary.iterations.size());
    if (!p.scale_by_residuals) break;
    std::vector<ceres::ResidualBlockId> pts;
    size_t n_p = 0;
    for (const auto& q : s.b.sightings) {
      pts.push_back(q.first);
      n_p += 2 * q.second->base.size();
    }
    // Redundancy: the points fix the codes and the poses; the odometry only what they leave.
    const double share_p = std::max(
        0.05, 1.0 - 3.0 * static_cast<double>(n_codes + n_poses) / std::max<size_t>(n_p, 1));
    const double vf_p = robustVarianceFactor(*s.problem, pts, share_p);
    const double vf_o = robustVarianceFactor(*s.problem, s.b.odometry, 0.5);
    out.variance_factor = vf_p;
    if (pass == 0) {
      s.point_sigma *= std::sqrt(std::max(vf_p, 1e-4));
      if (!s.b.odometry.empty()) odo_factor *= std::sqrt(std::clamp(vf_o, 0.01, 100.0));
    }
  }
  return s;
}

/// Every code as surveyed: its pose (an anchor where it was given), its covariance (scaled by the
/// residuals, plus the error its views share), its size and payload.
void surveyedCodes(const std::vector<Frame>& frames, const SurveyParams& p, Graph& g,
                   ceres::Problem& problem, SurveyResult& out) {
  const auto t1 = std::chrono::steady_clock::now();
  ceres::Covariance::Options co;
  co.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  co.algorithm_type = ceres::SPARSE_QR;
  co.num_threads = 1;
  ceres::Covariance cov(co);
  std::vector<std::pair<const double*, const double*>> blocks;
  const bool anchors_free = p.code_sigma_m > 0 && p.code_sigma_deg > 0;
  for (auto& [id, c] : g.codes)
    if (!g.anchored.count(id) || anchors_free) blocks.push_back({c.data(), c.data()});
  const bool have_cov = blocks.empty() || cov.Compute(blocks, &problem);
  if (!have_cov)
    out.notes.push_back(
        "the codes' covariance could not be computed (a code is not tied to the "
        "anchor)");
  out.covariance_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t1).count();
  const double vf = p.scale_by_residuals ? std::max(out.variance_factor, 1e-6) : 1.0;
  const double sm2 = p.code_sigma_m * p.code_sigma_m;
  const cv::Matx33d shared(sm2, 0, 0, 0, sm2, 0, 0, 0, std::pow(p.code_sigma_deg * M_PI / 180, 2));
  std::map<long, const Sighting*> first;  // each code's first sighting: its size and payload
  for (size_t k : g.kept)
    for (const Sighting& s : frames[k].codes) first.emplace(s.id, &s);
  for (auto& [id, c] : g.codes) {
    SurveyedCode sc;
    sc.id = id;
    sc.anchored = g.anchored.count(id) > 0;
    const Sighting* any = first.count(id) ? first[id] : nullptr;
    sc.landmark = {id, c[0], c[1], wrap(c[2]), any ? any->size_m : loc::kDefaultLandmarkSizeM};
    if (any) sc.payload = any->payload;
    if (sc.anchored) {  // reported where it was given
      const auto& a = g.given[id];
      sc.landmark.x = a[0];
      sc.landmark.y = a[1];
      sc.landmark.yaw_rad = wrap(a[2]);
    } else if (have_cov) {
      double m[9];
      cov.GetCovarianceBlock(c.data(), c.data(), m);
      sc.covariance = cv::Matx33d(m) * vf + shared;
      sc.landmark.sigma_x = std::sqrt(std::max(0.0, sc.covariance(0, 0)));
      sc.landmark.sigma_y = std::sqrt(std::max(0.0, sc.covariance(1, 1)));
      sc.landmark.sigma_yaw_rad = std::sqrt(std::max(0.0, sc.covariance(2, 2)));
    }
    out.codes.push_back(sc);
  }
}

}  // namespace

SurveyResult solveSurvey(const std::vector<Frame>& frames, const SurveyParams& p) {
  SurveyResult out;
  Graph g;
  out.status = initialise(frames, p, g, out.notes);
  if (!out.status) return out;
  const auto t0 = std::chrono::steady_clock::now();
  Solved s = solveTwice(frames, p, g, out);
  out.solve_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  out.final_cost = s.summary.final_cost;
  if (!s.summary.IsSolutionUsable()) {
    out.status = {StatusCode::kNotFound, "the survey did not converge: " + s.summary.BriefReport(),
                  "survey"};
    return out;
  }
  out.odo_scale = g.scale[0];
  out.odo_yaw_scale = g.scale[1];
  out.frames = static_cast<int>(frames.size());
  out.sightings = static_cast<int>(s.b.sightings.size());
  surveyedCodes(frames, p, g, *s.problem, out);
  describe(g, s.b, *s.problem, p, s.point_sigma, out);
  out.status = Status::ok();
  return out;
}

}  // namespace waymark::survey
