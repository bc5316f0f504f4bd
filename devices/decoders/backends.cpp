#include "decoders/backends.h"

namespace waymark::dev {

std::vector<std::string> decoderNames() {
  return {"seed", "zbar", "zxing", "auto"};
}

std::unique_ptr<vision::Decoder> makeDecoder(const std::string& name,
                                             const vision::QrPipelineParams& seed_params) {
  if (name == "seed") return std::make_unique<vision::SeedDecoder>(seed_params);
  if (name == "zbar") return makeZbarDecoder();
  if (name == "zxing") return makeZxingDecoder();
  if (name == "auto") {
    std::vector<std::unique_ptr<vision::Decoder>> chain;
    chain.push_back(std::make_unique<vision::SeedDecoder>(seed_params));
    chain.push_back(makeZxingDecoder());
    chain.push_back(makeZbarDecoder());
    return std::make_unique<vision::FallbackDecoder>("auto", std::move(chain));
  }
  return nullptr;
}

}  // namespace waymark::dev
