// Tuning profiles: YAML or JSON files (JSON is YAML's subset) holding a parameter table's values,
// one map per group, read and written through the table's bound rows (common/params.h), so every
// table (the pipeline's, the mission's, localization's and navigation's) has the same file.
#pragma once

#include <string>
#include <vector>

#include "common/params.h"
#include "common/status.h"

namespace waymark {

constexpr int kProfileFormatVersion = 1;

/// Writes every row's value; the format follows the extension (.json: JSON, else YAML).
Status saveParamProfile(const std::string& path, const std::vector<ParamRow>& rows);

/// Reads a profile into the rows. A group or key no row has is an error (a typo, or another
/// panel's profile, must not pass silently), and so is a value outside its row's range; a value
/// inside it is taken as written, and an enum's may be its choice's name. A row the file does not
/// name keeps its value. Nothing is set unless the whole file is good.
Status loadParamProfile(const std::string& path, const std::vector<ParamRow>& rows);

}  // namespace waymark
