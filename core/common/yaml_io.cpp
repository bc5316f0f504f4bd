#include "common/yaml_io.h"

#include <opencv2/core.hpp>

#include <fstream>
#include <sstream>

namespace waymark {

Status openStructuredFile(const std::string& path, cv::FileStorage& fs) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return {StatusCode::kNotFound, "cannot open file", path};
  std::stringstream ss;
  ss << f.rdbuf();
  std::string text = ss.str();
  if (text.size() > 64 * 1024 * 1024) return {StatusCode::kTooLarge, "file too large", path};
  if (text.empty()) return {StatusCode::kCorrupt, "file is empty", path};
  size_t first = text.find_first_not_of(" \t\r\n");
  const bool json = first != std::string::npos && (text[first] == '{' || text[first] == '[');
  if (!json && text.rfind("%YAML", 0) != 0) text = "%YAML:1.0\n" + text;
  try {
    if (!fs.open(text, cv::FileStorage::READ | cv::FileStorage::MEMORY |
                           (json ? cv::FileStorage::FORMAT_JSON : cv::FileStorage::FORMAT_YAML)))
      return {StatusCode::kCorrupt, "not a readable YAML/JSON file", path};
  } catch (const cv::Exception& e) {
    return {StatusCode::kCorrupt, std::string("parse error: ") + e.err, path};
  } catch (const std::exception& e) {
    // OpenCV's YAML parser also throws the standard library's errors (std::length_error on
    // some malformed flow mappings): a bad file, never a crash.
    return {StatusCode::kCorrupt, std::string("parse error: ") + e.what(), path};
  }
  return Status::ok();
}

bool readNumbers(const cv::FileNode& node, std::vector<double>& out) {
  out.clear();
  if (node.empty()) return false;
  cv::FileNode seq = node.isMap() ? node["data"] : node;
  if (!seq.isSeq()) return false;
  for (const auto& v : seq) {
    if (!v.isReal() && !v.isInt()) return false;
    out.push_back(static_cast<double>(v));
  }
  return true;
}

}  // namespace waymark
