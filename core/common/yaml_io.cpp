#include "common/yaml_io.h"

#include <cmath>
#include <fstream>
#include <sstream>

namespace waymark {

struct YamlNode::Context {
  std::string path;
  Status first;  // the first error met while reading
};

namespace {

constexpr size_t kMaxYamlBytes = 64u * 1024 * 1024;

std::string place(const std::string& path, const YAML::Mark& m) {
  if (m.is_null()) return path;
  return path + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
}

YAML::Mark markOf(const YAML::Node& n, const YAML::Mark& fallback) {
  if (!n.IsDefined()) return fallback;
  const YAML::Mark m = n.Mark();
  return m.is_null() ? fallback : m;
}

std::string describe(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "nothing";
  if (n.IsMap()) return "a map";
  if (n.IsSequence()) return "a list";
  std::string s = n.Scalar();
  if (s.size() > 40) s = s.substr(0, 40) + "...";
  return "'" + s + "'";
}

}  // namespace

YamlNode YamlNode::operator[](const std::string& key) const {
  const std::string child_key = key_.empty() ? key : key_ + "." + key;
  if (!present()) return {ctx_, YAML::Node(YAML::NodeType::Undefined), child_key, mark_};
  if (!node_.IsMap()) {
    record("expected a map (with '" + key + "'), found " + describe(node_));
    return {ctx_, YAML::Node(YAML::NodeType::Undefined), child_key, mark_};
  }
  const YAML::Node child = node_[key];
  return {ctx_, child, child_key, markOf(child, mark_)};
}

std::vector<std::string> YamlNode::keys() const {
  std::vector<std::string> out;
  if (!node_.IsDefined() || !node_.IsMap()) return out;
  for (auto it = node_.begin(); it != node_.end(); ++it) out.push_back(it->first.Scalar());
  return out;
}

std::vector<YamlNode> YamlNode::items() const {
  std::vector<YamlNode> out;
  if (!present()) return out;
  if (!node_.IsSequence()) {
    record("expected a list, found " + describe(node_));
    return out;
  }
  size_t i = 0;
  for (auto it = node_.begin(); it != node_.end(); ++it, ++i)
    out.push_back({ctx_, *it, key_ + "[" + std::to_string(i) + "]", markOf(*it, mark_)});
  return out;
}

bool YamlNode::scalarNumber(double& out) const {
  if (!present() || !node_.IsScalar()) return false;
  return YAML::convert<double>::decode(node_, out);
}

double YamlNode::number(double def) const {
  if (!present()) return def;
  double v = 0;
  if (!scalarNumber(v) || !std::isfinite(v)) {
    record("expected a finite number, found " + describe(node_));
    return def;
  }
  return v;
}

double YamlNode::number() const {
  if (!present()) {
    record("missing (a number is needed)");
    return 0;
  }
  return number(0.0);
}

long YamlNode::integer(long def, long min, long max) const {
  if (!present()) return def;
  double v = 0;
  if (!scalarNumber(v) || !std::isfinite(v) || v != std::floor(v)) {
    record("expected a whole number, found " + describe(node_));
    return def;
  }
  if (v < static_cast<double>(min) || v > static_cast<double>(max)) {
    record("expected a whole number from " + std::to_string(min) + " to " + std::to_string(max) +
           ", found " + describe(node_));
    return def;
  }
  return static_cast<long>(v);
}

long YamlNode::integer(long min, long max) const {
  if (!present()) {
    record("missing (a whole number is needed)");
    return min;
  }
  return integer(min, min, max);
}

std::string YamlNode::text(const std::string& def) const {
  if (!present()) return def;
  if (!node_.IsScalar()) {
    record("expected text, found " + describe(node_));
    return def;
  }
  return node_.Scalar();
}

std::string YamlNode::requiredText() const {
  if (!present()) {
    record("missing (text is needed)");
    return {};
  }
  return text();
}

bool YamlNode::flag(bool def) const {
  if (!present()) return def;
  bool b = def;
  if (node_.IsScalar()) {
    if (YAML::convert<bool>::decode(node_, b)) return b;
    if (node_.Scalar() == "0") return false;
    if (node_.Scalar() == "1") return true;
  }
  record("expected true or false, found " + describe(node_));
  return def;
}

std::vector<double> YamlNode::numbers(size_t min_count, size_t max_count) const {
  std::vector<double> out;
  if (!present()) return out;
  // A matrix map: ROS camera_info's {rows, cols, data} and OpenCV's !!opencv-matrix.
  const YamlNode list = node_.IsMap() ? (*this)["data"] : *this;
  if (!list.isList()) {
    record(node_.IsMap() ? "expected a matrix with a 'data' list"
                         : "expected a list of numbers, found " + describe(node_));
    return {};
  }
  for (const YamlNode& item : list.items()) {
    double v = 0;
    if (!item.scalarNumber(v) || !std::isfinite(v)) {
      item.record("expected a finite number, found " + describe(item.node_));
      return {};
    }
    out.push_back(v);
  }
  if (out.size() < min_count || out.size() > max_count) {
    const std::string want = min_count == max_count
                                 ? std::to_string(min_count)
                                 : std::to_string(min_count) + " to " + std::to_string(max_count);
    record("expected " + want + " numbers, found " + std::to_string(out.size()));
    return {};
  }
  if (node_.IsMap()) {  // rows × cols, where given, must match the data
    const long rows = (*this)["rows"].integer(0, 0, 1 << 20);
    const long cols = (*this)["cols"].integer(0, 0, 1 << 20);
    if (rows > 0 && cols > 0 && static_cast<size_t>(rows * cols) != out.size()) {
      record("rows × cols is " + std::to_string(rows * cols) + " but data holds " +
             std::to_string(out.size()) + " numbers");
      return {};
    }
  }
  return out;
}

std::vector<double> YamlNode::requiredNumbers(size_t min_count, size_t max_count) const {
  if (!present()) {
    record("missing (a list of numbers is needed)");
    return {};
  }
  return numbers(min_count, max_count);
}

Status YamlNode::fail(const std::string& what, StatusCode code) const {
  Status st(code, key_.empty() ? what : key_ + ": " + what, where());
  if (ctx_ && ctx_->first.isOk()) ctx_->first = st;
  return st;
}

std::string YamlNode::where() const {
  return place(ctx_ ? ctx_->path : "", mark_);
}

Status YamlFile::parse(const std::string& text, const std::string& name, YamlFile& out) {
  std::string body = text;
  // OpenCV's FileStorage writes a non-standard "%YAML:1.0" directive; YAML 1.2 spells it
  // "%YAML 1.2". Files that Waymark (or OpenCV) saved before keep loading.
  if (body.rfind("%YAML:", 0) == 0) {
    const size_t eol = body.find('\n');
    body = eol == std::string::npos ? std::string() : "#" + body.substr(0, eol) + body.substr(eol);
  }
  auto ctx = std::make_shared<YamlNode::Context>();
  ctx->path = name;
  YAML::Node root;
  try {
    root = YAML::Load(body);
  } catch (const YAML::Exception& e) {
    return {StatusCode::kCorrupt, e.msg, place(name, e.mark)};
  } catch (const std::exception& e) {
    return {StatusCode::kCorrupt, std::string("cannot parse: ") + e.what(), name};
  }
  if (!root.IsDefined() || root.IsNull()) return {StatusCode::kCorrupt, "file is empty", name};
  if (!root.IsMap())
    return {StatusCode::kCorrupt, "expected a map of keys at the top, found " + describe(root),
            place(name, markOf(root, YAML::Mark::null_mark()))};
  out.root_ = YamlNode(ctx, root, "", markOf(root, YAML::Mark::null_mark()));
  return Status::ok();
}

Status YamlFile::load(const std::string& path, YamlFile& out) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return {StatusCode::kNotFound, "cannot open file", path};
  std::string text;
  f.seekg(0, std::ios::end);
  const std::streamoff size = f.tellg();
  if (size < 0) return {StatusCode::kIoError, "cannot read file", path};
  if (static_cast<size_t>(size) > kMaxYamlBytes)
    return {StatusCode::kTooLarge, "file too large", path};
  f.seekg(0);
  std::stringstream ss;
  ss << f.rdbuf();
  text = ss.str();
  if (text.find_first_not_of(" \t\r\n") == std::string::npos)
    return {StatusCode::kCorrupt, "file is empty", path};
  return parse(text, path, out);
}

Status YamlFile::status() const {
  return root_.ctx_ ? root_.ctx_->first : Status::ok();
}

const std::string& YamlFile::path() const {
  static const std::string none;
  return root_.ctx_ ? root_.ctx_->path : none;
}

Status YamlFile::expectFormat(const std::string& format, long version,
                              const std::string& what) const {
  if (root_["format"].text() != format)
    return root_["format"].fail("not a " + what + " (format: " + format + ")");
  const YamlNode v = root_["version"];
  if (v.integer(-1, -1000000, 1000000) != version)
    return v.fail(what + " format version " + v.text() + " is not supported (this is " +
                      std::to_string(version) + ")",
                  StatusCode::kUnsupported);
  return status();
}

std::string pathBesideFile(const std::string& file, const std::string& named) {
  if (named.empty() || named[0] == '/') return named;
  const size_t sl = file.rfind('/');
  return sl == std::string::npos ? named : file.substr(0, sl + 1) + named;
}

}  // namespace waymark
