#include "loc/calibration.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace waymark::loc {

bool findChessboard(const cv::Mat& gray, const ChessboardSpec& b,
                    std::vector<cv::Point2f>& corners) {
  corners.clear();
  if (gray.empty() || b.cols < 2 || b.rows < 2) return false;
  try {
    if (!cv::findChessboardCorners(gray, cv::Size(b.cols, b.rows), corners,
                                   cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE))
      return false;
    // The refinement window must not reach the neighbouring corners: half the smallest spacing
    // between adjacent corners (as the ROS calibration tool does), at most 11 px.
    double spacing = 1e9;
    for (int y = 0; y < b.rows; ++y)
      for (int x = 0; x < b.cols; ++x) {
        const cv::Point2f p = corners[y * b.cols + x];
        if (x + 1 < b.cols) spacing = std::min(spacing, cv::norm(p - corners[y * b.cols + x + 1]));
        if (y + 1 < b.rows)
          spacing = std::min(spacing, cv::norm(p - corners[(y + 1) * b.cols + x]));
      }
    const int half = std::clamp(static_cast<int>(spacing * 0.5), 2, 11);
    cv::cornerSubPix(gray, corners, cv::Size(half, half), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 40, 1e-3));
  } catch (const cv::Exception&) {
    corners.clear();
    return false;
  }
  return true;
}

// ---------------------------------------------------------------------------------------------
// Coverage

ViewMeasures measureView(const std::vector<cv::Point2f>& c, const ChessboardSpec& b,
                         cv::Size image) {
  ViewMeasures m;
  if (c.size() != static_cast<size_t>(b.cols * b.rows) || image.area() == 0) return m;
  const cv::Point2d ul = c[0], ur = c[b.cols - 1], dr = c.back(), dl = c[(b.rows - 1) * b.cols];
  // Shoelace area of the outer corners' quadrilateral.
  const double area = std::abs((ul.x * ur.y - ur.x * ul.y) + (ur.x * dr.y - dr.x * ur.y) +
                               (dr.x * dl.y - dl.x * dr.y) + (dl.x * ul.y - ul.x * dl.y)) /
                      2;
  const double border = std::sqrt(area);
  cv::Point2d mean(0, 0);
  for (const auto& p : c) mean += cv::Point2d(p);
  mean *= 1.0 / c.size();
  m.x = std::clamp((mean.x - border / 2) / std::max(1.0, image.width - border), 0.0, 1.0);
  m.y = std::clamp((mean.y - border / 2) / std::max(1.0, image.height - border), 0.0, 1.0);
  m.size = std::sqrt(area / image.area());
  // The angle at the upper-right corner; a square seen straight on has 90°.
  const cv::Point2d u = ul - ur, v = dr - ur;
  const double angle =
      std::acos(std::clamp(u.dot(v) / (cv::norm(u) * cv::norm(v) + 1e-12), -1.0, 1.0));
  m.skew = std::min(1.0, 2 * std::abs(M_PI / 2 - angle));
  return m;
}

Coverage coverage(const std::vector<ViewMeasures>& views, const CoverageParams& p) {
  Coverage c;
  c.views = static_cast<int>(views.size());
  std::vector<std::string> want;
  if (!views.empty()) {
    ViewMeasures lo = views[0], hi = views[0];
    for (const auto& v : views) {
      lo = {std::min(lo.x, v.x), std::min(lo.y, v.y), std::min(lo.size, v.size),
            std::min(lo.skew, v.skew)};
      hi = {std::max(hi.x, v.x), std::max(hi.y, v.y), std::max(hi.size, v.size),
            std::max(hi.skew, v.skew)};
    }
    c.x = std::min(1.0, (hi.x - lo.x) / p.x_span);
    c.y = std::min(1.0, (hi.y - lo.y) / p.y_span);
    c.size = std::min(1.0, (hi.size - lo.size) / p.size_span);
    c.skew = std::min(1.0, (hi.skew - lo.skew) / p.skew_span);
    // Say which side of each bar is missing: the end of the range the views have not reached.
    if (c.x < 1) {
      if (lo.x > (1 - p.x_span) / 2) want.push_back("at the left edge");
      if (hi.x < (1 + p.x_span) / 2) want.push_back("at the right edge");
    }
    if (c.y < 1) {
      if (lo.y > (1 - p.y_span) / 2) want.push_back("at the top edge");
      if (hi.y < (1 + p.y_span) / 2) want.push_back("at the bottom edge");
    }
    if (c.size < 1)
      want.push_back(hi.size < 0.55 ? "closer, filling more of the image" : "farther away");
    if (c.skew < 1) want.push_back("tilted more, about its edges");
  } else {
    want.push_back("anywhere in view");
  }
  const bool full = c.x >= 1 && c.y >= 1 && c.size >= 1 && c.skew >= 1;
  c.complete = full && c.views >= p.min_views;
  std::string text;
  for (size_t i = 0; i < want.size(); ++i) text += (i ? ", " : "") + want[i];
  if (!text.empty()) c.missing = "show the board " + text;
  if (c.views < p.min_views)
    c.missing += (c.missing.empty() ? "" : "; ") + std::to_string(p.min_views - c.views) +
                 " more view" + (p.min_views - c.views > 1 ? "s" : "");
  return c;
}

// ---------------------------------------------------------------------------------------------
// The fit

const char* distortionTermsName(DistortionTerms t) {
  switch (t) {
    case DistortionTerms::kAuto:
      return "auto";
    case DistortionTerms::kRadial2:
      return "k1 k2";
    case DistortionTerms::kRadial3:
      return "k1 k2 k3";
    case DistortionTerms::kRadial2Tangential:
      return "k1 k2 p1 p2";
    case DistortionTerms::kFull:
      return "k1 k2 p1 p2 k3";
  }
  return "?";
}

namespace {

struct Fit {
  DistortionTerms terms = DistortionTerms::kRadial2;
  double rms = 0;
  cv::Mat K, D, sigma, per_view;
};

Fit fitModel(const std::vector<std::vector<cv::Point3f>>& object,
             const std::vector<std::vector<cv::Point2f>>& image, cv::Size size,
             DistortionTerms terms) {
  Fit f;
  f.terms = terms;
  int flags = 0;
  if (terms == DistortionTerms::kRadial2) flags = cv::CALIB_FIX_K3 | cv::CALIB_ZERO_TANGENT_DIST;
  if (terms == DistortionTerms::kRadial3) flags = cv::CALIB_ZERO_TANGENT_DIST;
  if (terms == DistortionTerms::kRadial2Tangential) flags = cv::CALIB_FIX_K3;
  std::vector<cv::Mat> rv, tv;
  cv::Mat sigma_ext;
  f.rms = cv::calibrateCamera(object, image, size, f.K, f.D, rv, tv, f.sigma, sigma_ext, f.per_view,
                              flags);
  return f;
}

}  // namespace

CalibrationResult calibrateCamera(const std::vector<cv::Mat>& grays, const ChessboardSpec& b,
                                  const std::string& name, const CalibrationParams& params) {
  CalibrationResult r;
  std::vector<std::vector<cv::Point3f>> object;
  std::vector<std::vector<cv::Point2f>> image;
  std::vector<cv::Point3f> board;
  for (int y = 0; y < b.rows; ++y)
    for (int x = 0; x < b.cols; ++x)
      board.push_back({static_cast<float>(x * b.square_m), static_cast<float>(y * b.square_m), 0});
  cv::Size size;
  for (size_t i = 0; i < grays.size(); ++i) {
    std::vector<cv::Point2f> c;
    if (!grays[i].empty() && (size.width == 0 || grays[i].size() == size) &&
        findChessboard(grays[i], b, c)) {
      size = grays[i].size();
      image.push_back(c);
      object.push_back(board);
      r.used_views.push_back(static_cast<int>(i));
    } else {
      r.failed_views.push_back(static_cast<int>(i));
    }
  }
  for (const auto& c : image) r.measures.push_back(measureView(c, b, size));
  r.coverage = coverage(r.measures);
  if (image.size() < 3) {
    r.status = {
        StatusCode::kNotFound,
        "the board was found in " + std::to_string(image.size()) + " views; at least 3 needed",
        "calibration"};
    return r;
  }
  Fit f;
  try {
    if (params.terms != DistortionTerms::kAuto) {
      f = fitModel(object, image, size, params.terms);
    } else {
      // The smallest model first; each richer one must earn its terms.
      f = fitModel(object, image, size, DistortionTerms::kRadial2);
      // The terms each step adds: k3 (index 4 of D, 8 of the sigmas), then p1 p2 (2, 3 / 6, 7).
      auto significant = [&](const Fit& g, std::initializer_list<int> terms) {
        for (int i : terms) {
          const double v = g.D.at<double>(i), sd = g.sigma.at<double>(i + 4);
          if (sd > 0 && std::abs(v) > params.min_term_sigmas * sd) return true;
        }
        return false;
      };
      // Each kind of term is tried on its own against k1 k2, then the two combined if both earn it.
      const Fit r3 = fitModel(object, image, size, DistortionTerms::kRadial3);
      const Fit tan = fitModel(object, image, size, DistortionTerms::kRadial2Tangential);
      const bool want_k3 = r3.rms < f.rms * (1 - params.min_rms_gain) || significant(r3, {4});
      const bool want_tan = tan.rms < f.rms * (1 - params.min_rms_gain) || significant(tan, {2, 3});
      if (want_k3 && want_tan)
        f = fitModel(object, image, size, DistortionTerms::kFull);
      else if (want_k3)
        f = r3;
      else if (want_tan)
        f = tan;
    }
  } catch (const cv::Exception& e) {
    r.status = {StatusCode::kCorrupt, std::string("calibration failed: ") + e.err, "calibration"};
    return r;
  }
  r.rms_px = f.rms;
  r.terms = f.terms;
  for (int i = 0; i < f.per_view.rows; ++i) r.per_view_rms_px.push_back(f.per_view.at<double>(i));
  r.camera.width = size.width;
  r.camera.height = size.height;
  r.camera.name = name;
  r.camera.fx = f.K.at<double>(0, 0);
  r.camera.fy = f.K.at<double>(1, 1);
  r.camera.cx = f.K.at<double>(0, 2);
  r.camera.cy = f.K.at<double>(1, 2);
  for (int k = 0; k < 5 && k < static_cast<int>(f.D.total()); ++k)
    r.camera.dist[k] = f.D.at<double>(k);
  // stdDeviationsIntrinsics: fx fy cx cy k1 k2 p1 p2 k3 … (0 for terms held fixed).
  auto sd = [&](int i) {
    return i < static_cast<int>(f.sigma.total()) ? f.sigma.at<double>(i) : 0.0;
  };
  r.sigma = {sd(0), sd(1), sd(2), sd(3), sd(4), sd(5), sd(6), sd(7), sd(8)};
  char buf[160];
  auto flag = [&](const char* what, double v, double sigma, double limit, const char* unit,
                  double scale) {
    if (!(sigma <= limit)) {
      std::snprintf(buf, sizeof buf, "%s %.4g ± %.3g%s is not pinned down by these views", what, v,
                    sigma * scale, unit);
      r.warnings.push_back(buf);
    }
  };
  flag("fx", r.camera.fx, r.sigma.fx / r.camera.fx, params.max_focal_sigma, " %", 100);
  flag("fy", r.camera.fy, r.sigma.fy / r.camera.fy, params.max_focal_sigma, " %", 100);
  flag("cx", r.camera.cx, r.sigma.cx, params.max_centre_sigma_px, " px", 1);
  flag("cy", r.camera.cy, r.sigma.cy, params.max_centre_sigma_px, " px", 1);
  flag("k1", r.camera.dist[0], r.sigma.k1, params.max_radial_sigma, "", 1);
  flag("k2", r.camera.dist[1], r.sigma.k2, params.max_radial_sigma, "", 1);
  if (r.terms == DistortionTerms::kRadial3 || r.terms == DistortionTerms::kFull)
    flag("k3", r.camera.dist[4], r.sigma.k3, params.max_radial_sigma, "", 1);
  r.status = Status::ok();
  return r;
}

std::string describeCalibration(const CalibrationResult& r) {
  if (!r.status) return r.status.text();
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "camera %s (%dx%d): RMS %.3f px over %zu views (%zu without a board); terms %s\n"
                "fx %.2f ± %.2f  fy %.2f ± %.2f  cx %.2f ± %.2f  cy %.2f ± %.2f\n",
                r.camera.name.c_str(), r.camera.width, r.camera.height, r.rms_px,
                r.used_views.size(), r.failed_views.size(), distortionTermsName(r.terms),
                r.camera.fx, r.sigma.fx, r.camera.fy, r.sigma.fy, r.camera.cx, r.sigma.cx,
                r.camera.cy, r.sigma.cy);
  std::string s = buf;
  // The distortion terms the fit chose, each with its deviation; the others are held at 0 and
  // said so, not shown as a fitted "0.00000 ± 0.00000".
  const bool tangential =
      r.terms == DistortionTerms::kRadial2Tangential || r.terms == DistortionTerms::kFull;
  const bool k3 = r.terms == DistortionTerms::kRadial3 || r.terms == DistortionTerms::kFull;
  const struct {
    const char* name;
    bool fitted;
    double value, sigma;
    int decimals;
  } terms[] = {{"k1", true, r.camera.dist[0], r.sigma.k1, 4},
               {"k2", true, r.camera.dist[1], r.sigma.k2, 4},
               {"p1", tangential, r.camera.dist[2], r.sigma.p1, 5},
               {"p2", tangential, r.camera.dist[3], r.sigma.p2, 5},
               {"k3", k3, r.camera.dist[4], r.sigma.k3, 4}};
  std::string held;
  for (const auto& t : terms) {
    if (!t.fitted) {
      held += std::string(held.empty() ? "" : " ") + t.name;
      continue;
    }
    std::snprintf(buf, sizeof buf, "%s %.*f ± %.*f  ", t.name, t.decimals, t.value, t.decimals,
                  t.sigma);
    s += buf;
  }
  if (!held.empty()) s += "(" + held + " not fitted: held at 0)";
  while (!s.empty() && s.back() == ' ') s.pop_back();
  for (const auto& w : r.warnings) s += "\nNOT TRUSTED: " + w;
  if (!r.coverage.complete && !r.coverage.missing.empty())
    s += "\ncoverage incomplete: " + r.coverage.missing;
  return s;
}

}  // namespace waymark::loc
