#include "camera/corpus_manifest.h"

#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "common/parse.h"

namespace waymark::dev {
namespace {

std::vector<std::string> splitTabs(const std::string& line) {
  std::vector<std::string> f;
  std::string cur;
  for (char c : line) {
    if (c == '\t') {
      f.push_back(cur);
      cur.clear();
    } else if (c != '\r') {
      cur += c;
    }
  }
  f.push_back(cur);
  return f;
}

std::vector<std::string> splitLines(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string line;
  while (std::getline(ss, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (!line.empty()) out.push_back(line);
  }
  return out;
}

// The texts of one image's codes from its expected file (see the header). `n_given`: the row
// had an n_codes. A file of several lines whose count n_codes contradicts is refused: which of
// the two is meant cannot be told.
Status setTexts(CorpusItem& it, bool lines, bool n_given, const std::string& where) {
  const std::vector<std::string> l = splitLines(it.expected_text);
  const int n = static_cast<int>(l.size());
  if ((lines && n_given && n != it.n_codes) ||
      (!lines && !it.substring && it.n_codes > 1 && n > 1 && n != it.n_codes))
    return {StatusCode::kCorrupt,
            "n_codes says " + std::to_string(it.n_codes) + " but the expected file has " +
                std::to_string(n) + " lines (one code's text a line): make them agree",
            where};
  if (!it.substring && n > 1 && (lines || n == it.n_codes)) {
    it.texts = l;
    it.n_codes = n;
  } else {
    it.texts.assign(static_cast<size_t>(it.n_codes), it.expected_text);
  }
  return Status::ok();
}

// One row of manifest.jsonl.
Status jsonRow(const std::string& dir, const std::string& line, const std::string& where,
               CorpusItem& it) {
  const nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
  if (j.is_discarded() || !j.is_object() || !j.contains("image") || !j["image"].is_string() ||
      !j.contains("codes") || !j["codes"].is_array())
    return {StatusCode::kCorrupt, "not an object with \"image\" and \"codes\"", where};
  it.image_name = j["image"].get<std::string>();
  it.image_path = dir + "/" + it.image_name;
  for (const auto& c : j["codes"]) {
    if (c.is_string()) {
      it.texts.push_back(c.get<std::string>());
      continue;
    }
    if (!c.is_object() || !c.contains("text") || !c["text"].is_string())
      return {StatusCode::kCorrupt, "a code without a \"text\" string", where};
    it.texts.push_back(c["text"].get<std::string>());
    if (!c.contains("corners")) continue;
    const auto& k = c["corners"];
    if (!k.is_array() || k.size() != 4)
      return {StatusCode::kCorrupt, "\"corners\" must be four [x, y] points", where};
    std::array<cv::Point2f, 4> q;
    for (size_t i = 0; i < 4; ++i) {
      if (!k[i].is_array() || k[i].size() != 2 || !k[i][0].is_number() || !k[i][1].is_number())
        return {StatusCode::kCorrupt, "\"corners\" must be four [x, y] points", where};
      q[i] = {k[i][0].get<float>(), k[i][1].get<float>()};
    }
    it.corners.push_back(q);
  }
  if (!it.corners.empty() && it.corners.size() != it.texts.size())
    return {StatusCode::kCorrupt, "corners for some codes and not others", where};
  it.n_codes = static_cast<int>(it.texts.size());
  it.expected_text = it.texts.empty() ? "" : it.texts[0];
  return Status::ok();
}

Status readJsonManifest(const std::string& dir, std::vector<CorpusItem>& items) {
  const std::string path = dir + "/manifest.jsonl";
  std::ifstream f(path);
  if (!f)
    return {StatusCode::kNotFound, "no manifest.tsv or manifest.jsonl in the corpus folder", dir};
  std::string line;
  for (int row = 1; std::getline(f, line); ++row) {
    if (line.empty()) continue;
    CorpusItem it;
    const Status st = jsonRow(dir, line, path + ":" + std::to_string(row), it);
    if (!st) return st;
    items.push_back(std::move(it));
  }
  return Status::ok();
}

bool insideQuad(const std::array<cv::Point2f, 4>& q, cv::Point2f p) {
  std::vector<cv::Point2f> poly(q.begin(), q.end());
  return cv::pointPolygonTest(poly, p, false) >= 0;
}

}  // namespace

Status readCorpusManifest(const std::string& dir, std::vector<CorpusItem>& items) {
  items.clear();
  const std::string path = dir + "/manifest.tsv";
  std::ifstream f(path);
  if (!f) return readJsonManifest(dir, items);
  std::string line;
  std::getline(f, line);
  const std::vector<std::string> head = splitTabs(line);
  int ci = -1, ce = -1, cn = -1, cm = -1;
  for (int i = 0; i < static_cast<int>(head.size()); ++i) {
    if (head[i] == "image") ci = i;
    if (head[i] == "expected") ce = i;
    if (head[i] == "n_codes") cn = i;
    if (head[i] == "match") cm = i;
  }
  if (ci < 0 || ce < 0)
    return {StatusCode::kCorrupt, "manifest lacks image/expected columns", path};
  int row = 1;
  while (std::getline(f, line)) {
    ++row;
    if (line.empty()) continue;
    const std::vector<std::string> c = splitTabs(line);
    if (static_cast<int>(c.size()) <= std::max(ci, ce))
      return {StatusCode::kCorrupt, "row " + std::to_string(row) + " has too few columns", path};
    CorpusItem it;
    it.image_name = c[ci];
    it.image_path = dir + "/" + c[ci];
    std::ifstream ef(dir + "/" + c[ce], std::ios::binary);
    if (!ef) return {StatusCode::kNotFound, "expected-text file missing: " + c[ce], path};
    std::stringstream ss;
    ss << ef.rdbuf();
    it.expected_text = ss.str();
    while (!it.expected_text.empty() &&
           (it.expected_text.back() == '\n' || it.expected_text.back() == '\r'))
      it.expected_text.pop_back();
    const std::string where = path + ":" + std::to_string(row);
    const bool n_given = cn >= 0 && cn < static_cast<int>(c.size()) && !c[cn].empty();
    if (n_given && !parseInt(c[cn], 1, 100000, it.n_codes))
      return {StatusCode::kCorrupt, "n_codes must be a whole number from 1, not '" + c[cn] + "'",
              where};
    const std::string match = cm >= 0 && cm < static_cast<int>(c.size()) ? c[cm] : "";
    if (!match.empty() && match != "exact" && match != "substring" && match != "lines")
      return {StatusCode::kCorrupt, "match must be exact, substring or lines, not '" + match + "'",
              where};
    it.substring = match == "substring";
    const Status st = setTexts(it, match == "lines", n_given, where);
    if (!st) return st;
    items.push_back(std::move(it));
  }
  return Status::ok();
}

namespace {

bool matches(const CorpusItem& item, const std::string& expected, const std::string& text) {
  // The expected files' trailing CR/LF is trimmed, so the decoded text's is too.
  std::string t = text;
  while (!t.empty() && (t.back() == '\n' || t.back() == '\r')) t.pop_back();
  if (item.substring) return !t.empty() && expected.find(t) != std::string::npos;
  return t == expected;
}

}  // namespace

bool corpusMatch(const CorpusItem& item, const std::string& text) {
  for (const std::string& e : item.texts)
    if (matches(item, e, text)) return true;
  return item.texts.empty() && matches(item, item.expected_text, text);
}

CodeScore scoreCodes(const CorpusItem& item, const std::vector<std::string>& texts,
                     const std::vector<std::array<cv::Point2f, 4>>& corners) {
  CodeScore s;
  std::vector<bool> taken(item.texts.size(), false);
  for (size_t d = 0; d < texts.size(); ++d) {
    bool known = false, matched = false;
    for (size_t e = 0; e < item.texts.size() && !matched; ++e) {
      if (!matches(item, item.texts[e], texts[d])) continue;
      known = true;
      if (!taken[e]) taken[e] = matched = true;
    }
    if (matched) {
      ++s.found;
      continue;
    }
    // A text that is no code's: a misread where a code is expected (or anywhere, when the
    // positions are not known), an extra elsewhere.
    bool on_code = item.corners.empty() || d >= corners.size();
    if (!on_code) {
      const auto& q = corners[d];
      const cv::Point2f centre = (q[0] + q[1] + q[2] + q[3]) * 0.25f;
      for (const auto& e : item.corners) on_code = on_code || insideQuad(e, centre);
    }
    if (known || !on_code) {
      ++s.extras;
    } else {
      ++s.misreads;
      s.misread.push_back(texts[d]);
    }
  }
  for (size_t e = 0; e < taken.size(); ++e)
    if (!taken[e]) s.missed.push_back(e);
  return s;
}

}  // namespace waymark::dev
