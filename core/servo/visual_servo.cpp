#include "servo/visual_servo.h"

#include <algorithm>
#include <cmath>

namespace waymark::servo {

const char* controllerName(ControllerKind k) {
  return k == ControllerKind::kPaper ? "paper" : "proportional";
}

const ParamGroup<ServoParams>& servoParamGroup() {
  using P = ServoParams;
  static const ParamGroup<P> g{
      "servo",
      "Visual servo",
      {paramField(&P::controller, {"controller",
                                   "Controller",
                                   "enum",
                                   0,
                                   1,
                                   1,
                                   "The paper's fixed-speed steps or a proportional law.",
                                   {"paper", "proportional"}}),
       paramField(&P::expected_size_px, {"expected_size_px", "Expected size", "px", 10, 2000, 1,
                                         "Border height at the grasping stand-off."}),
       paramField(&P::standoff_m,
                  {"standoff_m", "Stand-off", "m", 0.05, 3, 0.01, "Camera → target at that size."}),
       paramField(&P::tolerance_px,
                  {"tolerance_px", "Tolerance", "px", 1, 50, 1, "Aligned within this. Paper: 5."}),
       paramField(&P::centre_x_px, {"centre_x_px", "Centre column", "px", 0, 4000, 1,
                                    "Where the target should sit."}),
       paramField(&P::fx_px,
                  {"fx_px", "Focal length", "px", 50, 5000, 1, "Of the forward camera."}),
       paramField(&P::paper_period_s,
                  {"paper_period_s", "Paper period", "s", 0.01, 2, 0.01, "Paper: 0.2."}),
       paramField(&P::paper_speed_mps,
                  {"paper_speed_mps", "Paper speed", "m/s", 0.001, 0.5, 0.001, "Paper: 0.010."}),
       paramField(&P::paper_turn_dps,
                  {"paper_turn_dps", "Paper turn rate", "°/s", 0.1, 90, 0.1, "Paper: 1."}),
       paramField(&P::gain_v, {"gain_v", "Distance gain", "1/s", 0, 10, 0.05, "Typical 0.8."}),
       paramField(&P::gain_w, {"gain_w", "Bearing gain", "1/s", 0, 10, 0.05, "Typical 1.5."}),
       paramField(&P::max_speed_mps,
                  {"max_speed_mps", "Max speed", "m/s", 0.01, 1.5, 0.01, "Typical 0.35."}),
       paramField(&P::max_turn_dps,
                  {"max_turn_dps", "Max turn rate", "°/s", 1, 180, 1, "Typical 40."}),
       paramField(&P::turn_first_rad,
                  {"turn_first_rad", "Turn first", "rad", 0.01, 1.5, 0.01,
                   "Bearing at which the approach speed halves. Typical 0.35."})}};
  return g;
}

ServoCommand VisualServo::update(double t, double size_px, double cx) {
  ServoCommand c;
  c.size_error_px = p_.expected_size_px - size_px;
  c.centre_error_px = cx - p_.centre_x_px;
  const bool size_ok = std::abs(c.size_error_px) <= p_.tolerance_px;
  const bool centre_ok = std::abs(c.centre_error_px) <= p_.tolerance_px;
  c.aligned = size_ok && centre_ok;
  if (p_.controller == ControllerKind::kPaper) {
    if (t - last_update_ < p_.paper_period_s - 1e-9) {
      ServoCommand held = last_;
      held.size_error_px = c.size_error_px;
      held.centre_error_px = c.centre_error_px;
      held.aligned = c.aligned;
      return held;
    }
    last_update_ = t;
    c.v = size_ok ? 0 : (c.size_error_px > 0 ? p_.paper_speed_mps : -p_.paper_speed_mps);
    // Target right of centre (positive offset) → turn right (negative ω).
    c.w = centre_ok ? 0 : (c.centre_error_px > 0 ? -1 : 1) * p_.paper_turn_dps * M_PI / 180;
    last_ = c;
    return c;
  }
  const double bearing = std::atan2(c.centre_error_px, p_.fx_px);  // positive = target to the right
  const double w_max = p_.max_turn_dps * M_PI / 180;
  c.w = centre_ok ? 0 : std::clamp(-p_.gain_w * bearing, -w_max, w_max);
  if (!size_ok && size_px > 1) {
    const double distance_error = p_.standoff_m * (p_.expected_size_px / size_px - 1);
    const double slow = 1.0 / (1.0 + std::pow(bearing / p_.turn_first_rad, 2));
    c.v = std::clamp(p_.gain_v * distance_error, -p_.max_speed_mps, p_.max_speed_mps) * slow;
    // Never slower than the paper's creep near the goal: a proportional law alone stalls there.
    if (std::abs(c.v) < p_.paper_speed_mps) c.v = std::copysign(p_.paper_speed_mps, distance_error);
  }
  last_ = c;
  return c;
}

}  // namespace waymark::servo
