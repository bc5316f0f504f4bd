#include "cli/cli_common.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <sstream>

#include "common/json.h"
#include "vision/pipeline_profile.h"

namespace waymark::cli {

void Args::file(std::string& path) {
  if (!peek().empty() && peek()[0] == '-')
    error = "unknown argument " + peek();
  else if (!path.empty())
    error = "one FILE";
  else
    path = next();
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

namespace {
constexpr const char* kStageNames[] = {"binarize",   "finder scan", "posture",  "edges",
                                       "correction", "revision",    "sampling", "decode",
                                       "half size",  "other"};
constexpr size_t kStages = sizeof kStageNames / sizeof kStageNames[0];
}  // namespace

void StageTable::add(const vision::PipelineTrace& trace, double extra_ms) {
  if (ms_.empty()) ms_.resize(kStages + 1);
  double s[kStages] = {};
  for (const auto& p : trace.passes) {
    const auto& t = p.times;
    const double v[] = {t.binarize_ms,   t.finder_ms,   t.posture_ms,  t.edges_ms,
                        t.correction_ms, t.revision_ms, t.sampling_ms, t.decode_ms};
    for (size_t k = 0; k < kStages - 2; ++k) s[k] += v[k];
  }
  s[kStages - 2] = trace.half_size_ms;  // a half-size copy that read nothing
  double staged = 0;
  for (size_t k = 0; k + 1 < kStages; ++k) staged += s[k];
  s[kStages - 1] = std::max(0.0, trace.total_ms - staged);  // pass set-up, the rectified views
  for (size_t k = 0; k < kStages; ++k) ms_[k].push_back(s[k]);
  ms_[kStages].push_back(extra_ms);
  total_.push_back(trace.total_ms + extra_ms);
}

void StageTable::print(const char* extra_name) const {
  if (total_.empty()) return;
  double sum_total = 0;
  for (double t : total_) sum_total += t;
  std::printf("%-12s %8s %10s %10s %10s\n", "stage", "share", "mean_ms", "median_ms", "p99_ms");
  for (size_t k = 0; k < ms_.size(); ++k) {
    double sum = 0;
    for (double t : ms_[k]) sum += t;
    if ((k == kStages || k == kStages - 2) && sum == 0) continue;
    std::printf("%-12s %7.1f%% %10.4f %10.4f %10.4f\n", k < kStages ? kStageNames[k] : extra_name,
                sum_total > 0 ? 100 * sum / sum_total : 0.0, sum / ms_[k].size(), median(ms_[k]),
                percentile(ms_[k], 99));
  }
  std::printf("%-12s %7.1f%% %10.4f %10.4f %10.4f\n", "total", 100.0, sum_total / total_.size(),
              median(total_), percentile(total_, 99));
}

std::string symbolJson(const vision::DecodedSymbol& s) {
  std::ostringstream o;
  o << "{\"text\": " << jsonString(s.text) << ", \"corners\": [";
  for (int k = 0; k < 4; ++k)
    o << (k ? ", " : "") << "[" << jsonNumber(s.corners[k].x, 1) << ", "
      << jsonNumber(s.corners[k].y, 1) << "]";
  o << "], \"version\": " << s.version
    << ", \"ec_level\": " << (s.ec_level.empty() ? "null" : jsonString(s.ec_level))
    << ", \"mask\": " << (s.mask >= 0 ? std::to_string(s.mask) : "null")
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
