#include "scip/scip.h"

#include <cmath>
#include <cstdio>
#include <limits>

#include "common/stats.h"

namespace waymark::dev::scip {

char checksum(const std::string& s) {
  unsigned sum = 0;
  for (unsigned char c : s) sum += c;
  return static_cast<char>((sum & 0x3F) + 0x30);
}

std::string encodeValue(uint32_t v, int chars) {
  std::string s(static_cast<size_t>(chars), '0');
  for (int i = chars - 1; i >= 0; --i) {
    s[static_cast<size_t>(i)] = static_cast<char>((v & 0x3F) + 0x30);
    v >>= 6;
  }
  return s;
}

std::optional<uint32_t> decodeValue(const std::string& s, size_t pos, int chars) {
  if (pos + static_cast<size_t>(chars) > s.size()) return std::nullopt;
  uint32_t v = 0;
  for (int i = 0; i < chars; ++i) {
    const int c = static_cast<unsigned char>(s[pos + i]) - 0x30;
    if (c < 0 || c > 0x3F) return std::nullopt;
    v = (v << 6) | static_cast<uint32_t>(c);
  }
  return v;
}

std::string encodeDataBlock(const std::vector<uint32_t>& values, int chars) {
  std::string raw;
  for (uint32_t v : values) raw += encodeValue(v, chars);
  std::string out;
  for (size_t i = 0; i < raw.size(); i += 64) {
    const std::string line = raw.substr(i, 64);
    out += line;
    out += checksum(line);
    out += '\n';
  }
  return out;
}

bool joinDataLines(const std::vector<std::string>& lines, std::string& joined) {
  joined.clear();
  for (const std::string& l : lines) {
    if (l.size() < 2) return false;
    const std::string payload = l.substr(0, l.size() - 1);
    if (checksum(payload) != l.back()) return false;
    joined += payload;
  }
  return true;
}

bool ScipClient::readLine(std::string& line, int timeout_ms) {
  const double deadline = steadySeconds() + timeout_ms / 1000.0;
  while (true) {
    const size_t nl = rx_.find('\n');
    if (nl != std::string::npos) {
      line = rx_.substr(0, nl);
      if (!line.empty() && line.back() == '\r') line.pop_back();
      rx_.erase(0, nl + 1);
      if (!overlong_ && line.size() <= kMaxLineChars) return true;
      overlong_ = false;  // the end of a line too long to be real: dropped
      ++bad_lines_;
      continue;
    }
    if (rx_.size() > kMaxLineChars) {
      overlong_ = true;  // keep nothing of it; wait for its end
      rx_.clear();
    }
    const double left = deadline - steadySeconds();
    if (left <= 0) return false;
    uint8_t buf[4096];
    const int n = link_.read(buf, sizeof buf, std::max(1, static_cast<int>(left * 1000)));
    if (n < 0) return false;
    rx_.append(reinterpret_cast<char*>(buf), static_cast<size_t>(n));
  }
}

bool ScipClient::readReply(Reply& r, int timeout_ms) {
  r = {};
  std::string line;
  if (next_echo_) {
    line = *next_echo_;
    next_echo_.reset();
  } else {
    // Skip stray empty lines before the echo.
    do {
      if (!readLine(line, timeout_ms)) return false;
    } while (line.empty());
  }
  r.echo = line;
  if (!readLine(line, timeout_ms)) return false;
  r.status_sum_ok = line.size() >= 3 && checksum(line.substr(0, 2)) == line[2];
  if (line.size() >= 3 && !r.status_sum_ok) ++bad_lines_;
  r.status = line.substr(0, 2);
  while (readLine(line, timeout_ms) && !line.empty()) {
    if (!md_echo_.empty() && line == md_echo_) {
      // The next scan's echo: noise ate this reply's closing empty line. End it here (it is
      // incomplete, and its data fails its checks) and start the next one from this line.
      next_echo_ = line;
      ++bad_lines_;
      break;
    }
    r.lines.push_back(line);
  }
  return true;
}

Status ScipClient::command(const std::string& cmd, Reply& reply, const std::string& ok) {
  const std::string out = cmd + "\n";
  Status st = link_.write(reinterpret_cast<const uint8_t*>(out.data()), out.size());
  if (!st) return st;
  // Replies to earlier MD scans may still be arriving: skip replies to other commands, and
  // scans (status 99), which no command is answered with. A stream left running from before a
  // reconnection echoes the very MD that starts the new one.
  for (int i = 0; i < 50; ++i) {
    if (!readReply(reply, timeout_ms_))
      return {StatusCode::kIoError, "no reply to " + cmd, link_.describe()};
    if (reply.echo == cmd && reply.status != "99") break;
  }
  if (reply.echo != cmd)
    return {StatusCode::kCorrupt, "reply does not echo " + cmd, link_.describe()};
  for (size_t i = 0; i + 1 < ok.size(); i += 2)
    if (reply.status == ok.substr(i, 2)) return Status::ok();
  return {StatusCode::kCorrupt,
          cmd + " failed with status " + reply.status + " (" + statusMeaning(reply.status) + ")",
          link_.describe()};
}

std::map<std::string, std::string> parseInfo(const std::vector<std::string>& lines) {
  std::map<std::string, std::string> m;
  for (const std::string& l : lines) {
    // The separator is the character before the sum, never the last ';' found.
    if (l.size() < 3 || l[l.size() - 2] != ';') continue;
    const std::string body = l.substr(0, l.size() - 2);
    const size_t colon = body.find(':');
    if (colon == std::string::npos || checksum(body) != l.back()) continue;
    m[body.substr(0, colon)] = body.substr(colon + 1);
  }
  return m;
}

Status ScipClient::connect() {
  Reply r;
  // SCIP2.0 answers 00, or 0E when the scanner is already in SCIP 2.0 mode.
  Status st = command("SCIP2.0", r, "000E");
  if (!st) return st;
  if (!(st = command("VV", r))) return st;
  vv_ = parseInfo(r.lines);
  if (!(st = command("PP", r))) return st;
  const auto pp = parseInfo(r.lines);
  auto get = [&](const char* k, int& v) {
    const auto it = pp.find(k);
    if (it != pp.end()) v = std::atoi(it->second.c_str());
  };
  if (pp.count("MODL")) params_.model = pp.at("MODL");
  get("DMIN", params_.dmin);
  get("DMAX", params_.dmax);
  get("ARES", params_.ares);
  get("AMIN", params_.amin);
  get("AMAX", params_.amax);
  get("AFRT", params_.afrt);
  get("SCAN", params_.scan_rpm);
  if (params_.ares <= 0 || params_.amax < params_.amin)
    return {StatusCode::kCorrupt, "PP reply has an impossible scan geometry", link_.describe()};
  return command("II", r);
}

Status ScipClient::laserOn() {
  Reply r;
  return command("BM", r, "0002");  // 02: already on
}

Status ScipClient::laserOff() {
  Reply r;
  return command("QT", r);
}

Status ScipClient::parseScan(const Reply& r, int start, int cluster, LaserScan& out) {
  if (r.lines.empty())
    return {StatusCode::kCorrupt, "scan reply without timestamp", link_.describe()};
  std::string joined;
  if (!joinDataLines({r.lines[0]}, joined) || joined.size() != 4) {
    ++bad_lines_;
    return {StatusCode::kCorrupt, "bad timestamp line", link_.describe()};
  }
  out.device_time_ms = decodeValue(joined, 0, 4).value_or(0);
  // Data lines, each checked on its own: a damaged line costs its own readings (NaN), not the
  // whole scan. A run of damaged lines fills as many 64-character slots as its length says (a
  // lost line end merges two lines, a forged one splits a line in two); the scan is refused
  // only when the lengths no longer add up.
  const size_t readings = static_cast<size_t>((params_.amax - start) / cluster + 1);
  const size_t expected = readings * 3;
  std::vector<bool> good;
  joined.clear();
  size_t bad_run = 0;  // characters, line ends included, of the damaged lines not yet placed
  auto placeBad = [&](size_t chars) {
    joined.append(chars, '0');
    good.insert(good.end(), chars, false);
  };
  for (size_t k = 1; k < r.lines.size(); ++k) {
    const std::string& l = r.lines[k];
    const bool last = k + 1 == r.lines.size();
    const std::string payload = l.size() >= 2 ? l.substr(0, l.size() - 1) : std::string();
    if (l.size() >= 2 && checksum(payload) == l.back() && (payload.size() == 64 || last)) {
      if (bad_run) placeBad(64 * std::max<size_t>(1, (bad_run + 33) / 66));
      bad_run = 0;
      joined += payload;
      good.insert(good.end(), payload.size(), true);
    } else {
      bad_run += l.size() + 1;
      ++bad_lines_;
    }
  }
  if (bad_run && joined.size() < expected) placeBad(expected - joined.size());
  if (joined.size() != expected) {
    ++bad_lines_;
    return {StatusCode::kCorrupt, "scan data does not add up to its readings (damaged line ends)",
            link_.describe()};
  }
  out.stamp_s = steadySeconds();
  const double step = 2 * M_PI / params_.ares;
  out.angle_increment = step * cluster;
  out.angle_min = (start - params_.afrt + (cluster - 1) / 2.0) * step;
  out.range_min_m = params_.dmin / 1000.0;
  out.range_max_m = params_.dmax / 1000.0;
  out.ranges_m.clear();
  for (size_t i = 0; i < joined.size(); i += 3) {
    if (!(good[i] && good[i + 1] && good[i + 2])) {
      out.ranges_m.push_back(std::numeric_limits<float>::quiet_NaN());  // from a damaged line
      continue;
    }
    const auto v = decodeValue(joined, i, 3);
    if (!v) {
      // A flip of bit 6 or 7 leaves the line's 6-bit sum as it was but always puts the
      // character outside 0x30–0x6F: this reading is damaged, the line's others are not.
      ++bad_lines_;
      out.ranges_m.push_back(std::numeric_limits<float>::quiet_NaN());
      continue;
    }
    out.ranges_m.push_back(*v < static_cast<uint32_t>(params_.dmin)
                               ? std::numeric_limits<float>::quiet_NaN()
                               : static_cast<float>(*v / 1000.0));
  }
  return Status::ok();
}

Status ScipClient::singleScan(LaserScan& out, int cluster) {
  char cmd[32];
  std::snprintf(cmd, sizeof cmd, "GD%04d%04d%02d", params_.amin, params_.amax, cluster);
  Reply r;
  const Status st = command(cmd, r);
  if (!st) return st;
  return parseScan(r, params_.amin, cluster, out);
}

Status ScipClient::startContinuous(int interval, int count, int cluster) {
  char cmd[32];
  std::snprintf(cmd, sizeof cmd, "MD%04d%04d%02d%01d%02d", params_.amin, params_.amax, cluster,
                interval, count);
  Reply r;
  const Status st = command(cmd, r);
  md_echo_ = cmd;
  md_start_ = params_.amin;
  md_cluster_ = cluster;
  return st;
}

Status ScipClient::nextScan(LaserScan& out, int timeout_ms) {
  Reply r;
  const double deadline = steadySeconds() + timeout_ms / 1000.0;
  while (true) {
    const int left = static_cast<int>((deadline - steadySeconds()) * 1000);
    if (left <= 0 || !readReply(r, left))
      return {StatusCode::kNotFound, "no scan within the timeout"};
    if (r.echo.rfind("MD", 0) != 0 && r.echo.rfind("MS", 0) != 0) continue;
    if (r.status == "99") break;
    // A status the scanner really sent (its sum holds) that is neither data nor the
    // acknowledgement: the scanner stopped measuring and says why.
    if (r.status_sum_ok && r.status != "00")
      return {StatusCode::kIoError,
              "the scanner reports status " + r.status + " (" + statusMeaning(r.status) + ")",
              link_.describe()};
  }
  return parseScan(r, md_start_, md_cluster_, out);
}

std::string statusMeaning(const std::string& status) {
  if (status == "00") return "accepted";
  if (status == "99") return "scan data";
  if (status == "0E") return "unknown command";
  if (status == "10") return "the laser is off";
  if (status.size() == 2 && status >= "50" && status <= "97") return "hardware trouble";
  return "command refused";
}

}  // namespace waymark::dev::scip
