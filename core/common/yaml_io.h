// Reading the YAML files a lab hands Waymark (ROS camera_info, map_server maps, worlds, landmark
// maps, tuning profiles) with yaml-cpp, the YAML 1.2 parser the ROS tools use for the same files.
// Every error names the place: "file:line:column: key: what was expected".
//
// Reading is by an error-collecting walk: a YamlNode reads a value or falls back to a default, and
// the first value of the wrong kind is kept as the file's error. A reader walks the whole file,
// then asks status() once; a file with any bad value is refused whole.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "common/status.h"

namespace waymark {

class YamlFile;

/// One node of a loaded file, with its key path (for messages) and its place in the file.
class YamlNode {
 public:
  YamlNode() = default;

  bool present() const { return node_.IsDefined() && !node_.IsNull(); }
  // (yaml-cpp throws on asking an absent node its type: present() comes first, always.)
  bool isMap() const { return present() && node_.IsMap(); }
  bool isList() const { return present() && node_.IsSequence(); }

  /// The value under `key`; absent keys give a node that is not present().
  YamlNode operator[](const std::string& key) const;
  /// The keys of a map, in file order (empty if this is not a map).
  std::vector<std::string> keys() const;
  /// The items of a list. A present node that is not a list is an error; absent gives none.
  std::vector<YamlNode> items() const;

  /// A number; `def` when absent. Wrong kind → error, returns def.
  double number(double def) const;
  /// A number that must be there.
  double number() const;
  /// An integer in [min, max]; `def` when absent.
  long integer(long def, long min, long max) const;
  long integer(long min, long max) const;  // required
  /// A string scalar; `def` when absent.
  std::string text(const std::string& def = {}) const;
  std::string requiredText() const;
  /// true/false (also yes/no, on/off, 1/0); `def` when absent.
  bool flag(bool def) const;
  /// A list of numbers, `[a, b, ...]` or a matrix map `{rows, cols, data: [...]}` (ROS
  /// camera_info, OpenCV's !!opencv-matrix). Its length must lie in [min_count, max_count];
  /// absent gives an empty list (and no error).
  std::vector<double> numbers(size_t min_count, size_t max_count) const;
  /// Like numbers(), but absence is an error too.
  std::vector<double> requiredNumbers(size_t min_count, size_t max_count) const;

  /// Records "file:line:col: key: what" as the file's error (the first one wins); returns it.
  Status fail(const std::string& what, StatusCode code = StatusCode::kCorrupt) const;
  /// fail() where the caller goes on with a default: the file's error holds it.
  void record(const std::string& what, StatusCode code = StatusCode::kCorrupt) const {
    static_cast<void>(fail(what, code));
  }
  /// "file:line:column" of this node (of its parent's key, when absent).
  std::string where() const;
  /// The key path, such as "ceiling.grid.rows" or "landmarks[3].id".
  const std::string& key() const { return key_; }

 private:
  friend class YamlFile;
  struct Context;
  YamlNode(std::shared_ptr<Context> ctx, YAML::Node node, std::string key, YAML::Mark mark)
      : ctx_(std::move(ctx)), node_(std::move(node)), key_(std::move(key)), mark_(mark) {}
  bool scalarNumber(double& out) const;

  std::shared_ptr<Context> ctx_;
  YAML::Node node_;
  std::string key_;
  YAML::Mark mark_;  // where the node is, or where its parent is when the node is absent
};

/// A loaded file: its root and the first error met while reading it.
class YamlFile {
 public:
  /// Parses `path` (YAML 1.2, so JSON too; an OpenCV "%YAML:1.0" first line is accepted).
  /// A syntax error is "file:line:column: message". Never throws.
  static Status load(const std::string& path, YamlFile& out);
  /// Parses text already in memory; `name` stands for the file in messages.
  static Status parse(const std::string& text, const std::string& name, YamlFile& out);

  YamlNode root() const { return root_; }
  YamlNode operator[](const std::string& key) const { return root_[key]; }
  /// The first error recorded by any node of this file, or ok.
  Status status() const;
  const std::string& path() const;
  /// Checks a Waymark file's `format:` and `version:` keys; `what` names the kind of file.
  Status expectFormat(const std::string& format, long version, const std::string& what) const;

 private:
  YamlNode root_;
};

/// A path named in a file, taken relative to that file's folder unless absolute.
std::string pathBesideFile(const std::string& file, const std::string& named);

}  // namespace waymark
