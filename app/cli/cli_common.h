// Shared pieces of the waymark-cli commands: argument cursor, timing, JSON of decoded symbols.
#pragma once

#include <string>
#include <vector>

#include "common/parse.h"
#include "common/stats.h"
#include "common/status.h"
#include "vision/qr_pipeline.h"

namespace waymark::cli {

constexpr int kExitOk = 0, kExitSomeFailed = 1, kExitUsage = 2;

/// Walks argv; options may be written "--name value" or "--name=value".
class Args {
 public:
  Args(int argc, char** argv, int first) : args_(argv + first, argv + argc) {}
  bool done() const { return i_ >= args_.size(); }
  const std::string& peek() const { return args_[i_]; }
  /// If the next argument is option `name`, consumes it (and its value when `value` is given).
  /// Sets error when the value is missing.
  bool option(const std::string& name, std::string* value = nullptr);
  /// A flag: true (and `set` made true) when the next argument is `name`.
  bool flag(const std::string& name, bool& set) { return option(name) && (set = true); }
  std::string next() { return args_[i_++]; }
  /// Consumes the next argument as the one FILE of a command: an unknown option or a second
  /// file sets error.
  void file(std::string& path);
  std::string error;

 private:
  std::vector<std::string> args_;
  size_t i_ = 0;
};

/// The JSON object of one decoded symbol, as documented for `decode --json`.
std::string symbolJson(const vision::DecodedSymbol& s);

/// The pipeline's time per stage over many images: each stage's share of the total and its mean
/// and p99 per image, for the benchmarks' `--stages` table (before/after a change, one run).
class StageTable {
 public:
  /// Adds one image's trace; `extra_ms` is work after the pipeline (the pose), shown as a row.
  void add(const vision::PipelineTrace& trace, double extra_ms = 0);
  void print(const char* extra_name = "pose") const;

 private:
  std::vector<std::vector<double>> ms_;  // per stage, per image
  std::vector<double> total_;
};

/// Loads a tuning profile into params or prints the error; returns false on error.
bool applyProfile(const std::string& path, vision::QrPipelineParams& params);

}  // namespace waymark::cli
