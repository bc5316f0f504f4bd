#include "vision/decoder.h"

namespace waymark::vision {

DecodeResult SeedDecoder::decode(const cv::Mat& gray) {
  PipelineTrace t = runQrPipeline(gray, params_);
  DecodeResult r;
  r.codes = std::move(t.decoded);
  if (r.codes.empty())
    r.status = {StatusCode::kNotFound, t.failure.empty() ? "no code decoded" : t.failure, "seed"};
  return r;
}

DecodeResult FallbackDecoder::decode(const cv::Mat& gray) {
  DecodeResult first;
  for (size_t i = 0; i < chain_.size(); ++i) {
    DecodeResult r = chain_[i]->decode(gray);
    if (!r.codes.empty()) return r;
    if (i == 0) first = std::move(r);
  }
  return first;
}

}  // namespace waymark::vision
