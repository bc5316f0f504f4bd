#include "vision/exposure.h"

#include <algorithm>
#include <cmath>

namespace waymark::vision {

const ParamGroup<ExposureParams>& exposureParamGroup() {
  using P = ExposureParams;
  static const ParamGroup<P> g{
      "exposure",
      "Exposure",
      {paramField(&P::mode, {"mode",
                             "Mode",
                             "enum",
                             0,
                             1,
                             1,
                             "Fixed exposure, or hold the mean intensity at the target.",
                             {"fixed", "mean target"}}),
       paramField(&P::target_mean, {"target_mean", "Target mean", "gray", 10, 245, 1,
                                    "Mean gray level to hold. Typical 110."}),
       paramField(&P::gain, {"gain", "Gain", "", 0.05, 1, 0.05,
                             "Share of the correction applied per frame. Typical 0.5."}),
       paramField(&P::deadband, {"deadband", "Deadband", "gray", 0, 30, 1,
                                 "Errors below this are ignored. Typical 4."}),
       paramField(&P::min_ms, {"min_ms", "Min exposure", "ms", 0.01, 5, 0.01, "Lower limit."}),
       paramField(&P::max_ms, {"max_ms", "Max exposure", "ms", 0.1, 200, 0.1, "Upper limit."}),
       paramField(&P::fixed_ms, {"fixed_ms", "Fixed exposure", "ms", 0.01, 200, 0.01,
                                 "Exposure in fixed mode."})}};
  return g;
}

double nextExposure(double mean, double current, const ExposureParams& p) {
  if (p.mode == ExposureMode::kFixed) return std::clamp(p.fixed_ms, p.min_ms, p.max_ms);
  if (!(current > 0)) current = p.fixed_ms;
  if (std::abs(mean - p.target_mean) <= p.deadband) return current;
  // Brightness is about proportional to exposure: correct in the log domain, damped. A black or
  // saturated frame carries no ratio, so it moves by the largest step the gain allows.
  const double m = std::clamp(mean, 1.0, 254.0);
  double ratio = p.target_mean / m;
  if (mean >= 254.0) ratio = 0.25;
  const double next = current * std::pow(ratio, p.gain);
  return std::clamp(next, p.min_ms, p.max_ms);
}

double meanGray(const cv::Mat& img) {
  if (img.empty()) return 0;
  const cv::Scalar s = cv::mean(img);
  double v = 0;
  for (int c = 0; c < img.channels(); ++c) v += s[c];
  return v / img.channels();
}

}  // namespace waymark::vision
