#include "cli/cli_common.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <sstream>

#include "common/json.h"
#include "vision/pipeline_profile.h"

namespace waymark::cli {

void Args::file(std::string& path) {
  if (!peek().empty() && peek()[0] == '-') error = "unknown argument " + peek();
  else if (!path.empty()) error = "one FILE";
  else path = next();
}

bool Args::option(const std::string& name, std::string* value) {
  if (done()) return false;
  const std::string& a = args_[i_];
  if (a == name) {
    ++i_;
    if (value) {
      if (done()) {
        error = name + " needs a value";
        return true;
      }
      *value = args_[i_++];
    }
    return true;
  }
  if (value && a.rfind(name + "=", 0) == 0) {
    *value = a.substr(name.size() + 1);
    ++i_;
    return true;
  }
  return false;
}

bool parseInt(const std::string& s, int lo, int hi, int& out) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(s.c_str(), &end, 10);
  if (errno != 0 || *end != '\0' || v < lo || v > hi) return false;
  out = static_cast<int>(v);
  return true;
}

std::string symbolJson(const vision::DecodedSymbol& s) {
  std::ostringstream o;
  o << "{\"text\": " << jsonString(s.text) << ", \"corners\": [";
  for (int k = 0; k < 4; ++k)
    o << (k ? ", " : "") << "[" << jsonNumber(s.corners[k].x, 1) << ", "
      << jsonNumber(s.corners[k].y, 1) << "]";
  o << "], \"version\": " << s.version << ", \"ec_level\": "
    << (s.ec_level.empty() ? "null" : jsonString(s.ec_level)) << ", \"mask\": "
    << (s.mask >= 0 ? std::to_string(s.mask) : "null")
    << ", \"orientation_deg\": " << jsonNumber(s.orientation_deg, 1)
    << ", \"corrected\": " << (s.corrected >= 0 ? std::to_string(s.corrected) : "null");
  if (s.structured_append.index >= 0)
    o << ", \"structured_append\": {\"index\": " << s.structured_append.index
      << ", \"count\": " << s.structured_append.count
      << ", \"parity\": " << s.structured_append.parity << "}";
  o << "}";
  return o.str();
}

bool applyProfile(const std::string& path, vision::QrPipelineParams& params) {
  const Status st = vision::loadProfile(path, params);
  if (!st) std::cerr << "waymark-cli: profile: " << st.text() << "\n";
  return st.isOk();
}

}  // namespace waymark::cli
