#include "servo/action_payload.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

namespace waymark::servo {

const char* actionName(ActionKind k) {
  switch (k) {
    case ActionKind::kGrasp:
      return "grasp";
    case ActionKind::kRelease:
      return "release";
    case ActionKind::kGoto:
      return "goto";
    case ActionKind::kWait:
      return "wait";
    case ActionKind::kNone:
      return "none";
  }
  return "?";
}

std::string describeAction(const ActionPayload& a) {
  char args[96] = "";
  if (a.action == ActionKind::kGoto && a.goal_yaw_deg)
    std::snprintf(args, sizeof args, " (%.2f, %.2f) m, yaw %.0f°", a.goal.x, a.goal.y,
                  *a.goal_yaw_deg);
  else if (a.action == ActionKind::kGoto)
    std::snprintf(args, sizeof args, " (%.2f, %.2f) m", a.goal.x, a.goal.y);
  else if (a.action == ActionKind::kWait)
    std::snprintf(args, sizeof args, " %.1f s", a.wait_s);
  const bool with = a.action == ActionKind::kGoto || a.action == ActionKind::kWait;
  return std::string(actionName(a.action)) + args +
         (a.object.empty() ? ""
          : with           ? " with "
                           : " ") +
         a.object;
}

namespace {

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> parts;
  size_t start = 0;
  for (size_t i = 0; i <= s.size(); ++i)
    if (i == s.size() || s[i] == sep) {
      parts.push_back(s.substr(start, i - start));
      start = i + 1;
    }
  return parts;
}

/// A plain decimal: [+-]?digits[.digits] with at most 8 digits before the point and 6 after.
bool plainDecimal(const std::string& s, double& v) {
  size_t i = 0;
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
  size_t int_digits = 0, frac_digits = 0;
  while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) ++i, ++int_digits;
  if (i < s.size() && s[i] == '.') {
    ++i;
    while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) ++i, ++frac_digits;
    if (frac_digits == 0) return false;
  }
  if (i != s.size() || int_digits == 0 || int_digits > 8 || frac_digits > 6) return false;
  v = std::strtod(s.c_str(), nullptr);
  return std::isfinite(v);
}

Status refuse(const std::string& why) {
  return {StatusCode::kInvalidArgument, "action refused: " + why};
}

}  // namespace

Status parseActionPayload(const std::string& text, const cv::Rect2d& area, ActionPayload& out) {
  out = {};
  if (text.size() > kMaxActionPayload)
    return refuse("payload is " + std::to_string(text.size()) + " bytes (at most " +
                  std::to_string(kMaxActionPayload) + ")");
  for (unsigned char c : text)
    if (c < 0x20 || c > 0x7E) return refuse("payload has a non-printable or non-ASCII byte");
  const std::vector<std::string> f = split(text, ':');
  if (f.size() < 3 || f[0] != "WMA") return refuse("not a WMA:<object>:<action>[:<args>] payload");
  if (f.size() > 4) return refuse("too many fields");
  const std::string& obj = f[1];
  if (obj.empty() || obj.size() > 32) return refuse("object name must be 1–32 characters");
  for (unsigned char c : obj)
    if (!(std::islower(c) || std::isdigit(c) || c == '_' || c == '-'))
      return refuse("object name may hold only a–z, 0–9, '_' and '-'");
  out.object = obj;
  const std::string& act = f[2];
  const bool has_args = f.size() == 4;
  if (act == "grasp" || act == "release" || act == "none") {
    if (has_args) return refuse("'" + act + "' takes no arguments");
    out.action = act == "grasp"     ? ActionKind::kGrasp
                 : act == "release" ? ActionKind::kRelease
                                    : ActionKind::kNone;
    return Status::ok();
  }
  if (act == "wait") {
    double s;
    if (!has_args || !plainDecimal(f[3], s)) return refuse("'wait' needs a duration in seconds");
    if (!(s > 0 && s <= 600)) return refuse("wait must be more than 0 and at most 600 s");
    out.action = ActionKind::kWait;
    out.wait_s = s;
    return Status::ok();
  }
  if (act == "goto") {
    if (!has_args) return refuse("'goto' needs x,y[,yaw]");
    const std::vector<std::string> a = split(f[3], ',');
    if (a.size() < 2 || a.size() > 3) return refuse("'goto' needs x,y[,yaw]");
    double x, y, yaw = 0;
    if (!plainDecimal(a[0], x) || !plainDecimal(a[1], y) ||
        (a.size() == 3 && !plainDecimal(a[2], yaw)))
      return refuse("'goto' coordinates must be plain decimal numbers");
    if (!(x >= area.x && x <= area.x + area.width && y >= area.y && y <= area.y + area.height))
      return refuse("destination (" + a[0] + ", " + a[1] + ") lies outside the map");
    if (a.size() == 3 && !(yaw > -360 && yaw < 360))
      return refuse("goto yaw must lie in (−360, 360) degrees");
    out.action = ActionKind::kGoto;
    out.goal = {x, y};
    if (a.size() == 3) out.goal_yaw_deg = yaw;
    return Status::ok();
  }
  return refuse("unknown action '" + act.substr(0, 24) +
                "' (allowed: grasp, release, goto, wait, none)");
}

}  // namespace waymark::servo
