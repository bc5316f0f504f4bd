// Visual servoing onto the wall target from the pink border's image: its height says how far the
// target is (size ∝ 1/distance), its centre's horizontal offset which way to turn.
//   paper        every 200 ms: forward or back at 10 mm/s by the sign of (expected − measured)
//                size, rotate at 1°/s towards the centre, each axis stops within 5 px.
//   proportional every frame: v = gain_v · d* · (w*/w − 1) — exactly gain_v × the distance error,
//                since size ∝ 1/d — and ω = −gain_w · bearing, both limited; the same tolerances.
#pragma once

#include "common/params.h"

namespace waymark::servo {

enum class ControllerKind { kPaper = 0, kProportional = 1 };
const char* controllerName(ControllerKind k);

struct ServoParams {
  ControllerKind controller = ControllerKind::kProportional;
  /// Border size (px, its height: no foreshortening when seen at an angle) at the grasping
  /// stand-off: fy · border side / distance.
  double expected_size_px = 420;
  /// Stand-off distance camera → target at that size, m (scales the proportional gain).
  double standoff_m = 0.25;
  /// Aligned when |expected − measured| size and |centre offset| are both within this, px.
  double tolerance_px = 5;
  /// Image centre column the target should sit on, px, and the focal length, px.
  double centre_x_px = 320, fx_px = 560;
  // The paper's controller.
  double paper_period_s = 0.2, paper_speed_mps = 0.010, paper_turn_dps = 1.0;
  // The proportional controller.
  double gain_v = 0.8, gain_w = 1.5;  // 1/s
  double max_speed_mps = 0.35, max_turn_dps = 40;
  /// Slows the approach while the bearing error is large (cosine-like weight): turn first.
  double turn_first_rad = 0.35;
};

const ParamGroup<ServoParams>& servoParamGroup();

struct ServoCommand {
  double v = 0, w = 0;   // m/s, rad/s (REP-103: w > 0 turns left)
  bool aligned = false;  // both errors within tolerance
  double size_error_px = 0, centre_error_px = 0;
};

/// One controller instance holds the paper controller's 200 ms period.
class VisualServo {
 public:
  explicit VisualServo(ServoParams p = {}) : p_(p) {}
  void reset() {
    last_update_ = -1e9;
    last_ = {};
  }
  /// t: seconds; size_px and centre_x_px of the border in this frame.
  ServoCommand update(double t, double size_px, double centre_x_px);
  const ServoParams& params() const { return p_; }

 private:
  ServoParams p_;
  double last_update_ = -1e9;
  ServoCommand last_;
};

}  // namespace waymark::servo
