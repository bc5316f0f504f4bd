#include "vision/revision.h"

#include <cmath>

#include "vision/geometry.h"

namespace waymark::vision {

const ParamGroup<RevisionParams>& revisionParamGroup() {
  using P = RevisionParams;
  static const ParamGroup<P> g{
      "revision",
      "Linear revision",
      {paramField(&P::enabled, {"enabled", "Enabled", "bool", 0, 1, 1,
                                "Fit K and B per axis from the timing patterns."}),
       paramField(&P::scan_step_modules, {"scan_step_modules", "Scan step", "modules", 0.02, 0.5,
                                          0.02, "Step along the timing pattern. Typical 0.1."}),
       paramField(&P::max_scale_error, {"max_scale_error", "Max |K-1|", "", 0.01, 0.5, 0.01,
                                        "Larger corrections are distrusted. Typical 0.08."}),
       paramField(&P::min_transition_share,
                  {"min_transition_share", "Min transitions", "share", 0.1, 1, 0.05,
                   "Share of timing transitions needed. Typical 0.6."})}};
  return g;
}

namespace {

// Scans the timing pattern along one axis: `horizontal` = row 6, columns 8 … dim−8.
AxisRevision fitAxis(const cv::Mat& bin, const ModuleMapping& m, int dim, bool horizontal,
                     const RevisionParams& p) {
  AxisRevision r;
  r.expected = dim - 16 + 1;  // boundaries from 8 to dim−8
  const double across = 6.5;
  const double step = p.scan_step_modules;
  auto dark = [&](double t) {
    return horizontal ? darkAt(bin, m.map(t, across)) : darkAt(bin, m.map(across, t));
  };
  // Start inside the separator/finder boundary: module 7 is light (separator), module 6 dark.
  bool prev = dark(7.5);
  double last = 7.5;
  for (double t = 7.5 + step; t <= dim - 7.5; t += step) {
    const bool d = dark(t);
    if (d != prev) {
      const double pos = t - step / 2;
      const double ideal = std::round(pos);
      if (std::abs(pos - ideal) < 0.45 && ideal >= 8 && ideal <= dim - 8 && pos - last > 0.5) {
        r.measured.push_back(static_cast<float>(pos));
        r.ideal.push_back(static_cast<float>(ideal));
        last = pos;
      }
      prev = d;
    }
  }
  r.transitions = static_cast<int>(r.measured.size());
  if (r.transitions < 2 || r.transitions < p.min_transition_share * r.expected) return r;
  // Least squares ideal = K·measured + B.
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const int n = r.transitions;
  for (int i = 0; i < n; ++i) {
    sx += r.measured[i];
    sy += r.ideal[i];
    sxx += r.measured[i] * r.measured[i];
    sxy += r.measured[i] * r.ideal[i];
  }
  const double den = n * sxx - sx * sx;
  if (std::abs(den) < 1e-9) return r;
  r.k = (n * sxy - sx * sy) / den;
  r.b = (sy - r.k * sx) / n;
  double s = 0;
  for (int i = 0; i < n; ++i) {
    const double e = r.k * r.measured[i] + r.b - r.ideal[i];
    s += e * e;
  }
  r.rms_modules = std::sqrt(s / n);
  r.applied = std::abs(r.k - 1) <= p.max_scale_error;
  return r;
}

}  // namespace

RevisionOutput reviseGrid(const cv::Mat& bin, const CorrectionOutput& c, const RevisionParams& p) {
  RevisionOutput out;
  if (!p.enabled || c.dim < 21) return out;
  out.x = fitAxis(bin, c.mapping, c.dim, true, p);
  out.y = fitAxis(bin, c.mapping, c.dim, false, p);
  return out;
}

}  // namespace waymark::vision
