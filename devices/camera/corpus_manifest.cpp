#include "camera/corpus_manifest.h"

#include <fstream>
#include <sstream>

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

}  // namespace

Status readCorpusManifest(const std::string& dir, std::vector<CorpusItem>& items) {
  items.clear();
  const std::string path = dir + "/manifest.tsv";
  std::ifstream f(path);
  if (!f) return {StatusCode::kNotFound, "no manifest.tsv in the corpus folder", dir};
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
    if (cn >= 0 && cn < static_cast<int>(c.size()) && !c[cn].empty())
      it.n_codes = std::max(1, std::atoi(c[cn].c_str()));
    it.substring = cm >= 0 && cm < static_cast<int>(c.size()) && c[cm] == "substring";
    items.push_back(std::move(it));
  }
  return Status::ok();
}

bool corpusMatch(const CorpusItem& item, const std::string& text) {
  // The expected files' trailing CR/LF is trimmed, so the decoded text's is too.
  std::string t = text;
  while (!t.empty() && (t.back() == '\n' || t.back() == '\r')) t.pop_back();
  if (item.substring) return !t.empty() && item.expected_text.find(t) != std::string::npos;
  return t == item.expected_text;
}

}  // namespace waymark::dev
