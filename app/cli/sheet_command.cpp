// waymark-cli sheet: pages of many codes with known texts, photographed (devices/decoders/
// code_sheet.h), written as a corpus that `waymark-cli bench` scores: every code's text and
// corners in manifest.jsonl, and each image's texts one per line in its .txt.
#include <cstdio>
#include <fstream>
#include <iostream>

#include <sys/stat.h>

#include "cli/cli_common.h"
#include "cli/commands.h"
#include "common/json.h"
#include "decoders/code_sheet.h"

namespace waymark::cli {
namespace {

bool parseVersions(const std::string& s, int& a, int& b) {
  const size_t dash = s.find('-');
  if (dash == std::string::npos) return parseInt(s, 1, 40, a) && parseInt(s, 1, 40, b);
  return parseInt(s.substr(0, dash), 1, 40, a) && parseInt(s.substr(dash + 1), 1, 40, b) && a <= b;
}

bool writeFile(const std::string& path, const void* data, size_t n) {
  std::ofstream f(path, std::ios::binary);
  f.write(static_cast<const char*>(data), static_cast<std::streamsize>(n));
  return static_cast<bool>(f.flush());
}

std::string codeJson(const dev::SheetCode& c) {
  std::string s = "{\"text\": " + jsonString(c.text) +
                  ", \"version\": " + std::to_string(c.version) + ", \"corners\": [";
  for (int i = 0; i < 4; ++i)
    s += std::string(i ? ", " : "") + "[" + jsonNumber(c.corners[i].x, 1) + ", " +
         jsonNumber(c.corners[i].y, 1) + "]";
  return s + "]}";
}

}  // namespace

int runSheet(int argc, char** argv, int first) {
  Args a(argc, argv, first);
  std::string out, codes_s, versions_s, images_s, module_s, seed_s, jpeg_s, level_s, bend_s;
  bool flat = false;
  while (!a.done() && a.error.empty()) {
    if (a.option("--out", &out) || a.option("--codes", &codes_s) ||
        a.option("--versions", &versions_s) || a.option("--images", &images_s) ||
        a.option("--module-px", &module_s) || a.option("--seed", &seed_s) ||
        a.option("--jpeg", &jpeg_s) || a.option("--level", &level_s) || a.option("--bend", &bend_s))
      continue;
    if (a.flag("--flat", flat)) continue;
    a.error = "unknown argument " + a.peek();
  }
  dev::SheetOptions o;
  int images = 20, seed = 1;
  if (a.error.empty() && out.empty()) a.error = "--out DIR is required";
  if (a.error.empty() && !codes_s.empty() && !parseInt(codes_s, 1, 400, o.codes))
    a.error = "--codes takes a whole number from 1 to 400";
  if (a.error.empty() && !versions_s.empty() &&
      !parseVersions(versions_s, o.version_min, o.version_max))
    a.error = "--versions takes A-B with 1 <= A <= B <= 40";
  if (a.error.empty() && !images_s.empty() && !parseInt(images_s, 1, 10000, images))
    a.error = "--images takes a whole number from 1 to 10000";
  if (a.error.empty() && !module_s.empty() && !parseDouble(module_s, 1, 16, o.module_px))
    a.error = "--module-px takes a number from 1 to 16";
  if (a.error.empty() && !seed_s.empty() && !parseInt(seed_s, 0, 1000000000, seed))
    a.error = "--seed takes a whole number";
  if (a.error.empty() && !jpeg_s.empty() && !parseInt(jpeg_s, 1, 100, o.jpeg_quality))
    a.error = "--jpeg takes a quality from 1 to 100";
  double bend_pct = 3;
  if (a.error.empty() && !bend_s.empty() && !parseDouble(bend_s, 0, 20, bend_pct))
    a.error = "--bend takes a share of the page's height from 0 to 20 (%)";
  o.max_bend = bend_pct / 100;
  if (a.error.empty() && !level_s.empty()) {
    const std::string levels = "LMQH";
    if (level_s.size() != 1 || levels.find(level_s[0]) == std::string::npos)
      a.error = "--level takes L, M, Q or H";
    else
      o.level = static_cast<qr::EcLevel>(levels.find(level_s[0]));
  }
  if (!a.error.empty()) {
    std::cerr << "waymark-cli sheet: " << a.error << "\n";
    return kExitUsage;
  }
  o.seed = static_cast<uint64_t>(seed);
  o.photograph = !flat;
  struct stat st_out;
  if (::stat((out + "/manifest.jsonl").c_str(), &st_out) == 0) {
    // Its old images would stay beside the new ones, and a later bench would not know them.
    std::cerr << "waymark-cli sheet: " << out << " holds a corpus already; give a new folder\n";
    return kExitUsage;
  }
  ::mkdir(out.c_str(), 0755);
  std::ofstream jsonl(out + "/manifest.jsonl");
  if (!jsonl) {
    std::cerr << "waymark-cli sheet: cannot write into " << out << "\n";
    return kExitSomeFailed;
  }
  int total = 0;
  for (int i = 0; i < images; ++i) {
    dev::Sheet sheet;
    const Status st = dev::makeSheet(o, i, sheet);
    if (!st) {
      std::cerr << "waymark-cli sheet: " << st.text() << "\n";
      return kExitUsage;
    }
    char name[64];
    std::snprintf(name, sizeof name, "sheet-%03d", i);
    const std::string image = std::string(name) + "." + sheet.extension,
                      txt = std::string(name) + ".txt";
    std::string texts, rows;
    for (const dev::SheetCode& c : sheet.codes) {
      texts += c.text + "\n";
      rows += std::string(rows.empty() ? "" : ", ") + codeJson(c);
    }
    if (!writeFile(out + "/" + image, sheet.encoded.data(), sheet.encoded.size()) ||
        !writeFile(out + "/" + txt, texts.data(), texts.size())) {
      std::cerr << "waymark-cli sheet: cannot write " << out << "/" << image << "\n";
      return kExitSomeFailed;
    }
    jsonl << "{\"image\": " << jsonString(image) << ", \"codes\": [" << rows << "]}\n";
    std::printf("%s: %dx%d, %zu codes, %s\n", image.c_str(), sheet.image.cols, sheet.image.rows,
                sheet.codes.size(), sheet.effects.c_str());
    total += static_cast<int>(sheet.codes.size());
  }
  if (!jsonl.flush()) {
    std::cerr << "waymark-cli sheet: cannot write the manifest in " << out << "\n";
    return kExitSomeFailed;
  }
  std::printf("%d images, %d codes, versions %d-%d, level %c: %s/manifest.jsonl\n", images, total,
              o.version_min, o.version_max, "LMQH"[static_cast<int>(o.level)], out.c_str());
  return kExitOk;
}

}  // namespace waymark::cli
