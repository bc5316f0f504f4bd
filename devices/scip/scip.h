// Hokuyo SCIP 2.0 (docs/scip2.md): the line codec (checksums, 2/3/4-character encodings), the
// laser client (SCIP2.0, VV, PP, II, BM/QT, GD single scans, MD continuous scans) and the scan
// it produces. The simulator's SCIP server shares the codec.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "common/status.h"
#include "transport/byte_stream.h"

namespace waymark::dev::scip {

/// The longest line either side expects: a data line is 64 characters and its sum, an echo at
/// most a command, ';' and a 16-character tag, an info line "KEY:value;sum". A longer line can
/// only be noise that ate a line end; it is dropped and counted, and reading resumes after the
/// next line end (docs/arcos-notes.md, "SCIP on receive").
constexpr size_t kMaxLineChars = 128;

/// (sum of bytes & 0x3F) + 0x30.
char checksum(const std::string& s);
/// Each character carries 6 bits, value + 0x30, most significant first.
std::string encodeValue(uint32_t v, int chars);
/// Decodes `chars` characters at s[pos]; nullopt on a character outside 0x30–0x6F.
std::optional<uint32_t> decodeValue(const std::string& s, size_t pos, int chars);

/// Data lines of a scan: values encoded with `chars` characters each, split into lines of at
/// most 64 characters, each line followed by its checksum and LF.
std::string encodeDataBlock(const std::vector<uint32_t>& values, int chars);
/// Joins data lines (each "payload + sum"), checking each checksum; false on a bad line.
bool joinDataLines(const std::vector<std::string>& lines, std::string& joined);

struct LaserScan {
  double stamp_s = 0;           // receive time (client clock)
  uint32_t device_time_ms = 0;  // the scanner's 24-bit timestamp
  double angle_min = 0;         // rad, REP-103 (counter-clockwise, 0 = straight ahead)
  double angle_increment = 0;   // rad per reading
  double range_min_m = 0, range_max_m = 0;
  std::vector<float> ranges_m;  // NaN where the scanner reported an error code (< DMIN), or
                                // where the data line carrying the reading was damaged
};

struct ScipParams {
  std::string model;
  int dmin = 20, dmax = 5600, ares = 1024, amin = 44, amax = 725, afrt = 384, scan_rpm = 600;
};

/// One reply: the echoed command, the status, and the remaining lines (checksums stripped only
/// from the data the caller asks for).
struct Reply {
  std::string echo, status;
  bool status_sum_ok = false;  // the status line's checksum holds (noise did not make the status)
  std::vector<std::string> lines;
};

/// The "KEY:value;S" lines of a VV, PP or II reply, S the checksum of "KEY:value". S is the last
/// character and may itself be ';'. A line whose sum fails is left out.
std::map<std::string, std::string> parseInfo(const std::vector<std::string>& lines);

/// What a SCIP 2.0 reply status means, in words ("hardware trouble" for 50–97).
std::string statusMeaning(const std::string& status);

class ScipClient {
 public:
  explicit ScipClient(ByteStream& link, int timeout_ms = 1000)
      : link_(link), timeout_ms_(timeout_ms) {}

  /// SCIP2.0, then VV / PP / II; parameters available from params().
  Status connect();
  Status laserOn();
  Status laserOff();
  /// GD over [amin, amax]: one scan, 3-character data.
  Status singleScan(LaserScan& out, int cluster = 1);
  /// MD: continuous scans (count 0 = until laserOff), then nextScan() returns each one.
  Status startContinuous(int interval = 0, int count = 0, int cluster = 1);
  /// Waits up to timeout_ms for the next MD scan; kNotFound on timeout, kCorrupt on a bad line.
  Status nextScan(LaserScan& out, int timeout_ms);

  const ScipParams& params() const { return params_; }
  const std::map<std::string, std::string>& versionInfo() const { return vv_; }
  /// Lines refused: bad checksums, overlong lines, replies cut short by a lost line end.
  uint64_t badLines() const { return bad_lines_; }

 private:
  Status command(const std::string& cmd, Reply& reply, const std::string& ok_statuses = "00");
  bool readLine(std::string& line, int timeout_ms);
  bool readReply(Reply& r, int timeout_ms);
  Status parseScan(const Reply& r, int start, int cluster, LaserScan& out);

  ByteStream& link_;
  int timeout_ms_;
  std::string rx_;
  bool overlong_ = false;                 // inside a line already too long: skip to its line end
  std::string md_echo_;                   // the running MD command, as every scan's reply echoes it
  std::optional<std::string> next_echo_;  // a reply's first line, met while reading the last
  ScipParams params_;
  std::map<std::string, std::string> vv_;
  int md_start_ = 0, md_cluster_ = 1;
  uint64_t bad_lines_ = 0;
};

}  // namespace waymark::dev::scip
