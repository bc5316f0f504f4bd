// A recording cut short (a kill, a power cut, a full disk) made whole again: every message of
// every complete chunk rewritten into a new MCAP with chunk indexes, statistics and a summary,
// so that a reader that goes by the index (rosbag2's MCAP plugin reading in time order) finds
// them. The damaged file is only read.
#pragma once

#include <string>
#include <vector>

#include "common/status.h"
#include "record/mcap_writer.h"

namespace waymark::rec {

struct RecoverReport {
  uint64_t messages = 0;              // messages written to the new file
  uint64_t chunks_in = 0;             // complete chunks found in the old one
  uint64_t lost_bytes = 0;            // the unfinished tail of the old file
  bool was_indexed = false;           // the old file had a summary already
  std::vector<std::string> problems;  // damage the reader found (CRC mismatches, the cut)
};

/// Reads `in` (by its summary, or by a scan when it has none) and writes every readable message
/// to `out` with the same schemas, channels (and their metadata), times and chunk compression.
/// Fails when `in` is not MCAP, `out` is `in`, or `out` cannot be written; the report says what
/// was kept and lost.
Status recoverMcap(const std::string& in, const std::string& out, RecoverReport& report,
                   McapWriterOptions options = {});

}  // namespace waymark::rec
