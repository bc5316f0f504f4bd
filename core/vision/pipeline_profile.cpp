#include "vision/pipeline_profile.h"

namespace waymark::vision {

const ParamTable<QrPipelineParams>& pipelineParamTable() {
  static const ParamTable<QrPipelineParams> table = [] {
    ParamTable<QrPipelineParams> t("pipeline");
    t.add(
        binarizeParamGroup(), [](auto& p) -> auto& { return p.binarize; });
    t.add(
        finderScanParamGroup(), [](auto& p) -> auto& { return p.finder; });
    t.add(
        postureParamGroup(), [](auto& p) -> auto& { return p.posture; });
    t.add(
        edgeParamGroup(), [](auto& p) -> auto& { return p.edges; });
    t.add(
        correctionParamGroup(), [](auto& p) -> auto& { return p.correction; });
    t.add(
        revisionParamGroup(), [](auto& p) -> auto& { return p.revision; });
    t.add(
        samplingParamGroup(), [](auto& p) -> auto& { return p.sampling; });
    t.add(
        retryParamGroup(), [](auto& p) -> auto& { return p.retry; });
    return t;
  }();
  return table;
}

Status saveProfile(const std::string& path, const QrPipelineParams& params) {
  QrPipelineParams p = params;
  return saveParamProfile(path, pipelineParamTable().bind(p));
}

Status loadProfile(const std::string& path, QrPipelineParams& params) {
  return loadParamProfile(path, pipelineParamTable().bind(params));
}

}  // namespace waymark::vision
