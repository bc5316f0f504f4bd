// Writes test images for the CLI tests:
//   cli_sample_writer OUT.png TEXT          a clean QR image of TEXT
//   cli_sample_writer --ceiling OUT.png X Y YAW_DEG
//                                           the default world's ceiling camera at that pose
//   cli_sample_writer --videos DIR SECONDS  ceiling.avi and front.avi (MJPEG, 15 fps) of the
//                                           default world's robot turning on the spot, for the
//                                           console's two-camera hardware path
#include <cstdlib>
#include <cstring>
#include <string>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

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
  if (argc == 4 && std::strcmp(argv[1], "--videos") == 0) {
    sim::Simulation s(sim::defaultWorld());
    const std::string dir = argv[2];
    const double seconds = std::atof(argv[3]), fps = 15;
    cv::VideoWriter ceiling, front;
    s.robot().enable(true);
    s.robot().setVelocity(0.1);
    s.robot().setRotVelocity(0.25);
    for (int i = 0; i < seconds * fps; ++i) {
      s.step(1 / fps);
      const cv::Mat c = s.renderCeiling().image, f = s.renderFront().image;
      if (!ceiling.isOpened() &&
          (!ceiling.open(dir + "/ceiling.avi", cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), fps,
                         c.size(), c.channels() == 3) ||
           !front.open(dir + "/front.avi", cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), fps,
                       f.size(), f.channels() == 3)))
        return 1;
      ceiling.write(c);
      front.write(f);
    }
    return 0;
  }
  if (argc != 3) return 2;
  return cv::imwrite(argv[1], testkit::cleanImage(argv[2], 4, 0)) ? 0 : 1;
}
