// Ceiling landmarks: the payload contract WM:<id>[:<x_cm>:<y_cm>[:<yaw_deg>]] (QR alphanumeric,
// fits version 1), parsed strictly, and the optional landmark map YAML
// (landmarks: [{id, x, y, yaw, size[, sigma_x, sigma_y, sigma_yaw]}], metres and degrees) that
// overrides or completes payloads. A code that carries only its id (WM:<id>) needs the map.
#pragma once

#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "common/status.h"

namespace waymark::loc {

constexpr double kDefaultLandmarkSizeM = 0.12;

struct LandmarkPayload {
  long id = 0;
  long x_cm = 0, y_cm = 0;
  long yaw_deg = 0;
  bool has_position = true;  // false: WM:<id> alone (a surveyed map gives the position)
};

/// Parses a landmark payload. Rejects (kCorrupt, with the reason) anything that is not exactly
/// "WM:" id [":" x ":" y [":" yaw]] with decimal integers (id ≥ 0, at most 9 digits; x and y
/// optionally negative, |v| ≤ 10⁷ cm; yaw in (−360, 360)).
Status parseLandmarkPayload(const std::string& text, LandmarkPayload& out);
std::string formatLandmarkPayload(const LandmarkPayload& p);

/// A landmark as localization uses it: centre and reading direction in the world frame.
struct Landmark {
  long id = 0;
  double x = 0, y = 0;  // m
  double yaw_rad = 0;   // direction top-left → top-right finder, counter-clockwise from +x
  double size_m = kDefaultLandmarkSizeM;
  /// How well the map knows the pose (a survey's standard deviations); 0: not said.
  double sigma_x = 0, sigma_y = 0, sigma_yaw_rad = 0;
  /// World positions of the symbol's outer corners: top-left, top-right, bottom-right, bottom-left
  /// (bottom-left lies 90° counter-clockwise of the reading direction, seen from above).
  std::array<cv::Point2d, 4> corners() const;
};

class LandmarkMap {
 public:
  /// Loads `landmarks: [{id, x, y, yaw, size, sigma_x, sigma_y, sigma_yaw}]` (the σ optional);
  /// duplicate ids and non-finite values are refused.
  Status load(const std::string& path);
  Status save(const std::string& path) const;
  void add(const Landmark& l) { by_id_[l.id] = l; }
  const Landmark* find(long id) const;
  const std::map<long, Landmark>& all() const { return by_id_; }
  bool empty() const { return by_id_.empty(); }

 private:
  std::map<long, Landmark> by_id_;
};

/// What a decoded code says about itself, checked against the map.
struct ResolvedLandmark {
  Status status;  // not ok: rejected (bad payload, unknown id with no position …)
  Landmark landmark;
  bool disagrees_with_map = false;  // payload and map differ (> 1 cm or > 1°): flagged, map used
  double payload_off_m = -1;        // the payload's position from the map's (< 0: not compared)
  double payload_off_rad = 0;
  std::string note;
};

/// Resolves a code's text: a valid payload gives the landmark, the map (if any) overrides its
/// position and completes its size; disagreements are flagged. A payload with only an id needs
/// the map (kNotFound without it).
ResolvedLandmark resolveLandmark(const std::string& text, const LandmarkMap* map);

}  // namespace waymark::loc
