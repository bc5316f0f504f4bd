#include "common/parse.h"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace waymark {

namespace {
// strtol and strtod skip leading white space: a value must be the whole text.
bool startsClean(const std::string& s) {
  return !s.empty() && !std::isspace(static_cast<unsigned char>(s[0]));
}
}  // namespace

bool parseInt(const std::string& s, int lo, int hi, int& out) {
  if (!startsClean(s)) return false;
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(s.c_str(), &end, 10);
  if (errno != 0 || *end != '\0' || v < lo || v > hi) return false;
  out = static_cast<int>(v);
  return true;
}

bool parseDouble(const std::string& s, double lo, double hi, double& out) {
  if (!startsClean(s)) return false;
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s.c_str(), &end);
  if (errno != 0 || *end != '\0' || !std::isfinite(v) || v < lo || v > hi) return false;
  out = v;
  return true;
}

bool parseBytes(const std::string& s, uint64_t lo, uint64_t hi, uint64_t& out) {
  if (s.empty() || s[0] < '0' || s[0] > '9') return false;
  char* end = nullptr;
  errno = 0;
  const unsigned long long v = std::strtoull(s.c_str(), &end, 10);
  if (errno != 0) return false;
  int shift = 0;
  const std::string unit(end);
  if (unit == "K")
    shift = 10;
  else if (unit == "M")
    shift = 20;
  else if (unit == "G")
    shift = 30;
  else if (!unit.empty())
    return false;
  if (v > (hi >> shift)) return false;
  const uint64_t bytes = static_cast<uint64_t>(v) << shift;
  if (bytes < lo || bytes > hi) return false;
  out = bytes;
  return true;
}

bool parseHostPort(const std::string& s, std::string& host, uint16_t& port) {
  std::string h = host, p = s;
  bool named = false;
  if (!s.empty() && s[0] == '[') {
    const size_t close = s.find(']');
    if (close == std::string::npos || close + 1 >= s.size() || s[close + 1] != ':') return false;
    h = s.substr(1, close - 1);
    p = s.substr(close + 2);
    named = true;
  } else if (const size_t colon = s.rfind(':'); colon != std::string::npos) {
    if (s.find(':') != colon) return false;  // a bare IPv6 address needs its brackets
    h = s.substr(0, colon);
    p = s.substr(colon + 1);
    named = true;
  }
  int v = 0;
  if ((named && h.empty()) || !parseInt(p, 0, 65535, v)) return false;
  host = h;
  port = static_cast<uint16_t>(v);
  return true;
}

}  // namespace waymark
