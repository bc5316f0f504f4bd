#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <set>

#include "common/json.h"
#include "common/parse.h"
#include "loc/pose_filter.h"
#include "loc/pose_from_codes.h"
#include "map/costmap.h"
#include "map/occupancy_grid.h"
#include "marker/pink_border.h"
#include "plan/dijkstra.h"
#include "plan/dwa.h"
#include "servo/mission.h"
#include "servo/visual_servo.h"
#include "vision/pipeline_profile.h"

namespace waymark {
namespace {

TEST(Json, EscapesControlsQuotesAndInvalidUtf8) {
  EXPECT_EQ(jsonString("a\"b\\c\n\x01"), "\"a\\\"b\\\\c\\u000a\\u0001\"");
  EXPECT_EQ(jsonString("\xC3\xA9"), "\"\xC3\xA9\"");
  EXPECT_EQ(jsonString("\xFF"
                       "x"),
            "\"\\ufffdx\"");
  EXPECT_EQ(jsonString("\xE2\x82"), "\"\\ufffd\\ufffd\"");  // truncated sequence
  EXPECT_EQ(jsonNumber(0.41), "0.41");
  EXPECT_EQ(jsonNumber(2.0), "2");
  EXPECT_EQ(jsonNumber(1.0 / 0.0), "null");
}

TEST(Params, EveryDefaultLiesInItsRangeAndKeysAreUnique) {
  const vision::QrPipelineParams defaults, paper = vision::paperParams();
  std::set<std::string> keys;
  for (const auto& row : vision::pipelineParamTable().rows()) {
    const ParamInfo& i = row.spec.info;
    EXPECT_TRUE(keys.insert(row.group + "." + i.key).second) << "duplicate " << i.key;
    for (const auto* p : {&defaults, &paper}) {
      const double v = row.spec.get(*p);
      EXPECT_GE(v, i.min) << row.group << "." << i.key;
      EXPECT_LE(v, i.max) << row.group << "." << i.key;
    }
    EXPECT_FALSE(i.doc.empty()) << i.key;
    EXPECT_FALSE(i.label.empty()) << i.key;
    if (i.unit == "enum") {
      EXPECT_EQ(static_cast<double>(i.choices.size()), i.max - i.min + 1);
    }
  }
  EXPECT_GT(keys.size(), 20u);
}

// Every row of a table: its default inside its range, a label and a doc, a unique key, choices
// for an enum, and a value set at either end of the range read back.
template <class P>
void checkTable(const ParamGroup<P>& g, std::set<std::string>& keys) {
  const P defaults{};
  EXPECT_FALSE(g.specs.empty()) << g.key;
  for (const auto& s : g.specs) {
    const ParamInfo& i = s.info;
    EXPECT_TRUE(keys.insert(g.key + "." + i.key).second) << "duplicate " << g.key << "." << i.key;
    const double v = s.get(defaults);
    EXPECT_GE(v, i.min) << g.key << "." << i.key;
    EXPECT_LE(v, i.max) << g.key << "." << i.key;
    EXPECT_LT(i.min, i.max) << g.key << "." << i.key;
    EXPECT_FALSE(i.doc.empty()) << g.key << "." << i.key;
    EXPECT_FALSE(i.label.empty()) << g.key << "." << i.key;
    if (i.unit == "enum") {
      EXPECT_EQ(static_cast<double>(i.choices.size()), i.max - i.min + 1) << i.key;
    }
    for (double end : {i.min, i.max}) {
      P p = defaults;
      const double want = clampToSpec(i, end);
      s.set(p, want);
      EXPECT_DOUBLE_EQ(s.get(p), want) << g.key << "." << i.key;
    }
  }
}

TEST(Params, EveryOtherTableKeepsItsDefaultsInRangeAndRoundTrips) {
  std::set<std::string> keys;
  checkTable(loc::poseParamGroup(), keys);
  checkTable(loc::poseFilterParamGroup(), keys);
  checkTable(map::gridParamGroup(), keys);
  checkTable(map::costmapParamGroup(), keys);
  checkTable(plan::plannerParamGroup(), keys);
  checkTable(plan::dwaParamGroup(), keys);
  checkTable(marker::markerParamGroup(), keys);
  checkTable(servo::servoParamGroup(), keys);
  checkTable(servo::missionParamGroup(), keys);
}

TEST(Params, SetThenGetRoundTripsThroughTheTable) {
  vision::QrPipelineParams p;
  for (const auto& row : vision::pipelineParamTable().rows()) {
    const double v = clampToSpec(row.spec.info, row.spec.info.max);
    row.spec.set(p, v);
    EXPECT_DOUBLE_EQ(row.spec.get(p), v) << row.spec.info.key;
  }
}

// Every row set to the far end of its range, through the bound rows (the one route a parameter
// takes), so a profile that came back holds values no default does.
void setEveryRowToItsMax(const std::vector<ParamRow>& rows) {
  for (const ParamRow& r : rows) r.set(clampToSpec(r.info, r.info.max));
}

TEST(ParamProfile, ATableRoundTripsThroughYamlAndThroughJsonThatPythonReads) {
  vision::QrPipelineParams far;
  const auto rows = vision::pipelineParamTable().bind(far);
  setEveryRowToItsMax(rows);
  for (const std::string ext : {".yaml", ".json"}) {
    const std::string path = testing::TempDir() + "/far.profile" + ext;
    ASSERT_TRUE(vision::saveProfile(path, far)) << ext;
    vision::QrPipelineParams back;
    const Status st = vision::loadProfile(path, back);
    ASSERT_TRUE(st) << st.text();
    vision::QrPipelineParams probe = back;
    const auto back_rows = vision::pipelineParamTable().bind(probe);
    for (size_t i = 0; i < rows.size(); ++i)
      EXPECT_DOUBLE_EQ(back_rows[i].get(), rows[i].get()) << ext << " " << rows[i].key();
  }
  // The JSON file is JSON to a reader that is not ours: Python's json module, which takes no
  // YAML, counts the rows and reads one value back.
  const std::string json = testing::TempDir() + "/far.profile.json";
  const std::string cmd =
      "python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); "
      "print(d[\"format\"], sum(len(v) for v in d.values() if isinstance(v, dict)), "
      "d[\"binarize\"][\"block_px\"])' " +
      json;
  FILE* p = popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  char out[256] = {};
  const size_t n = fread(out, 1, sizeof out - 1, p);
  ASSERT_EQ(pclose(p), 0) << out;
  EXPECT_EQ(std::string(out, n), "waymark-tuning-profile " + std::to_string(rows.size()) + " " +
                                     std::to_string(far.binarize.block_px) + "\n");
}

TEST(ParamProfile, AFileWithOneBadValueSetsNothing) {
  const std::string path = testing::TempDir() + "/half.profile.yaml";
  {
    std::ofstream f(path);
    f << "format: waymark-tuning-profile\nversion: 1\nbinarize:\n  block_px: 12\n"
         "sampling:\n  nope: 3\n";
  }
  vision::QrPipelineParams p;
  const int before = p.binarize.block_px;
  const Status st = vision::loadProfile(path, p);
  ASSERT_FALSE(st);
  EXPECT_EQ(st.text(), path + ":6:9: sampling.nope: unknown parameter");
  EXPECT_EQ(p.binarize.block_px, before);  // the good value before the bad one was not set
}

TEST(ParamProfile, AnEnumMayBeWrittenByItsChoicesName) {
  const std::string path = testing::TempDir() + "/named.profile.yaml";
  {
    std::ofstream f(path);
    f << "format: waymark-tuning-profile\nversion: 1\nbinarize:\n  method: otsu\n";
  }
  vision::QrPipelineParams p;
  const Status st = vision::loadProfile(path, p);
  ASSERT_TRUE(st) << st.text();
  EXPECT_EQ(p.binarize.method, vision::ThresholdMethod::kOtsu);
  {
    std::ofstream f(path);
    f << "format: waymark-tuning-profile\nversion: 1\nbinarize:\n  method: warm\n";
  }
  EXPECT_FALSE(vision::loadProfile(path, p));
}

}  // namespace
}  // namespace waymark

// --- Strict readers of command-line values (common/parse.h) ---

TEST(Parse, HostPortTakesHostAndPortOrABarePortThatKeepsTheDefaultHost) {
  std::string host;
  uint16_t port = 0;
  EXPECT_TRUE(waymark::parseHostPort("127.0.0.1:18301", host, port));
  EXPECT_EQ(host, "127.0.0.1");
  EXPECT_EQ(port, 18301);
  EXPECT_TRUE(waymark::parseHostPort("[::1]:8765", host, port));
  EXPECT_EQ(host, "::1");
  EXPECT_EQ(port, 8765);
  std::string none;
  EXPECT_TRUE(waymark::parseHostPort("18301", none, port));
  EXPECT_EQ(none, "") << "a bare port names no host";
  std::string dflt = "0.0.0.0";
  EXPECT_TRUE(waymark::parseHostPort("18301", dflt, port));
  EXPECT_EQ(dflt, "0.0.0.0");
  for (const char* bad :
       {"127.0.0.1:", "127.0.0.1:99999", "127.0.0.1:12ab", ":80", "::1:80", "[::1]80", "host:-1"}) {
    std::string h = "x";
    EXPECT_FALSE(waymark::parseHostPort(bad, h, port)) << bad;
  }
}

TEST(Parse, NumbersAreWholeFiniteAndInRange) {
  double d = 0;
  int i = 0;
  uint64_t b = 0;
  EXPECT_TRUE(waymark::parseDouble("1e-3", 0, 1, d));
  EXPECT_DOUBLE_EQ(d, 1e-3);
  for (const char* bad : {"", "1e-3x", "nan", "inf", "2", "-0.5", " 0.5"})
    EXPECT_FALSE(waymark::parseDouble(bad, 0, 1, d)) << bad;
  EXPECT_TRUE(waymark::parseInt("42", 0, 100, i));
  EXPECT_FALSE(waymark::parseInt("42.0", 0, 100, i));
  EXPECT_TRUE(waymark::parseBytes("16M", 1, 1ull << 40, b));
  EXPECT_EQ(b, 16ull << 20);
  EXPECT_TRUE(waymark::parseBytes("4096", 1, 1ull << 40, b));
  EXPECT_EQ(b, 4096u);
  for (const char* bad : {"16MB", "-1", "M", "1.5M", "99999999999G"})
    EXPECT_FALSE(waymark::parseBytes(bad, 1, 1ull << 40, b)) << bad;
}
