// Writes a clean QR image for the CLI tests: cli_sample_writer OUT.png TEXT
#include <opencv2/imgcodecs.hpp>

#include "testkit/qr_render.h"

int main(int argc, char** argv) {
  if (argc != 3) return 2;
  return cv::imwrite(argv[1], waymark::testkit::cleanImage(argv[2], 4, 0)) ? 0 : 1;
}
