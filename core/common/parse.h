// Strict readers for values given on a command line or in a form: the whole text must be the
// value, inside its range; anything else is refused (no silent 0 from atof, no port 127 from
// "127.0.0.1:18301").
#pragma once

#include <cstdint>
#include <string>

namespace waymark {

/// A decimal integer in [lo, hi].
bool parseInt(const std::string& s, int lo, int hi, int& out);
/// A finite decimal number in [lo, hi].
bool parseDouble(const std::string& s, double lo, double hi, double& out);
/// A byte count: a whole number with an optional K, M or G (powers of 1024), in [lo, hi].
bool parseBytes(const std::string& s, uint64_t lo, uint64_t hi, uint64_t& out);
/// "HOST:PORT", "[V6]:PORT" or a bare "PORT" (which leaves `host` as it was: a default, or
/// empty); the port in [0, 65535]. The host is not resolved.
bool parseHostPort(const std::string& s, std::string& host, uint16_t& port);

}  // namespace waymark
