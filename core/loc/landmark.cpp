#include "loc/landmark.h"

#include <cmath>
#include <fstream>

#include "common/yaml_io.h"

namespace waymark::loc {
namespace {

// Parses a decimal integer field: optional '-' when allowed, 1..max_digits digits, nothing else.
bool parseField(const std::string& f, bool allow_negative, size_t max_digits, long& v,
                std::string& why, const char* name) {
  size_t i = 0;
  bool neg = false;
  if (allow_negative && !f.empty() && f[0] == '-') {
    neg = true;
    i = 1;
  }
  if (i >= f.size()) {
    why = std::string(name) + " is empty";
    return false;
  }
  if (f.size() - i > max_digits) {
    why = std::string(name) + " has too many digits";
    return false;
  }
  long x = 0;
  for (; i < f.size(); ++i) {
    if (f[i] < '0' || f[i] > '9') {
      why = std::string(name) + " is not a decimal integer";
      return false;
    }
    x = x * 10 + (f[i] - '0');
  }
  v = neg ? -x : x;
  return true;
}

}  // namespace

Status parseLandmarkPayload(const std::string& text, LandmarkPayload& out) {
  auto bad = [&](const std::string& why) {
    return Status{StatusCode::kCorrupt, "landmark payload rejected: " + why, "payload"};
  };
  if (text.size() > 40) return bad("longer than 40 characters");
  if (text.rfind("WM:", 0) != 0) return bad("does not start with WM:");
  std::vector<std::string> f;
  size_t s = 3;
  while (true) {
    const size_t c = text.find(':', s);
    f.push_back(text.substr(s, c == std::string::npos ? std::string::npos : c - s));
    if (c == std::string::npos) break;
    s = c + 1;
  }
  if (f.size() != 1 && f.size() != 3 && f.size() != 4)
    return bad("needs 1, 3 or 4 fields after WM:");
  LandmarkPayload p;
  std::string why;
  if (!parseField(f[0], false, 9, p.id, why, "id")) return bad(why);
  if (f.size() == 1) {
    p.has_position = false;
    out = p;
    return Status::ok();
  }
  if (!parseField(f[1], true, 8, p.x_cm, why, "x") || !parseField(f[2], true, 8, p.y_cm, why, "y"))
    return bad(why);
  if (std::labs(p.x_cm) > 10000000 || std::labs(p.y_cm) > 10000000)
    return bad("position beyond 100 km");
  if (f.size() == 4) {
    if (!parseField(f[3], true, 3, p.yaw_deg, why, "yaw")) return bad(why);
    if (p.yaw_deg <= -360 || p.yaw_deg >= 360) return bad("yaw outside (-360, 360)");
  }
  out = p;
  return Status::ok();
}

std::string formatLandmarkPayload(const LandmarkPayload& p) {
  if (!p.has_position) return "WM:" + std::to_string(p.id);
  std::string s =
      "WM:" + std::to_string(p.id) + ":" + std::to_string(p.x_cm) + ":" + std::to_string(p.y_cm);
  if (p.yaw_deg != 0) s += ":" + std::to_string(p.yaw_deg);
  return s;
}

std::array<cv::Point2d, 4> Landmark::corners() const {
  const cv::Point2d e1(std::cos(yaw_rad), std::sin(yaw_rad)),
      e2(-std::sin(yaw_rad), std::cos(yaw_rad));
  const cv::Point2d c(x, y);
  const double h = size_m / 2;
  return {c - h * e1 - h * e2, c + h * e1 - h * e2, c + h * e1 + h * e2, c - h * e1 + h * e2};
}

Status LandmarkMap::load(const std::string& path) {
  YamlFile f;
  Status st = YamlFile::load(path, f);
  if (!st) return st;
  const YamlNode list = f["landmarks"];
  if (!list.isList()) return list.fail("needs a list of landmarks");
  std::map<long, Landmark> m;
  for (const YamlNode& n : list.items()) {
    // Unknown keys are refused: "x: 1,6" is valid YAML (x: 1 and a key "6"), and a typo.
    for (const std::string& k : n.keys())
      if (k != "id" && k != "x" && k != "y" && k != "yaw" && k != "size" && k != "sigma_x" &&
          k != "sigma_y" && k != "sigma_yaw")
        return n.fail("unknown key '" + k +
                      "' (a landmark has id, x, y, yaw, size, sigma_x, sigma_y, sigma_yaw)");
    Landmark l;
    l.id = n["id"].integer(0, 2147483647);
    l.x = n["x"].number();
    l.y = n["y"].number();
    l.yaw_rad = n["yaw"].number(0.0) * M_PI / 180;
    const YamlNode size = n["size"];
    l.size_m = size.number(kDefaultLandmarkSizeM);
    l.sigma_x = n["sigma_x"].number(0.0);
    l.sigma_y = n["sigma_y"].number(0.0);
    l.sigma_yaw_rad = n["sigma_yaw"].number(0.0) * M_PI / 180;
    if (!(st = f.status())) return st;
    if (!(l.sigma_x >= 0 && l.sigma_y >= 0 && l.sigma_yaw_rad >= 0))
      return n.fail("a standard deviation must not be negative");
    if (!(l.size_m > 0 && l.size_m < 10)) return size.fail("expected a size from 0 to 10 m");
    if (m.count(l.id)) return n["id"].fail("duplicate id " + std::to_string(l.id));
    m[l.id] = l;
  }
  if (!(st = f.status())) return st;
  by_id_ = std::move(m);
  return Status::ok();
}

Status LandmarkMap::save(const std::string& path) const {
  std::ofstream f(path);
  if (!f) return {StatusCode::kIoError, "cannot write", path};
  f << "# Waymark landmark map: metres and degrees, world frame (REP-103); sigma_*: the "
       "survey's\n# standard deviations\nlandmarks:\n";
  char buf[320];
  for (const auto& [id, l] : by_id_) {
    std::snprintf(buf, sizeof buf, "  - {id: %ld, x: %.4f, y: %.4f, yaw: %.2f, size: %.3f", id, l.x,
                  l.y, l.yaw_rad * 180 / M_PI, l.size_m);
    f << buf;
    if (l.sigma_x > 0 || l.sigma_y > 0 || l.sigma_yaw_rad > 0) {
      std::snprintf(buf, sizeof buf, ", sigma_x: %.4f, sigma_y: %.4f, sigma_yaw: %.3f", l.sigma_x,
                    l.sigma_y, l.sigma_yaw_rad * 180 / M_PI);
      f << buf;
    }
    f << "}\n";
  }
  return f ? Status::ok() : Status{StatusCode::kIoError, "write failed", path};
}

const Landmark* LandmarkMap::find(long id) const {
  const auto it = by_id_.find(id);
  return it == by_id_.end() ? nullptr : &it->second;
}

ResolvedLandmark resolveLandmark(const std::string& text, const LandmarkMap* map) {
  ResolvedLandmark r;
  LandmarkPayload p;
  r.status = parseLandmarkPayload(text, p);
  if (!r.status) return r;
  const Landmark* m = map ? map->find(p.id) : nullptr;
  if (!p.has_position) {
    if (m)
      r.landmark = *m;
    else
      r.status = {StatusCode::kNotFound,
                  "landmark " + std::to_string(p.id) +
                      " carries only its id and the landmark map does not hold it",
                  "payload"};
    return r;
  }
  r.landmark.id = p.id;
  r.landmark.x = p.x_cm / 100.0;
  r.landmark.y = p.y_cm / 100.0;
  r.landmark.yaw_rad = p.yaw_deg * M_PI / 180;
  if (m) {
    const double dyaw = std::remainder(m->yaw_rad - r.landmark.yaw_rad, 2 * M_PI);
    r.payload_off_m = std::hypot(m->x - r.landmark.x, m->y - r.landmark.y);
    r.payload_off_rad = dyaw;
    if (r.payload_off_m > 0.01 || std::abs(dyaw) > M_PI / 180) {
      r.disagrees_with_map = true;
      r.note = "payload of landmark " + std::to_string(p.id) + " disagrees with the map; map used";
    }
    r.landmark = *m;
  }
  return r;
}

}  // namespace waymark::loc
