#include "common/last_good.h"

#include <cstdio>
#include <filesystem>
#include <system_error>

namespace waymark {
namespace {

// One copy per file: its name, and a hash of its absolute path (two lab.yaml in two folders).
std::string copyPathFor(const std::string& path, const std::string& dir) {
  std::error_code ec;
  const std::filesystem::path abs = std::filesystem::absolute(path, ec);
  const std::string key = ec ? path : abs.string();
  uint64_t h = 1469598103934665603ull;  // FNV-1a
  for (unsigned char c : key) h = (h ^ c) * 1099511628211ull;
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return dir + "/" + std::filesystem::path(path).filename().string() + "." + hex;
}

}  // namespace

LastGoodResult loadKeepingLastGood(const std::string& path, const std::string& cache_dir,
                                   const std::function<Status(const std::string&)>& load) {
  LastGoodResult r;
  r.status = load(path);
  if (cache_dir.empty()) return r;
  r.copy_path = copyPathFor(path, cache_dir);
  std::error_code ec;
  if (r.status) {
    // Written beside, then renamed: a crash mid-copy never leaves a half copy as the last good one.
    std::filesystem::create_directories(cache_dir, ec);
    const std::string tmp = r.copy_path + ".tmp";
    std::filesystem::copy_file(path, tmp, std::filesystem::copy_options::overwrite_existing, ec);
    if (!ec) std::filesystem::rename(tmp, r.copy_path, ec);
    return r;
  }
  if (std::filesystem::exists(r.copy_path, ec) && load(r.copy_path)) r.used_copy = true;
  return r;
}

}  // namespace waymark
