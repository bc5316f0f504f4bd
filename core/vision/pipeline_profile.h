// The pipeline's parameter table (every stage's groups in one table) and its tuning profiles
// (common/param_profile.h).
#pragma once

#include <string>

#include "common/param_profile.h"
#include "common/params.h"
#include "common/status.h"
#include "vision/qr_pipeline.h"

namespace waymark::vision {

/// Every tunable parameter of the pipeline, in stage order: the table "pipeline".
const ParamTable<QrPipelineParams>& pipelineParamTable();

/// Writes all parameters; the format follows the extension (.json: JSON, else YAML).
Status saveProfile(const std::string& path, const QrPipelineParams& params);
/// Reads a profile (loadParamProfile's rules); `params` is left as it was on an error.
Status loadProfile(const std::string& path, QrPipelineParams& params);

}  // namespace waymark::vision
