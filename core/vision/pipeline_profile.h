// The pipeline's parameter tables as one list, and tuning profiles: YAML or JSON files (by
// extension) holding every stage's parameters, read and written through the tables.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "common/params.h"
#include "common/status.h"
#include "vision/qr_pipeline.h"

namespace waymark::vision {

constexpr int kProfileFormatVersion = 1;

/// One row of the whole pipeline's table: group key + the row, bound to QrPipelineParams.
struct PipelineParamRow {
  std::string group;
  std::string group_title;
  ParamSpec<QrPipelineParams> spec;
};

/// Every tunable parameter of the pipeline, in stage order.
const std::vector<PipelineParamRow>& pipelineParamTable();

/// Writes all parameters; the format follows the extension (.yaml/.yml or .json).
Status saveProfile(const std::string& path, const QrPipelineParams& params);
/// Reads a profile. Unknown keys are reported as an error (a typo must not pass silently);
/// missing keys keep the values already in `params`; out-of-range values are refused.
Status loadProfile(const std::string& path, QrPipelineParams& params);

}  // namespace waymark::vision
