// A rosbag2 bag directory's metadata.yaml (rosbag2_storage's BagMetadata, version 5 as ROS 2
// Humble writes it), made from a finished MCAP file's summary: what `ros2 bag info` prints and
// `ros2 bag play` reads before it opens the storage file beside it.
#pragma once

#include <string>

#include "common/status.h"

namespace waymark::rec {

/// Reads `dir`/`mcap_name` (a whole, indexed MCAP) and writes `dir`/metadata.yaml: storage mcap,
/// start, duration, message counts, and each topic with its type, cdr and offered_qos_profiles.
/// Fails, writing nothing, when the MCAP has no summary.
Status writeBagMetadata(const std::string& dir, const std::string& mcap_name);

/// A string as a YAML double-quoted scalar (newlines, quotes and backslashes escaped).
std::string yamlQuoted(const std::string& s);

}  // namespace waymark::rec
