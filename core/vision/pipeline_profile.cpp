#include "vision/pipeline_profile.h"

#include <fstream>

#include "common/json.h"
#include "common/yaml_io.h"

namespace waymark::vision {
namespace {

template <class Sub>
void addGroup(std::vector<PipelineParamRow>& rows, const ParamGroup<Sub>& g,
              Sub QrPipelineParams::*member) {
  for (const ParamSpec<Sub>& s : g.specs) {
    ParamSpec<QrPipelineParams> spec;
    spec.info = s.info;
    auto get = s.get;
    auto set = s.set;
    spec.get = [get, member](const QrPipelineParams& p) { return get(p.*member); };
    spec.set = [set, member](QrPipelineParams& p, double v) { set(p.*member, v); };
    rows.push_back({g.key, g.title, std::move(spec)});
  }
}

}  // namespace

const std::vector<PipelineParamRow>& pipelineParamTable() {
  static const std::vector<PipelineParamRow> rows = [] {
    std::vector<PipelineParamRow> r;
    addGroup(r, binarizeParamGroup(), &QrPipelineParams::binarize);
    addGroup(r, finderScanParamGroup(), &QrPipelineParams::finder);
    addGroup(r, postureParamGroup(), &QrPipelineParams::posture);
    addGroup(r, edgeParamGroup(), &QrPipelineParams::edges);
    addGroup(r, correctionParamGroup(), &QrPipelineParams::correction);
    addGroup(r, revisionParamGroup(), &QrPipelineParams::revision);
    addGroup(r, samplingParamGroup(), &QrPipelineParams::sampling);
    addGroup(r, retryParamGroup(), &QrPipelineParams::retry);
    return r;
  }();
  return rows;
}

Status saveProfile(const std::string& path, const QrPipelineParams& params) {
  YAML::Emitter out;
  out.SetDoublePrecision(10);
  out << YAML::BeginMap << YAML::Key << "format" << YAML::Value << "waymark-tuning-profile";
  out << YAML::Key << "version" << YAML::Value << kProfileFormatVersion;
  std::string open_group;
  for (const PipelineParamRow& row : pipelineParamTable()) {
    if (row.group != open_group) {
      if (!open_group.empty()) out << YAML::EndMap;
      out << YAML::Key << row.group << YAML::Value << YAML::BeginMap;
      open_group = row.group;
    }
    out << YAML::Key << row.spec.info.key << YAML::Value << row.spec.get(params);
  }
  if (!open_group.empty()) out << YAML::EndMap;
  out << YAML::EndMap;
  std::ofstream f(path);
  if (!f) return {StatusCode::kIoError, "cannot write", path};
  f << out.c_str() << "\n";
  f.close();
  return f ? Status::ok() : Status{StatusCode::kIoError, "write failed", path};
}

Status loadProfile(const std::string& path, QrPipelineParams& params) {
  YamlFile f;
  Status st = YamlFile::load(path, f);
  if (!st) return st;
  if (!(st = f.expectFormat("waymark-tuning-profile", kProfileFormatVersion,
                            "Waymark tuning profile")))
    return st;
  QrPipelineParams p = params;
  for (const std::string& group_name : f.root().keys()) {
    if (group_name == "format" || group_name == "version") continue;
    const YamlNode g = f[group_name];
    if (!g.isMap()) return g.fail("expected a group of parameters");
    for (const std::string& key : g.keys()) {
      const PipelineParamRow* row = nullptr;
      for (const PipelineParamRow& r : pipelineParamTable())
        if (r.group == group_name && r.spec.info.key == key) row = &r;
      const YamlNode v = g[key];
      if (!row) return v.fail("unknown parameter");
      const double x = v.number();
      if (!(st = f.status())) return st;
      if (x < row->spec.info.min || x > row->spec.info.max)
        return v.fail("expected a value from " + jsonNumber(row->spec.info.min, 6) + " to " +
                          jsonNumber(row->spec.info.max, 6) + ", found " + v.text(),
                      StatusCode::kInvalidArgument);
      row->spec.set(p, x);
    }
  }
  params = p;
  return Status::ok();
}

}  // namespace waymark::vision
