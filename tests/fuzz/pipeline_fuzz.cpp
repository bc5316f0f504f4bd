// libFuzzer: the whole wall-target pipeline (binarisation, finder scan, posture, edges,
// correction, revision, sampling, decoding) on small generated images: two bytes of size, then
// the pixels, repeated to fill the frame.
#include <cstdint>

#include <opencv2/core.hpp>

#include "vision/qr_pipeline.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 3) return 0;
  const int w = 8 + data[0] % 121, h = 8 + data[1] % 121;
  cv::Mat gray(h, w, CV_8UC1);
  const uint8_t* px = data + 2;
  const size_t n = size - 2;
  for (int i = 0; i < w * h; ++i) gray.data[i] = px[i % n];
  static const waymark::vision::QrPipelineParams seed_params;
  static const waymark::vision::QrPipelineParams paper = waymark::vision::paperParams();
  (void)waymark::vision::runQrPipeline(gray, data[0] & 1 ? paper : seed_params, data[1] & 1);
  return 0;
}
