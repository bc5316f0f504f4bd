// "Keep the last good one": a file that loaded is copied aside; when it is corrupt at the next
// start, the copy is loaded instead and the operator is told which file was bad and why. The file
// itself is never written (the operator's broken edit stays as it is, to be fixed).
#pragma once

#include <functional>
#include <string>

#include "common/status.h"

namespace waymark {

struct LastGoodResult {
  Status status;           // the file's own load: ok, or why it was refused
  bool used_copy = false;  // the last good copy was loaded instead
  std::string copy_path;   // where that copy lives
};

/// Loads `path` with `load`. On success, keeps a copy in `cache_dir` (created if missing; an
/// empty dir keeps none). On failure, loads the last good copy if there is one. The result's
/// status is the file's own; the load succeeded if status is ok or used_copy is true.
LastGoodResult loadKeepingLastGood(const std::string& path, const std::string& cache_dir,
                                   const std::function<Status(const std::string&)>& load);

}  // namespace waymark
