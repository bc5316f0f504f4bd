// Writes test images for the CLI tests:
//   cli_sample_writer OUT.png TEXT          a clean QR image of TEXT
//   cli_sample_writer --ceiling OUT.png X Y YAW_DEG
//                                           the default world's ceiling camera at that pose
#include <cstdlib>
#include <cstring>

#include <opencv2/imgcodecs.hpp>

#include "sim/simulation.h"
#include "testkit/qr_render.h"

int main(int argc, char** argv) {
  using namespace waymark;
  if (argc == 6 && std::strcmp(argv[1], "--ceiling") == 0) {
    sim::Simulation s(sim::defaultWorld());
    const sim::SimFrame f = s.ceilingCamera().render(
        {std::atof(argv[3]), std::atof(argv[4]), std::atof(argv[5]) * M_PI / 180}, {}, 0);
    return cv::imwrite(argv[2], f.image) ? 0 : 1;
  }
  if (argc != 3) return 2;
  return cv::imwrite(argv[1], testkit::cleanImage(argv[2], 4, 0)) ? 0 : 1;
}
