// Minimal JSON text output for the CLI's one-object-per-line reports. Writing only: Waymark reads
// structured files (YAML, and JSON as YAML 1.2) with yaml-cpp instead: common/yaml_io.h.
#pragma once

#include <string>

namespace waymark {

/// Returns s as a JSON string literal, quotes included. s is taken as UTF-8; control characters
/// and invalid UTF-8 bytes are escaped (invalid bytes as U+FFFD), so the output is always valid
/// JSON.
std::string jsonString(const std::string& s);

/// Formats a finite double with up to `decimals` digits after the point; NaN/inf become null.
std::string jsonNumber(double v, int decimals = 3);

}  // namespace waymark
