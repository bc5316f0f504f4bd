// Reading YAML files through OpenCV's FileStorage, which insists on a "%YAML:1.0" first line that
// ecosystem files (ROS camera_info, map_server) do not have: the header is supplied when missing.
#pragma once

#include <string>

#include <opencv2/core/persistence.hpp>

#include "common/status.h"

namespace waymark {

/// Opens `path` for reading (YAML or JSON by content). Errors are values; never throws.
Status openStructuredFile(const std::string& path, cv::FileStorage& fs);

/// Reads a numeric sequence (`key: [..]` or a `{rows, cols, data}` matrix map); false if absent.
bool readNumbers(const cv::FileNode& node, std::vector<double>& out);

}  // namespace waymark
