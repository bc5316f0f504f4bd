// waymark-cli decode: one result per image, in input order; JSON lines with --json.
#include <chrono>
#include <iostream>
#include <sstream>

#include "camera/image_file.h"
#include "cli/cli_common.h"
#include "cli/commands.h"
#include "common/json.h"
#include "decoders/backends.h"

namespace waymark::cli {

int runDecode(int argc, char** argv, int first) {
  Args a(argc, argv, first);
  std::string backend = "seed", profile, repeat_s;
  bool json = false, paper = false;
  int repeat = 1;
  std::vector<std::string> images;
  while (!a.done()) {
    if (a.option("--backend", &backend) || a.option("--profile", &profile) ||
        a.option("--repeat", &repeat_s)) {
      if (!a.error.empty()) break;
      continue;
    }
    if (a.option("--json")) { json = true; continue; }
    if (a.option("--paper")) { paper = true; continue; }
    if (a.peek().rfind("--", 0) == 0) {
      a.error = "unknown option " + a.peek();
      break;
    }
    images.push_back(a.next());
  }
  if (!repeat_s.empty() && !parseInt(repeat_s, 1, 100000, repeat))
    a.error = "--repeat takes a whole number from 1 to 100000";
  if (a.error.empty() && images.empty()) a.error = "no images given";
  vision::QrPipelineParams params = paper ? vision::paperParams() : vision::QrPipelineParams{};
  if (a.error.empty() && !profile.empty() && !applyProfile(profile, params)) return kExitUsage;
  std::unique_ptr<vision::Decoder> dec;
  if (a.error.empty()) {
    dec = dev::makeDecoder(backend, params);
    if (!dec) a.error = "unknown backend '" + backend + "' (seed, zbar, zxing, auto)";
  }
  if (!a.error.empty()) {
    std::cerr << "waymark-cli decode: " << a.error << "\n";
    return kExitUsage;
  }

  bool all_ok = true;
  for (const std::string& path : images) {
    cv::Mat gray;
    const Status load = dev::loadGrayImage(path, gray);
    vision::DecodeResult res;
    std::vector<double> times;
    if (load) {
      for (int i = 0; i < repeat; ++i) {
        const auto t0 = std::chrono::steady_clock::now();
        res = dec->decode(gray);
        times.push_back(
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                .count());
      }
    }
    const bool ok = load && !res.codes.empty();
    all_ok = all_ok && ok;
    const std::string error = !load ? load.message() : ok ? "" : res.status.message();
    const double ms = median(times);
    if (json) {
      std::ostringstream o;
      o << "{\"image\": " << jsonString(path) << ", \"ok\": " << (ok ? "true" : "false")
        << ", \"time_ms\": " << jsonNumber(ms, 3) << ", \"codes\": [";
      for (size_t k = 0; k < res.codes.size(); ++k)
        o << (k ? ", " : "") << symbolJson(res.codes[k]);
      o << "]";
      if (!ok) o << ", \"error\": " << jsonString(error.empty() ? "no code decoded" : error);
      o << "}";
      std::cout << o.str() << "\n";
    } else {
      std::cout << path << ": ";
      if (!ok) {
        std::cout << "FAILED (" << error << ")\n";
        continue;
      }
      std::cout << res.codes.size() << " code(s), " << jsonNumber(ms, 3) << " ms\n";
      for (const auto& c : res.codes)
        std::cout << "  v" << c.version << "-" << c.ec_level << " mask " << c.mask << " corrected "
                  << c.corrected << " orientation " << jsonNumber(c.orientation_deg, 1)
                  << " deg: " << jsonString(c.text) << "\n";
    }
  }
  return all_ok ? kExitOk : kExitSomeFailed;
}

}  // namespace waymark::cli
