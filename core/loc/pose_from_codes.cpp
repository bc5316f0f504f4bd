#include "loc/pose_from_codes.h"

#include <algorithm>
#include <cmath>

namespace waymark::loc {

const ParamGroup<PoseParams>& poseParamGroup() {
  using P = PoseParams;
  static const ParamGroup<P> g{
      "pose",
      "Pose from codes",
      {paramField(&P::ceiling_height_m, {"ceiling_height_m", "Ceiling height", "m", 0.5, 20, 0.01,
                                         "Height of the codes above the floor. Paper: 2.45."}),
       paramField(&P::max_residual_m, {"max_residual_m", "Max residual", "m", 0.001, 0.5, 0.001,
                                       "Codes missing the common fit by more are rejected."}),
       paramField(&P::max_size_error, {"max_size_error", "Max size error", "share", 0.01, 1, 0.01,
                                       "Codes whose measured size is off by more are rejected."}),
       paramField(&P::shared_error_m,
                  {"shared_error_m", "Shared error", "m", 0, 0.5, 0.001,
                   "Error every frame shares (map survey, mount, calibration): no number of "
                   "frames averages it away. Typical 0.01."}),
       paramField(&P::shared_error_deg, {"shared_error_deg", "Shared heading error", "deg", 0, 20,
                                         0.1, "The same for the heading. Typical 0.5."})}};
  return g;
}

std::vector<CodeObservation> observationsFrom(const std::vector<vision::DecodedSymbol>& decoded) {
  std::vector<CodeObservation> obs;
  for (const auto& d : decoded) {
    CodeObservation o;
    o.text = d.text;
    o.corners = d.corners;
    o.mirrored = d.mirrored;
    o.finder_centres = d.finder_centres;
    o.dim = d.version > 0 ? 17 + 4 * d.version : 0;
    o.corners_extrapolated = d.corners_extrapolated;
    obs.push_back(o);
  }
  return obs;
}

namespace {

struct Resolved {
  Landmark lm;
  SymbolPoints pts;
  double payload_off_m = -1, payload_off_rad = 0;
};

std::vector<Resolved> resolveAll(const std::vector<CodeObservation>& codes, const LandmarkMap* map,
                                 PoseEstimate& est) {
  std::vector<Resolved> out;
  for (const CodeObservation& c : codes) {
    if (c.mirrored) {
      est.notes.push_back("a mirrored code was ignored");
      continue;
    }
    const ResolvedLandmark r = resolveLandmark(c.text, map);
    if (!r.status) {
      est.notes.push_back(r.status.message());
      continue;
    }
    if (r.disagrees_with_map) est.notes.push_back(r.note);
    Resolved x;
    x.lm = r.landmark;
    x.pts = symbolPoints(c, x.lm);
    x.payload_off_m = r.payload_off_m;
    x.payload_off_rad = r.payload_off_rad;
    out.push_back(x);
  }
  return out;
}

}  // namespace

SymbolPoints symbolPoints(const CodeObservation& c, const Landmark& lm) {
  SymbolPoints s;
  const bool extrapolated = c.corners_extrapolated && c.dim >= 21;
  const auto wc = lm.corners();
  for (int k = 0; k < 4; ++k) {
    s.px.push_back({c.corners[k].x - 0.5, c.corners[k].y - 0.5});
    s.world.push_back(wc[k]);
    s.weight.push_back(extrapolated ? 0.0 : 1.0);
  }
  if (c.dim >= 21) {
    // Finder centres sit 3.5 modules in from the outer corners, along both symbol axes.
    const double f = 3.5 / c.dim;
    const cv::Point2d e1 = wc[1] - wc[0], e2 = wc[3] - wc[0];
    const cv::Point2d fw[3] = {wc[0] + f * (e1 + e2), wc[1] + f * (e2 - e1), wc[3] + f * (e1 - e2)};
    for (int k = 0; k < 3; ++k) {
      s.px.push_back({c.finder_centres[k].x - 0.5, c.finder_centres[k].y - 0.5});
      s.world.push_back(fw[k]);
      s.weight.push_back(2.0);
    }
  }
  return s;
}

bool pixelsOnCeiling(const std::vector<cv::Point2d>& px, const CameraInfo& cam, const Mount& mount,
                     double ceiling_height_m, std::vector<cv::Point2d>& base) {
  const Eigen::Isometry3d T = mount.transform();
  const Eigen::Vector3d o = T.translation();
  base.assign(px.size(), {});
  for (size_t k = 0; k < px.size(); ++k) {
    const cv::Point2d n = cam.undistort(px[k]);
    const Eigen::Vector3d d = T.linear() * Eigen::Vector3d(n.x, n.y, 1.0);
    if (d.z() <= 1e-6) return false;
    const double s = (ceiling_height_m - o.z()) / d.z();
    base[k] = {o.x() + s * d.x(), o.y() + s * d.y()};
  }
  return true;
}

Pose2D rigidFit(const std::vector<cv::Point2d>& p, const std::vector<cv::Point2d>& w,
                const std::vector<double>& wt) {
  double sw = 0;
  cv::Point2d pc(0, 0), wc(0, 0);
  for (size_t i = 0; i < p.size(); ++i) {
    sw += wt[i];
    pc += wt[i] * p[i];
    wc += wt[i] * w[i];
  }
  pc /= sw;
  wc /= sw;
  double sc = 0, ss = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    const cv::Point2d a = p[i] - pc, b = w[i] - wc;
    sc += wt[i] * (a.x * b.x + a.y * b.y);
    ss += wt[i] * (a.x * b.y - a.y * b.x);
  }
  Pose2D r;
  r.yaw = std::atan2(ss, sc);
  const double c = std::cos(r.yaw), s = std::sin(r.yaw);
  r.x = wc.x - (c * pc.x - s * pc.y);
  r.y = wc.y - (s * pc.x + c * pc.y);
  return r;
}

namespace {

cv::Point2d apply(const Pose2D& T, const cv::Point2d& p) {
  const double c = std::cos(T.yaw), s = std::sin(T.yaw);
  return {T.x + c * p.x - s * p.y, T.y + s * p.x + c * p.y};
}

/// A code pose's covariance: corner noise (at least 1 mm) over the points, heading from the
/// code's spread; plus the error every frame shares, which the points do not average.
cv::Matx33d poseCovariance(double rms_m, double npts, double code_size_m, const PoseParams& p) {
  const double sigma = std::max(0.001, rms_m);
  const double spread = std::max(0.5 * code_size_m, 0.05);
  const double shared = p.shared_error_m * p.shared_error_m;
  const double shared_yaw = std::pow(p.shared_error_deg * M_PI / 180, 2);
  const double v = sigma * sigma / npts * 2 + shared;
  return {v, 0, 0, 0, v, 0, 0, 0, std::pow(sigma / spread, 2) / npts * 2 + shared_yaw};
}

}  // namespace

PoseEstimate poseFromCodesFull(const std::vector<CodeObservation>& codes, const CameraInfo& cam,
                               const Mount& mount, const LandmarkMap* map, const PoseParams& p) {
  PoseEstimate est;
  std::vector<Resolved> rs = resolveAll(codes, map, est);
  // Corners on the ceiling plane, in the robot base frame.
  struct Code {
    Resolved r;
    std::vector<cv::Point2d> base;  // r.pts.px on the ceiling plane, robot base frame
  };
  std::vector<Code> cs;
  for (const Resolved& r : rs) {
    Code c{r, {}};
    if (!pixelsOnCeiling(r.pts.px, cam, mount, p.ceiling_height_m, c.base)) {
      est.notes.push_back("landmark " + std::to_string(r.lm.id) + " is not above the camera");
      est.rejected_ids.push_back(r.lm.id);
      continue;
    }
    // Size check: mean side length against the known size.
    double side = 0;
    for (int k = 0; k < 4; ++k) side += cv::norm(c.base[k] - c.base[(k + 1) % 4]) / 4;
    if (std::abs(side / r.lm.size_m - 1) > p.max_size_error) {
      est.notes.push_back("landmark " + std::to_string(r.lm.id) + " measures " +
                          std::to_string(side) + " m, expected " + std::to_string(r.lm.size_m));
      est.rejected_ids.push_back(r.lm.id);
      continue;
    }
    cs.push_back(c);
    cv::Point2d centre(0, 0);
    for (int k = 0; k < 4; ++k) centre += c.base[k] / 4.0;
    est.single.push_back({r.lm.id, rigidFit(c.base, r.pts.world, r.pts.weight), cv::norm(centre),
                          r.payload_off_m, r.payload_off_rad});
  }
  while (!cs.empty()) {
    std::vector<cv::Point2d> pb, pw;
    std::vector<double> wt;
    for (const Code& c : cs) {
      // Larger codes have better-measured points: weight by the code's size squared, times
      // the point's own weight (symbolPoints).
      const double w = c.r.lm.size_m * c.r.lm.size_m;
      for (size_t k = 0; k < c.base.size(); ++k) {
        pb.push_back(c.base[k]);
        pw.push_back(c.r.pts.world[k]);
        wt.push_back(w * c.r.pts.weight[k]);
      }
    }
    const Pose2D fit = rigidFit(pb, pw, wt);
    // Per-code residuals; drop the worst inconsistent one and refit.
    int worst = -1;
    double worst_rms = 0, total = 0;
    size_t npts = 0;
    for (size_t i = 0; i < cs.size(); ++i) {
      double s = 0;
      for (size_t k = 0; k < cs[i].base.size(); ++k)
        s += std::pow(cv::norm(apply(fit, cs[i].base[k]) - cs[i].r.pts.world[k]), 2);
      total += s;
      npts += cs[i].base.size();
      const double rms = std::sqrt(s / cs[i].base.size());
      if (rms > worst_rms) {
        worst_rms = rms;
        worst = static_cast<int>(i);
      }
    }
    if (worst_rms > p.max_residual_m) {
      est.notes.push_back("landmark " + std::to_string(cs[worst].r.lm.id) +
                          " is inconsistent (residual " + std::to_string(worst_rms) + " m)");
      est.rejected_ids.push_back(cs[worst].r.lm.id);
      cs.erase(cs.begin() + worst);
      continue;
    }
    est.pose = fit;
    est.codes_used = static_cast<int>(cs.size());
    for (const Code& c : cs) est.used_ids.push_back(c.r.lm.id);
    est.rms_m = std::sqrt(total / static_cast<double>(npts));
    est.covariance =
        poseCovariance(est.rms_m, static_cast<double>(npts), cs.front().r.lm.size_m, p);
    est.status = Status::ok();
    return est;
  }
  est.status = {StatusCode::kNotFound,
                rs.empty() ? (codes.empty() ? "no code in view" : "no valid landmark payload")
                           : "every landmark in view was rejected",
                "pose"};
  return est;
}

PoseEstimate poseFromCodesPaper(const std::vector<CodeObservation>& codes, const CameraInfo& cam,
                                const Mount& mount, const LandmarkMap* map, const PoseParams& p) {
  PoseEstimate est;
  std::vector<Resolved> rs = resolveAll(codes, map, est);
  if (rs.empty()) {
    est.status = {StatusCode::kNotFound,
                  codes.empty() ? "no code in view" : "no valid landmark payload", "pose"};
    return est;
  }
  // The paper takes one code (at random when several are seen): the first.
  const Resolved& r = rs.front();
  cv::Point2d centre(0, 0);
  for (int k = 0; k < 4; ++k) centre += r.pts.px[k] / 4.0;  // the symbol's corners
  const cv::Point2d image_centre((cam.width - 1) / 2.0, (cam.height - 1) / 2.0);
  // L: pixel vector from the code to the image centre; unit: metres per pixel on the ceiling.
  const cv::Point2d a = image_centre - centre;
  const Eigen::Isometry3d T = mount.transform();
  const double unit_x = (p.ceiling_height_m - T.translation().z()) / cam.fx;
  const double unit_y = (p.ceiling_height_m - T.translation().z()) / cam.fy;
  // Image directions in the base frame (the camera taken as perpendicular to the ceiling).
  const Eigen::Vector3d ix = T.linear().col(0), iy = T.linear().col(1);
  const cv::Point2d a_base(ix.x() * a.x * unit_x + iy.x() * a.y * unit_y,
                           ix.y() * a.x * unit_x + iy.y() * a.y * unit_y);
  // The code's positive direction (top-left → top-right) in the image, then in the base frame.
  const cv::Point2d e = r.pts.px[1] - r.pts.px[0];
  const cv::Point2d e_base(ix.x() * e.x + iy.x() * e.y, ix.y() * e.x + iy.y() * e.y);
  est.pose.yaw = std::remainder(r.lm.yaw_rad - std::atan2(e_base.y, e_base.x), 2 * M_PI);
  const double c = std::cos(est.pose.yaw), s = std::sin(est.pose.yaw);
  // Camera position = code position + the rotated offset; the robot sits behind the mount offset.
  const cv::Point2d cam_w(r.lm.x + c * a_base.x - s * a_base.y,
                          r.lm.y + s * a_base.x + c * a_base.y);
  const Eigen::Vector3d t = T.translation();
  est.pose.x = cam_w.x - (c * t.x() - s * t.y());
  est.pose.y = cam_w.y - (s * t.x() + c * t.y());
  est.codes_used = 1;
  est.used_ids.push_back(r.lm.id);
  est.covariance = cv::Matx33d(1e-3, 0, 0, 0, 1e-3, 0, 0, 0, 1e-3);
  est.status = Status::ok();
  return est;
}

}  // namespace waymark::loc
