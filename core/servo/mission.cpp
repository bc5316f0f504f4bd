#include "servo/mission.h"

#include <cmath>

namespace waymark::servo {

const char* missionStateName(MissionState s) {
  switch (s) {
    case MissionState::kIdle:
      return "IDLE";
    case MissionState::kSearch:
      return "SEARCH";
    case MissionState::kApproach:
      return "APPROACH";
    case MissionState::kAligned:
      return "ALIGNED";
    case MissionState::kRead:
      return "READ";
    case MissionState::kGrasp:
      return "GRASP";
    case MissionState::kAct:
      return "ACT";
    case MissionState::kDone:
      return "DONE";
    case MissionState::kFailed:
      return "FAILED";
  }
  return "?";
}

const ParamGroup<MissionParams>& missionParamGroup() {
  using P = MissionParams;
  static const ParamGroup<P> g{
      "mission",
      "Mission",
      {paramField(&P::search_turn_dps, {"search_turn_dps", "Search turn rate", "°/s", 1, 90, 1,
                                        "SEARCH rotation. Typical 20."}),
       paramField(&P::search_timeout_s, {"search_timeout_s", "Search timeout", "s", 1, 600, 1,
                                         "More than a full turn. Typical 40."}),
       paramField(&P::approach_timeout_s,
                  {"approach_timeout_s", "Approach timeout", "s", 1, 3600, 1,
                   "The paper's creep needs ~160 s from 2 m. Typical 400."}),
       paramField(&P::lost_timeout_s,
                  {"lost_timeout_s", "Target-lost timeout", "s", 0.1, 30, 0.1, "Typical 1.5."}),
       paramField(&P::settle_s, {"settle_s", "Settle", "s", 0, 10, 0.1,
                                 "Standing still before reading. Typical 0.4."}),
       paramField(&P::aligned_timeout_s,
                  {"aligned_timeout_s", "Aligned timeout", "s", 1, 120, 1, "Typical 6."}),
       paramField(&P::read_attempts, {"read_attempts", "Read attempts", "", 1, 200, 1,
                                      "Frames tried at READ. Typical 12."}),
       paramField(&P::read_timeout_s,
                  {"read_timeout_s", "Read timeout", "s", 0.5, 60, 0.5, "Typical 3."}),
       paramField(&P::grasp_timeout_s,
                  {"grasp_timeout_s", "Grasp timeout", "s", 1, 120, 1, "Typical 10."}),
       paramField(&P::act_timeout_s,
                  {"act_timeout_s", "Act timeout", "s", 1, 3600, 1, "Typical 180."})}};
  return g;
}

void Mission::start(double t) {
  history_.clear();
  reason_.clear();
  read_text_.clear();
  action_.reset();
  aligned_at_ = -1;
  started_ = t;
  servo_ = VisualServo(p_.servo);
  MissionOutput ignored;
  enter(MissionState::kSearch, t, "started", ignored);
}

void Mission::enter(MissionState s, double t, const std::string& what, MissionOutput& out) {
  state_ = s;
  entered_ = t;
  last_seen_ = t;
  still_since_ = -1;
  reads_ = 0;
  substep_ = 0;
  history_.push_back({t, s, what});
  out.state = s;
  out.event = std::string(missionStateName(s)) + (what.empty() ? "" : ": " + what);
}

void Mission::fail(double t, const std::string& why, MissionOutput& out) {
  reason_ = why;
  out.stop = true;
  out.drive = false;
  enter(MissionState::kFailed, t, why, out);
}

void Mission::abort(double t, const std::string& why) {
  if (!active()) return;
  MissionOutput ignored;
  fail(t, why, ignored);
}

bool Mission::timedOut(const MissionInput& in, double limit, const char* what, MissionOutput& out) {
  if (in.t - entered_ <= limit) return false;
  fail(in.t,
       std::string(what) + " timed out after " + std::to_string(static_cast<int>(limit)) + " s",
       out);
  return true;
}

MissionOutput Mission::step(const MissionInput& in) {
  MissionOutput out;
  out.state = state_;
  if (!active()) return out;
  if (in.estop) {
    fail(in.t, "e-stop", out);
    return out;
  }
  if (!in.link_ok) {
    fail(in.t, "robot link lost", out);
    return out;
  }
  if (in.marker_found) last_seen_ = in.t;
  switch (state_) {
    case MissionState::kSearch:
      stepSearch(in, out);
      break;
    case MissionState::kApproach:
      stepApproach(in, out);
      break;
    case MissionState::kAligned:
      stepAligned(in, out);
      break;
    case MissionState::kRead:
      stepRead(in, out);
      break;
    case MissionState::kGrasp:
      stepGrasp(in, out);
      break;
    case MissionState::kAct:
      stepAct(in, out);
      break;
    default:
      break;
  }
  out.state = state_;
  return out;
}

void Mission::stepSearch(const MissionInput& in, MissionOutput& out) {
  if (in.marker_found) {
    servo_.reset();
    out.stop = true;
    enter(MissionState::kApproach, in.t, "border seen", out);
    return;
  }
  if (timedOut(in, p_.search_timeout_s, "SEARCH", out)) return;
  out.drive = true;
  out.w = p_.search_turn_dps * M_PI / 180;
}

void Mission::stepApproach(const MissionInput& in, MissionOutput& out) {
  const double t = in.t;
  if (timedOut(in, p_.approach_timeout_s, "APPROACH", out)) return;
  if (!in.marker_found) {
    if (t - last_seen_ > p_.lost_timeout_s) {
      fail(t, "target lost during the approach", out);
      return;
    }
    out.drive = true;  // stand still (v = ω = 0) until it is seen again
    return;
  }
  if (!in.have_frame) return;
  const ServoCommand c = servo_.update(t, in.marker_size_px, in.marker_centre_x_px);
  if (c.aligned) {
    out.stop = true;
    if (aligned_at_ < 0) aligned_at_ = t;
    enter(MissionState::kAligned, t,
          "within " + std::to_string(static_cast<int>(p_.servo.tolerance_px)) + " px", out);
    return;
  }
  out.drive = true;
  out.v = c.v;
  out.w = c.w;
}

void Mission::stepAligned(const MissionInput& in, MissionOutput& out) {
  const double t = in.t;
  if (timedOut(in, p_.aligned_timeout_s, "ALIGNED", out)) return;
  if (!in.marker_found && t - last_seen_ > p_.lost_timeout_s) {
    fail(t, "target lost while aligned", out);
    return;
  }
  if (in.marker_found && in.have_frame) {
    const double we = std::abs(p_.servo.expected_size_px - in.marker_size_px);
    const double ce = std::abs(in.marker_centre_x_px - p_.servo.centre_x_px);
    if (we > 3 * p_.servo.tolerance_px || ce > 3 * p_.servo.tolerance_px) {
      servo_.reset();
      enter(MissionState::kApproach, t, "drifted out of alignment", out);
      return;
    }
  }
  const bool still = std::abs(in.v) < 0.005 && std::abs(in.w) < 0.01;
  if (!still) {
    still_since_ = -1;
    return;
  }
  if (still_since_ < 0) still_since_ = t;
  if (t - still_since_ >= p_.settle_s) enter(MissionState::kRead, t, "standing still", out);
}

void Mission::stepRead(const MissionInput& in, MissionOutput& out) {
  const double t = in.t;
  if (in.read_attempted) {
    ++reads_;
    if (in.read_text) {
      read_text_ = *in.read_text;
      ActionPayload a;
      const Status st = parseActionPayload(*in.read_text, p_.map_area, a);
      if (!st) {
        fail(t, st.message(), out);
        return;
      }
      action_ = a;
      if (a.action == ActionKind::kNone) {
        enter(MissionState::kDone, t, "code says: none", out);
        return;
      }
      if (!in.gripper_present) {
        fail(t, "the robot reports no gripper", out);
        return;
      }
      enter(MissionState::kGrasp, t,
            std::string("code says: ") + actionName(a.action) + " " + a.object, out);
      return;
    }
    if (reads_ >= p_.read_attempts) {
      fail(t, "code not read in " + std::to_string(reads_) + " frames", out);
      return;
    }
  }
  if (timedOut(in, p_.read_timeout_s, "READ", out)) return;
  out.want_read = true;
}

void Mission::stepGrasp(const MissionInput& in, MissionOutput& out) {
  const double t = in.t;
  if (timedOut(in, p_.grasp_timeout_s, "GRASP", out)) return;
  if (substep_ == 0) {
    if (!in.beam_broken) {
      fail(t, "nothing between the paddles (break beams clear)", out);
      return;
    }
    out.gripper = GripperRequest::kClose;
    substep_ = 1;
  } else if (substep_ == 1 && in.paddles_closed) {
    if (!in.beam_broken) {
      fail(t, "the object slipped (break beams clear after closing)", out);
      return;
    }
    out.gripper = GripperRequest::kLiftUp;
    substep_ = 2;
  } else if (substep_ == 2 && in.lift_up) {
    enter(MissionState::kAct, t, std::string("holding ") + action_->object, out);
    if (action_->action == ActionKind::kGoto) out.start_goto = action_;
  }
}

void Mission::stepAct(const MissionInput& in, MissionOutput& out) {
  const double t = in.t;
  const double limit =
      action_->action == ActionKind::kWait ? action_->wait_s + 5 : p_.act_timeout_s;
  if (timedOut(in, limit, "ACT", out)) return;
  switch (action_->action) {
    case ActionKind::kGrasp:
      enter(MissionState::kDone, t, "grasped " + action_->object, out);
      break;
    case ActionKind::kWait:
      if (t - entered_ >= action_->wait_s) enter(MissionState::kDone, t, "waited", out);
      break;
    case ActionKind::kRelease:
      if (substep_ == 0) {
        out.gripper = GripperRequest::kLiftDown;
        substep_ = 1;
      } else if (substep_ == 1 && in.lift_down) {
        out.gripper = GripperRequest::kOpen;
        substep_ = 2;
      } else if (substep_ == 2 && in.paddles_open)
        enter(MissionState::kDone, t, "released " + action_->object, out);
      break;
    case ActionKind::kGoto:
      if (in.nav == plan::NavState::kReached)
        enter(MissionState::kDone, t, "delivered " + action_->object, out);
      else if (in.nav == plan::NavState::kFailed || in.nav == plan::NavState::kStopped)
        fail(t, std::string("navigation ") + plan::navStateName(*in.nav), out);
      break;
    case ActionKind::kNone:
      enter(MissionState::kDone, t, "", out);
      break;
  }
}

}  // namespace waymark::servo
