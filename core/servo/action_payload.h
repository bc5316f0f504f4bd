// Instructions carried by a wall target's code: WMA:<object>:<action>[:<args>].
//   object   1–32 of [a-z0-9_-] (what stands in front of the code)
//   action   grasp | release | goto | wait | none      (an allow-list; anything else is refused)
//   args     goto: x,y[,yaw] in metres and degrees (world frame, inside the map)
//            wait: seconds, 0 < s ≤ 600;   grasp, release, none: no arguments
// The whole payload is at most 128 bytes, printable ASCII. Numbers are plain decimals (optional
// sign, digits, optional fraction): no exponents, no hex, no inf/nan. Parsing is strict: every
// refusal names its reason, and a refused payload makes the robot do nothing.
#pragma once

#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "common/status.h"

namespace waymark::servo {

constexpr size_t kMaxActionPayload = 128;

enum class ActionKind { kGrasp, kRelease, kGoto, kWait, kNone };
const char* actionName(ActionKind k);

struct ActionPayload {
  std::string object;
  ActionKind action = ActionKind::kNone;
  cv::Point2d goal;  // goto
  std::optional<double> goal_yaw_deg;
  double wait_s = 0;  // wait
};

/// The action as an operator reads it, with what it acts on and its arguments: "grasp cup",
/// "goto (1.00, 1.50) m, yaw 90° with cup", "wait 3.0 s with cup".
std::string describeAction(const ActionPayload& a);

/// Parses and checks a payload; `map_area` bounds goto destinations (world frame, m).
Status parseActionPayload(const std::string& text, const cv::Rect2d& map_area, ActionPayload& out);

}  // namespace waymark::servo
