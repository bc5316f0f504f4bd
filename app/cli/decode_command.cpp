// waymark-cli decode: one result per image, in input order; JSON lines with --json.
#include <chrono>
#include <iostream>
#include <sstream>

#include "camera/image_file.h"
#include "cli/cli_common.h"
#include "cli/commands.h"
#include "common/json.h"
#include "decoders/backends.h"
#include "vision/qr_pipeline.h"

namespace waymark::cli {

namespace {

/// --trace: what the seed pipeline did, pass by pass and triple by triple (to stderr), for
/// "why did this image fail / take long".
void printTrace(const cv::Mat& gray, const vision::QrPipelineParams& params, std::ostream& o) {
  const vision::PipelineTrace t = vision::runQrPipeline(gray, params);
  o << "trace: " << t.passes.size() << " pass(es), " << t.decoded.size() << " decoded, "
    << jsonNumber(t.total_ms, 3) << " ms" << (t.failure.empty() ? "" : " — " + t.failure) << "\n";
  if (t.pass_scale != 1)
    o << "  read from the " << (t.pass_scale == 2 ? "half" : "quarter")
      << "-size copy: the positions below are in its pixels (x" << t.pass_scale << ")\n";
  if (t.half_size_ms > 0)
    o << "  the reduced copies read nothing (" << jsonNumber(t.half_size_ms, 3)
      << " ms): read at full size\n";
  for (size_t pi = 0; pi < t.passes.size(); ++pi) {
    const auto& p = t.passes[pi];
    o << "  pass " << pi << (p.inverted ? " inverted" : "") << " method " << int(p.method)
      << ": threshold " << p.binarize.threshold << ", " << p.finders.hits.size() << " hits, "
      << p.finders.candidates.size() << " candidates, " << p.postures.codes.size() << " triples, "
      << p.codes.size() << " tried\n";
    for (size_t i = 0; i < p.finders.candidates.size(); ++i) {
      const auto& c = p.finders.candidates[i];
      o << "    candidate " << i << " (" << jsonNumber(c.centre.x, 1) << ", "
        << jsonNumber(c.centre.y, 1) << ") module " << jsonNumber(c.module_px, 2) << " hits "
        << c.hits_h << "+" << c.hits_v << "\n";
    }
    for (const auto& ct : p.codes)
      o << "    triple " << ct.posture.tl << "/" << ct.posture.tr << "/" << ct.posture.bl << " dim "
        << ct.posture.estimated_dim << " score " << jsonNumber(ct.posture.score, 3) << ": "
        << (ct.decode.status
                ? "decoded (" + ct.read_by + "; " + std::to_string(ct.readings) + " readings) " +
                      ct.decode.content.text
                : ct.decode.status.text() + " (" + std::to_string(ct.readings) + " readings)")
        << (ct.decode.status || ct.sampling.bits.dim() < 21
                ? ""
                : " (fixed modules " +
                      jsonNumber(100 * qr::functionPatternAgreement(ct.sampling.bits), 0) +
                      " % right)")
        << "\n";
  }
}

}  // namespace

int runDecode(int argc, char** argv, int first) {
  Args a(argc, argv, first);
  std::string backend = "seed", profile, repeat_s;
  bool json = false, paper = false, trace = false, passes = false;
  int repeat = 1;
  std::vector<std::string> images;
  while (!a.done()) {
    if (a.option("--backend", &backend) || a.option("--profile", &profile) ||
        a.option("--repeat", &repeat_s)) {
      if (!a.error.empty()) break;
      continue;
    }
    if (a.flag("--json", json)) continue;
    if (a.flag("--paper", paper)) continue;
    if (a.flag("--trace", trace)) continue;
    if (a.flag("--passes", passes)) continue;
    if (a.peek().rfind("--", 0) == 0) {
      a.error = "unknown option " + a.peek();
      break;
    }
    images.push_back(a.next());
  }
  if (!repeat_s.empty() && !parseInt(repeat_s, 1, 100000, repeat))
    a.error = "--repeat takes a whole number from 1 to 100000";
  if (a.error.empty() && images.empty() && !passes) a.error = "no images given";
  vision::QrPipelineParams params = paper ? vision::paperParams() : vision::QrPipelineParams{};
  if (a.error.empty() && !profile.empty() && !applyProfile(profile, params)) return kExitUsage;
  if (a.error.empty() && passes && images.empty()) {
    // The seed pipeline's retry order with these settings, and nothing decoded.
    std::cout << vision::passOrderText(vision::defaultPassOrder(), params);
    return 0;
  }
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
    if (load && trace) printTrace(gray, params, std::cerr);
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
