// waymark-cli bench: every backend on the same corpus images, one after another, single-threaded,
// in one run, so ratios between them are fair on a noisy machine.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <sstream>

#include <opencv2/core/utility.hpp>

#include "camera/corpus_manifest.h"
#include "camera/image_file.h"
#include "cli/cli_common.h"
#include "cli/commands.h"
#include "common/json.h"
#include "decoders/backends.h"

namespace waymark::cli {
namespace {

struct Row {
  std::string name;
  int exact = 0, misreads = 0, extras = 0, expected = 0;
  std::vector<double> ms;
  std::vector<std::string> failures;
  std::vector<int> found;  // per image: codes read exactly
};

std::vector<std::string> splitComma(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string x;
  while (std::getline(ss, x, ','))
    if (!x.empty()) out.push_back(x);
  return out;
}

/// One backend's result on one image, into its row: time, codes read exactly, misreads and extras
/// (dev::scoreCodes), and (with --failures) what it missed or misread.
void scoreImage(const dev::CorpusItem& item, bool unreadable, const vision::DecodeResult& res,
                const std::vector<double>& t, bool show_failures, Row& row) {
  row.expected += item.n_codes;
  if (unreadable) {
    row.ms.push_back(0);
    row.found.push_back(0);
    return;
  }
  row.ms.push_back(median(t));
  std::vector<std::string> texts;
  std::vector<std::array<cv::Point2f, 4>> corners;
  for (const auto& c : res.codes) {
    texts.push_back(c.text);
    corners.push_back(c.corners);
  }
  const dev::CodeScore sc = dev::scoreCodes(item, texts, corners);
  row.exact += sc.found;
  row.misreads += sc.misreads;
  row.extras += sc.extras;
  row.found.push_back(sc.found);
  if (!show_failures) return;
  for (const std::string& m : sc.misread)
    row.failures.push_back("MISREAD " + item.image_name + ": " + jsonString(m));
  if (sc.missed.empty()) return;
  std::string what =
      item.n_codes == 1
          ? (res.status ? std::string("wrong text") : res.status.message())
          : std::to_string(sc.missed.size()) + " of " + std::to_string(item.n_codes) + " codes";
  if (item.n_codes > 1 && !item.corners.empty()) {
    const auto& q = item.corners[sc.missed[0]];
    what += ", the first at (" + jsonNumber((q[0].x + q[2].x) / 2, 0) + ", " +
            jsonNumber((q[0].y + q[2].y) / 2, 0) + ")";
  }
  row.failures.push_back("missed  " + item.image_name + " (" + what + ")");
}

/// Every backend's rate, misreads and times, with its ratios to seed's and zxing's medians.
void printSummary(const std::string& corpus, size_t images, int unreadable, int repeat,
                  const std::vector<Row>& rows) {
  double seed_median = 0, zxing_median = 0, zxing_p90 = 0;
  for (const Row& r : rows) {
    if (r.name == "seed") seed_median = median(r.ms);
    if (r.name == "zxing") {
      zxing_median = median(r.ms);
      zxing_p90 = percentile(r.ms, 90);
    }
  }
  std::printf(
      "corpus: %s (%zu images, %d unreadable), repeat %d, single-threaded, decode time only\n",
      corpus.c_str(), images, unreadable, repeat);
  std::printf("%-11s %11s %7s %9s %7s %10s %9s %12s %13s %16s %13s\n", "backend", "exact", "rate",
              "misreads", "extras", "median_ms", "p90_ms", "median/seed", "median/zxing",
              "p90/zxing_median", "p90/zxing_p90");
  auto ratio = [](double a, double b) { return b > 0 ? jsonNumber(a / b, 2) : std::string("-"); };
  for (const Row& r : rows) {
    const double med = median(r.ms), p90 = percentile(r.ms, 90);
    std::printf("%-11s %5d/%-5d %6.2f%% %9d %7d %10.3f %9.3f %12s %13s %16s %13s\n", r.name.c_str(),
                r.exact, r.expected, r.expected ? 100.0 * r.exact / r.expected : 0.0, r.misreads,
                r.extras, med, p90, ratio(med, seed_median).c_str(),
                ratio(med, zxing_median).c_str(), ratio(p90, zxing_median).c_str(),
                ratio(p90, zxing_p90).c_str());
  }
  if (zxing_median > 0)
    std::printf(
        "targets: issue 15, seed >= 95%% with 0 misreads, median/zxing <= 0.8, "
        "p90/zxing_median <= 2; issue 29, on the real photos seed >= 114 codes, on the team's "
        "sheets >= 98%% (high versions >= 95%%), 0 misreads, p90/zxing_p90 <= 1.0 (zxing = "
        "zxing-cpp %s)\n",
        dev::zxingVersion().c_str());
}

/// Slowest first by the first backend: where the tail of the time distribution comes from.
void printPerImage(const std::vector<dev::CorpusItem>& items, const std::vector<cv::Mat>& grays,
                   const std::vector<Row>& rows) {
  std::vector<size_t> order(items.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](size_t x, size_t y) { return rows[0].ms[x] > rows[0].ms[y]; });
  std::printf("\nper image (ms, codes read/expected), slowest first by %s:\n",
              rows[0].name.c_str());
  for (size_t i : order) {
    std::printf("%-48s %5dx%-5d", items[i].image_name.c_str(), grays[i].cols, grays[i].rows);
    for (const Row& r : rows)
      std::printf("  %-6s %8.3f %d/%d", r.name.c_str(), r.ms[i], r.found[i], items[i].n_codes);
    std::printf("\n");
  }
}

/// The seed pipeline once more per image, traced, with the other backends run before each run as
/// in the timed ones (the last of `repeat` runs is kept): where its time goes. Run alone, one
/// image over and over, it would find the processor's caches and branch history trained on that
/// very image, as no camera frame does, and its stages would look up to twice as fast as they are.
void printStages(const std::vector<cv::Mat>& grays,
                 const std::vector<std::unique_ptr<vision::Decoder>>& decoders,
                 const vision::QrPipelineParams& params, int repeat) {
  StageTable table;
  for (const cv::Mat& g : grays) {
    if (g.empty()) continue;
    vision::PipelineTrace trace;
    for (int r = 0; r < repeat; ++r) {
      for (const auto& d : decoders)
        if (d->name() != "seed") d->decode(g);
      trace = vision::runQrPipeline(g, params);
    }
    table.add(trace);
  }
  std::printf("\nper stage, seed:\n");
  table.print();
}

}  // namespace

int runBench(int argc, char** argv, int first) {
  cv::setNumThreads(1);  // single-threaded, as the reference decoders run
  Args a(argc, argv, first);
  std::string corpus, repeat_s, backends_s = "seed,seed-paper,zbar,zxing,auto", profile;
  bool show_failures = false, stages = false, per_image = false;
  int repeat = 3;
  while (!a.done() && a.error.empty()) {
    if (a.option("--corpus", &corpus) || a.option("--repeat", &repeat_s) ||
        a.option("--backends", &backends_s) || a.option("--profile", &profile))
      continue;
    if (a.flag("--failures", show_failures)) continue;
    if (a.flag("--stages", stages)) continue;
    if (a.flag("--per-image", per_image)) continue;
    a.error = "unknown argument " + a.peek();
  }
  if (a.error.empty() && corpus.empty()) a.error = "--corpus DIR is required";
  if (a.error.empty() && !repeat_s.empty() && !parseInt(repeat_s, 1, 1000, repeat))
    a.error = "--repeat takes a whole number from 1 to 1000";
  vision::QrPipelineParams params;
  if (a.error.empty() && !profile.empty() && !applyProfile(profile, params)) return kExitUsage;
  std::vector<Row> rows;
  std::vector<std::unique_ptr<vision::Decoder>> decoders;
  for (const std::string& n : splitComma(backends_s)) {
    auto d = n == "seed-paper" ? dev::makeDecoder("seed", vision::paperParams())
                               : dev::makeDecoder(n, params);
    if (!d) {
      a.error = "unknown backend '" + n + "'";
      break;
    }
    decoders.push_back(std::move(d));
    rows.push_back({n});
  }
  if (!a.error.empty()) {
    std::cerr << "waymark-cli bench: " << a.error << "\n";
    return kExitUsage;
  }
  std::vector<dev::CorpusItem> items;
  const Status st = dev::readCorpusManifest(corpus, items);
  if (!st) {
    std::cerr << "waymark-cli bench: " << st.text() << "\n";
    return kExitUsage;
  }
  // Load (and convert to gray) once, outside the timing: decode time only.
  std::vector<cv::Mat> grays(items.size());
  int unreadable = 0;
  for (size_t i = 0; i < items.size(); ++i) {
    const Status s = dev::loadGrayImage(items[i].image_path, grays[i]);
    if (!s) {
      std::cerr << "warning: " << s.text() << "\n";
      ++unreadable;
    }
  }
  // Image by image, the backends' runs interleaved (each repeat runs every backend once, in an
  // order that turns): the load of a shared machine drifts over a run, and interleaving gives
  // every backend the same share of it, so the ratios between them hold even when the times do
  // not.
  for (size_t i = 0; i < items.size(); ++i) {
    std::vector<vision::DecodeResult> res(decoders.size());
    std::vector<std::vector<double>> t(decoders.size());
    for (int r = 0; r < repeat && !grays[i].empty(); ++r)
      for (size_t k = 0; k < decoders.size(); ++k) {
        // Who goes first turns with the image and the round: the first to read an image pays
        // for bringing it into the caches (up to twice as slow on a large photo), so a fixed
        // order would favour the later backends.
        const size_t b = (k + i + static_cast<size_t>(r)) % decoders.size();
        const auto t0 = std::chrono::steady_clock::now();
        res[b] = decoders[b]->decode(grays[i]);
        t[b].push_back(
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                .count());
      }
    for (size_t b = 0; b < decoders.size(); ++b)
      scoreImage(items[i], grays[i].empty(), res[b], t[b], show_failures, rows[b]);
  }
  printSummary(corpus, items.size(), unreadable, repeat, rows);
  if (per_image) printPerImage(items, grays, rows);
  if (stages) printStages(grays, decoders, params, repeat);
  if (show_failures)
    for (const Row& r : rows)
      for (const auto& f : r.failures) std::printf("%s: %s\n", r.name.c_str(), f.c_str());
  return kExitOk;
}

}  // namespace waymark::cli
