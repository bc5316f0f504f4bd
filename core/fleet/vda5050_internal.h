// What the vehicle's order logic (vda5050.cpp) and its messages (vda5050_messages.cpp) share.
#pragma once

#include <algorithm>
#include <cmath>
#include <iterator>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <type_traits>

#include "fleet/vda5050.h"

namespace waymark::fleet::detail {

using nlohmann::json;

inline constexpr double kPi = 3.14159265358979323846;

/// Reads a required field of a type; "" when it is there, else what is wrong.
template <class T>
inline std::string need(const json& j, const char* key, T& out, const std::string& where) {
  if (!j.is_object() || !j.contains(key)) return where + key + " is missing";
  const json& v = j.at(key);
  if constexpr (std::is_same_v<T, std::string>) {
    if (!v.is_string()) return where + key + " is not a string";
  } else if constexpr (std::is_same_v<T, bool>) {
    if (!v.is_boolean()) return where + key + " is not a boolean";
  } else if constexpr (std::is_same_v<T, uint32_t>) {
    if (!v.is_number_unsigned() || v.get<uint64_t>() > 0xffffffffull)
      return where + key + " is not a uint32";
  } else {
    if (!v.is_number() || !std::isfinite(v.get<double>())) return where + key + " is not a number";
  }
  out = v.get<T>();
  return "";
}

/// The optional number `key` of j (nullopt when absent); `bad` is set when it is not a number.
inline std::optional<double> optNumber(const json& j, const char* key, std::string& bad,
                                       const std::string& where) {
  if (!j.contains(key)) return std::nullopt;
  if (!j.at(key).is_number() || !std::isfinite(j.at(key).get<double>())) {
    bad = where + key + " is not a number";
    return std::nullopt;
  }
  return j.at(key).get<double>();
}

inline const char* kSupportedNodeActions[] = {"pick", "drop"};
inline const char* kSupportedInstantActions[] = {
    "cancelOrder", "startPause", "stopPause", "initPosition", "stateRequest", "factsheetRequest"};

template <size_t N>
inline bool among(const std::string& s, const char* (&list)[N]) {
  return std::find_if(std::begin(list), std::end(list), [&](const char* c) { return s == c; }) !=
         std::end(list);
}

inline bool terminal(const std::string& status) {
  return status == "FINISHED" || status == "FAILED";
}
/// Standing still, as `driving` means it.
inline bool still(const VehicleSense& s) {
  return std::fabs(s.v) < 0.01 && std::fabs(s.w) < 0.02;
}
inline double wrapAngle(double a) {
  return std::atan2(std::sin(a), std::cos(a));
}

}  // namespace waymark::fleet::detail
