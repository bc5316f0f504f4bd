// One decoder interface for every backend: Waymark's own pipeline ("seed"), the ZBar and zxing-cpp
// adapters in devices/, and "auto" (seed first, then the others), so they can be compared and
// used as fallbacks.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "common/status.h"
#include "vision/qr_pipeline.h"

namespace waymark::vision {

struct DecodeResult {
  std::vector<DecodedSymbol> codes;
  Status status;  // not ok when nothing decoded: message says why
};

class Decoder {
 public:
  virtual ~Decoder() = default;
  virtual std::string name() const = 0;
  /// Decodes every QR code in an 8-bit gray image. Never throws.
  virtual DecodeResult decode(const cv::Mat& gray) = 0;
};

/// Waymark's pipeline behind the interface.
class SeedDecoder : public Decoder {
 public:
  explicit SeedDecoder(QrPipelineParams params = {}) : params_(params) {}
  std::string name() const override { return "seed"; }
  DecodeResult decode(const cv::Mat& gray) override;
  void setParams(const QrPipelineParams& p) { params_ = p; }

 private:
  QrPipelineParams params_;
};

/// Tries each backend in order and returns the first result with codes.
class FallbackDecoder : public Decoder {
 public:
  FallbackDecoder(std::string name, std::vector<std::unique_ptr<Decoder>> chain)
      : name_(std::move(name)), chain_(std::move(chain)) {}
  std::string name() const override { return name_; }
  DecodeResult decode(const cv::Mat& gray) override;

 private:
  std::string name_;
  std::vector<std::unique_ptr<Decoder>> chain_;
};

}  // namespace waymark::vision
