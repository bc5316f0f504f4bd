// The one driver of the wall-target mission. It turns the forward camera's pink-border result,
// the code read in the border's window and the robot's sensors into the mission's input, steps the
// mission, and carries its output out through the caller's actuators. The console and
// `waymark-cli experiment wall` both run their missions through it, so the paper's table is
// measured on the operator's code path.
//
// The three steps are separate so that a threaded caller can hold its lock only for step():
// readCode() takes tens of milliseconds and dispatch() talks to devices.
#pragma once

#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "marker/pink_border.h"
#include "plan/navigator.h"
#include "servo/mission.h"
#include "vision/qr_pipeline.h"

namespace waymark::servo {

/// What the robot's sensors say at a control tick.
struct RobotSense {
  bool link_ok = true;
  bool estop = false;
  double v = 0, w = 0;  // measured velocities, m/s and rad/s
  bool gripper_present = true, paddles_open = false, paddles_closed = false, lift_up = false,
       lift_down = false, beam_broken = false;
  plan::NavState nav = plan::NavState::kIdle;  // the navigator's state
};

/// Where the mission's commands go: the robot link in the console, the simulated robot in the
/// experiment.
class MissionActuators {
 public:
  virtual ~MissionActuators() = default;
  virtual void stop() = 0;
  virtual void drive(double v_mps, double w_radps) = 0;
  virtual void gripper(GripperRequest r) = 0;
  /// Hands the robot over to navigation (ACT's goto); yaw in radians.
  virtual void startGoto(cv::Point2d goal, std::optional<double> yaw_rad) = 0;
};

/// A read of the code inside the border's window.
struct CodeRead {
  bool attempted = false;
  std::optional<std::string> text;  // the first decoded symbol's
  vision::PipelineTrace trace;
  double ms = 0;  // the read's time (conversion and pipeline)
};

class MissionDriver {
 public:
  /// How the experiment names the path it runs (the console's).
  static constexpr const char* kPath = "servo::MissionDriver (the console's mission path)";
  explicit MissionDriver(const MissionParams& p) : mission_(p) {}

  void start(double t);
  void abort(double t, const std::string& why) { mission_.abort(t, why); }
  const Mission& mission() const { return mission_; }
  bool active() const { return mission_.active(); }
  /// The mission asks for the next frame's code to be read.
  bool wantsRead() const { return want_read_; }
  /// The forward camera matters until the code is read; grasping and acting go by the sensors.
  bool looking() const;
  /// Navigation has the wheels (a goto was handed over): the mission's drive requests are not sent.
  bool navigating() const { return goto_started_; }

  /// Reads the code in the border's window of `image` (gray or BGR), when `want` and the border
  /// was found. Stateless: call it without the caller's mission lock.
  static CodeRead readCode(bool want, const cv::Mat& image, const marker::MarkerResult& m,
                           const vision::QrPipelineParams& qp);

  /// One control tick at mission time t. `m` is the border found in this tick's frame, nullptr
  /// when no frame was processed. Returns what to carry out (dispatch()); once a goto is handed
  /// over, navigation has the wheels and the output drives no more.
  MissionOutput step(double t, const marker::MarkerResult* m, const CodeRead& read,
                     const RobotSense& s);

  /// Carries an output out: STOP, then the drive, the gripper, the goto.
  static void dispatch(const MissionOutput& out, MissionActuators& act);

 private:
  Mission mission_;
  bool want_read_ = false;
  bool goto_started_ = false;
};

}  // namespace waymark::servo
