// Decoder backends behind vision::Decoder: ZBar and Debian's zxing-cpp (reference decoders for
// comparison and fallback), plus the factory that the CLI and the console use.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "vision/decoder.h"

namespace waymark::dev {

std::unique_ptr<vision::Decoder> makeZbarDecoder();
std::unique_ptr<vision::Decoder> makeZxingDecoder();

/// The zxing-cpp version this build links ("1.4.0" on Debian 12).
std::string zxingVersion();

/// "seed", "zbar", "zxing" or "auto" (seed, then zxing, then zbar); nullptr for other names.
std::unique_ptr<vision::Decoder> makeDecoder(const std::string& name,
                                             const vision::QrPipelineParams& seed_params = {});

/// Names makeDecoder accepts, in the order the benchmark runs them.
std::vector<std::string> decoderNames();

}  // namespace waymark::dev
