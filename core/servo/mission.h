// The wall-target mission as a state machine over plain inputs (no devices): SEARCH (rotate until
// the border is seen) → APPROACH (visual servo) → ALIGNED (stand still) → READ (decode the code in
// the border's window) → GRASP (close, then lift) → ACT (do what the code says) → DONE, or FAILED
// with a reason. Every state has a timeout; losing the target, an e-stop or a lost link stop the
// robot and say why. The caller feeds one MissionInput per control tick and carries out the
// MissionOutput (velocity, gripper, navigation hand-over).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "common/params.h"
#include "plan/navigator.h"
#include "servo/action_payload.h"
#include "servo/gripper_request.h"
#include "servo/visual_servo.h"

namespace waymark::servo {

enum class MissionState {
  kIdle,
  kSearch,
  kApproach,
  kAligned,
  kRead,
  kGrasp,
  kAct,
  kDone,
  kFailed
};
const char* missionStateName(MissionState s);

struct MissionParams {
  ServoParams servo;
  double search_turn_dps = 20;      // SEARCH rotation (left)
  double search_timeout_s = 40;     // more than a full turn
  double approach_timeout_s = 400;  // the paper's 10 mm/s creep needs ~160 s from 2 m
  double lost_timeout_s = 1.5;      // APPROACH/ALIGNED without the border this long → FAILED
  double settle_s = 0.4;            // ALIGNED: standing still this long before reading
  double aligned_timeout_s = 6;     // ALIGNED: never settles (drifting) → FAILED
  int read_attempts = 12;           // READ: frames tried
  double read_timeout_s = 3;
  double grasp_timeout_s = 10;
  double act_timeout_s = 180;
  cv::Rect2d map_area{-1e3, -1e3, 2e3, 2e3};  // goto destinations must lie inside
};

/// The mission's own rows (rotation and timeouts); the servo's are in servoParamGroup().
const ParamGroup<MissionParams>& missionParamGroup();

struct MissionInput {
  double t = 0;
  bool estop = false;
  bool link_ok = true;
  bool have_frame = false;  // a new forward frame was processed this tick
  bool marker_found = false;
  double marker_size_px = 0, marker_centre_x_px = 0;
  bool read_attempted = false;           // the QR pipeline ran on this frame's window
  std::optional<std::string> read_text;  // what it decoded (first symbol)
  double v = 0, w = 0;                   // measured robot velocities
  bool gripper_present = true, paddles_open = false, paddles_closed = false, lift_up = false,
       lift_down = false, beam_broken = false;
  /// Navigation's state once ACT has handed a goto over to it; empty before.
  std::optional<plan::NavState> nav;
};

struct MissionOutput {
  MissionState state = MissionState::kIdle;
  bool drive = false;  // send (v, w)
  double v = 0, w = 0;
  bool stop = false;       // send STOP now
  bool want_read = false;  // decode the next frame's window
  GripperRequest gripper = GripperRequest::kNone;
  std::optional<ActionPayload> start_goto;  // hand over to navigation now
  std::string event;                        // a state change or a refusal, for the log
};

struct MissionEvent {
  double t = 0;
  MissionState state = MissionState::kIdle;
  std::string what;
};

class Mission {
 public:
  explicit Mission(MissionParams p = {}) : p_(p), servo_(p.servo) {}
  void start(double t);
  void abort(double t, const std::string& why);
  MissionOutput step(const MissionInput& in);
  MissionState state() const { return state_; }
  bool active() const {
    return state_ != MissionState::kIdle && state_ != MissionState::kDone &&
           state_ != MissionState::kFailed;
  }
  const std::string& reason() const { return reason_; }
  const std::vector<MissionEvent>& history() const { return history_; }
  const std::optional<ActionPayload>& action() const { return action_; }
  const std::string& readText() const { return read_text_; }
  /// Time the robot first stood aligned (s since start), −1 before.
  double timeToAlign() const { return aligned_at_ < 0 ? -1 : aligned_at_ - started_; }
  const MissionParams& params() const { return p_; }

 private:
  void enter(MissionState s, double t, const std::string& what, MissionOutput& out);
  void fail(double t, const std::string& why, MissionOutput& out);
  /// True (and FAILED) when the state has lasted over `limit` s.
  bool timedOut(const MissionInput& in, double limit, const char* what, MissionOutput& out);
  // One state's step each (step() has handled the E-STOP and the link).
  void stepSearch(const MissionInput& in, MissionOutput& out);
  void stepApproach(const MissionInput& in, MissionOutput& out);
  void stepAligned(const MissionInput& in, MissionOutput& out);
  void stepRead(const MissionInput& in, MissionOutput& out);
  void stepGrasp(const MissionInput& in, MissionOutput& out);
  void stepAct(const MissionInput& in, MissionOutput& out);

  MissionParams p_;
  VisualServo servo_;
  MissionState state_ = MissionState::kIdle;
  double started_ = 0, entered_ = 0, last_seen_ = 0, still_since_ = -1, aligned_at_ = -1;
  int reads_ = 0, substep_ = 0;
  std::string reason_, read_text_;
  std::optional<ActionPayload> action_;
  std::vector<MissionEvent> history_;
};

}  // namespace waymark::servo
