#include "vision/pipeline_profile.h"

#include <opencv2/core/persistence.hpp>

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
  try {
    cv::FileStorage fs(path, cv::FileStorage::WRITE);
    if (!fs.isOpened()) return {StatusCode::kIoError, "cannot write " + path, "profile"};
    fs << "format" << "waymark-tuning-profile";
    fs << "version" << kProfileFormatVersion;
    std::string open_group;
    for (const PipelineParamRow& row : pipelineParamTable()) {
      if (row.group != open_group) {
        if (!open_group.empty()) fs << "}";
        fs << row.group << "{";
        open_group = row.group;
      }
      fs << row.spec.info.key << row.spec.get(params);
    }
    if (!open_group.empty()) fs << "}";
    fs.release();
  } catch (const cv::Exception& e) {
    return {StatusCode::kIoError, std::string("cannot write profile: ") + e.what(), path};
  }
  return Status::ok();
}

Status loadProfile(const std::string& path, QrPipelineParams& params) {
  QrPipelineParams p = params;
  try {
    cv::FileStorage fs;
    const Status opened = openStructuredFile(path, fs);
    if (!opened) return opened;
    if (static_cast<std::string>(fs["format"]) != "waymark-tuning-profile")
      return {StatusCode::kCorrupt, "not a Waymark tuning profile (format key missing)", path};
    const int version = static_cast<int>(fs["version"]);
    if (version != kProfileFormatVersion)
      return {StatusCode::kUnsupported,
              "profile format version " + std::to_string(version) + " is not supported", path};
    const cv::FileNode root = fs.root();
    for (const auto& group_name : root.keys()) {
      if (group_name == "format" || group_name == "version") continue;
      const cv::FileNode g = root[group_name];
      if (!g.isMap()) return {StatusCode::kCorrupt, "'" + group_name + "' is not a group", path};
      for (const auto& key : g.keys()) {
        const PipelineParamRow* row = nullptr;
        for (const PipelineParamRow& r : pipelineParamTable())
          if (r.group == group_name && r.spec.info.key == key) row = &r;
        if (!row) return {StatusCode::kCorrupt, "unknown parameter " + group_name + "." + key, path};
        const cv::FileNode v = g[key];
        if (!v.isReal() && !v.isInt())
          return {StatusCode::kCorrupt, group_name + "." + key + " is not a number", path};
        const double x = static_cast<double>(v);
        if (x < row->spec.info.min || x > row->spec.info.max)
          return {StatusCode::kInvalidArgument,
                  group_name + "." + key + " = " + std::to_string(x) + " is outside its range",
                  path};
        row->spec.set(p, x);
      }
    }
  } catch (const std::exception& e) {  // cv::Exception, and the standard library's from the parser
    return {StatusCode::kCorrupt, std::string("cannot parse profile: ") + e.what(), path};
  }
  params = p;
  return Status::ok();
}

}  // namespace waymark::vision
