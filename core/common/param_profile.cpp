#include "common/param_profile.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/json.h"
#include "common/yaml_io.h"

namespace waymark {
namespace {

constexpr const char* kFormat = "waymark-tuning-profile";

std::string yamlText(const std::vector<ParamRow>& rows) {
  YAML::Emitter out;
  out.SetDoublePrecision(10);
  out << YAML::BeginMap << YAML::Key << "format" << YAML::Value << kFormat;
  out << YAML::Key << "version" << YAML::Value << kProfileFormatVersion;
  std::string open_group;
  for (const ParamRow& row : rows) {
    if (row.group != open_group) {
      if (!open_group.empty()) out << YAML::EndMap;
      out << YAML::Key << row.group << YAML::Value << YAML::BeginMap;
      open_group = row.group;
    }
    out << YAML::Key << row.info.key << YAML::Value << row.get();
  }
  if (!open_group.empty()) out << YAML::EndMap;
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

std::string jsonText(const std::vector<ParamRow>& rows) {
  std::ostringstream out;
  out << "{\n  \"format\": " << jsonString(kFormat)
      << ",\n  \"version\": " << kProfileFormatVersion;
  std::string open_group;
  for (const ParamRow& row : rows) {
    const bool first = row.group != open_group;
    if (first) {
      if (!open_group.empty()) out << "\n  }";
      out << ",\n  " << jsonString(row.group) << ": {";
      open_group = row.group;
    }
    out << (first ? "\n    " : ",\n    ") << jsonString(row.info.key) << ": "
        << jsonNumber(row.get(), 10);
  }
  if (!open_group.empty()) out << "\n  }";
  out << "\n}\n";
  return out.str();
}

bool hasGroup(const std::vector<ParamRow>& rows, const std::string& group) {
  for (const ParamRow& r : rows)
    if (r.group == group) return true;
  return false;
}

std::string groupNames(const std::vector<ParamRow>& rows) {
  std::string out;
  for (size_t i = 0; i < rows.size(); ++i)
    if (i == 0 || rows[i].group != rows[i - 1].group)
      out += (out.empty() ? "" : ", ") + rows[i].group;
  return out;
}

/// An enum row's value may be written as its choice's name ("adaptive") as well as its number.
bool choiceIndex(const ParamInfo& info, const std::string& text, double& out) {
  if (info.unit != "enum") return false;
  for (size_t i = 0; i < info.choices.size(); ++i)
    if (info.choices[i] == text) {
      out = info.min + static_cast<double>(i);
      return true;
    }
  return false;
}

}  // namespace

Status saveParamProfile(const std::string& path, const std::vector<ParamRow>& rows) {
  const std::string text =
      std::filesystem::path(path).extension() == ".json" ? jsonText(rows) : yamlText(rows);
  std::ofstream f(path);
  if (!f) return {StatusCode::kIoError, "cannot write", path};
  f << text;
  f.close();
  return f ? Status::ok() : Status{StatusCode::kIoError, "write failed", path};
}

Status loadParamProfile(const std::string& path, const std::vector<ParamRow>& rows) {
  YamlFile f;
  Status st = YamlFile::load(path, f);
  if (!st) return st;
  if (!(st = f.expectFormat(kFormat, kProfileFormatVersion, "Waymark tuning profile"))) return st;
  std::vector<std::pair<const ParamRow*, double>> values;
  for (const std::string& group_name : f.root().keys()) {
    if (group_name == "format" || group_name == "version") continue;
    const YamlNode g = f[group_name];
    if (!g.isMap()) return g.fail("expected a group of parameters");
    if (!hasGroup(rows, group_name))
      return g.fail("no such group here (this profile's groups are " + groupNames(rows) +
                    "): a profile of another panel?");
    for (const std::string& key : g.keys()) {
      const ParamRow* row = nullptr;
      for (const ParamRow& r : rows)
        if (r.group == group_name && r.info.key == key) row = &r;
      const YamlNode v = g[key];
      if (!row) return v.fail("unknown parameter");
      double x = 0;
      if (!choiceIndex(row->info, v.text(), x)) x = v.number();
      if (!(st = f.status())) return st;
      if (x < row->info.min || x > row->info.max)
        return v.fail("expected a value from " + jsonNumber(row->info.min, 6) + " to " +
                          jsonNumber(row->info.max, 6) + ", found " + v.text(),
                      StatusCode::kInvalidArgument);
      values.emplace_back(row, x);
    }
  }
  // As written: a value inside its range is taken whole (a start-up value off a row's step, saved
  // and loaded again, comes back the same).
  for (const auto& [row, x] : values) row->set(x);
  return Status::ok();
}

}  // namespace waymark
