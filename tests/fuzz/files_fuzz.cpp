// libFuzzer: every file reader a lab hands a file to. The first byte picks the reader; the rest
// is the file: world, camera_info, landmark map, map_server YAML, tuning profile, robot
// parameter file, image.
#include <cstdint>
#include <sstream>
#include <string>

#include <opencv2/core.hpp>

#include "arcos/robot_model.h"
#include "camera/image_file.h"
#include "fuzz_input.h"
#include "loc/camera_model.h"
#include "loc/landmark.h"
#include "map/occupancy_grid.h"
#include "sim/world.h"
#include "vision/pipeline_profile.h"

using namespace waymark;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const int which = data[0] % 7;
  const uint8_t* body = data + 1;
  const size_t n = size - 1;
  switch (which) {
    case 0: {
      sim::World w;
      (void)sim::loadWorld(fuzz::scratchFile(body, n, ".world.yaml"), w);
      break;
    }
    case 1: {
      loc::CameraInfo c;
      (void)loc::loadCameraInfo(fuzz::scratchFile(body, n, ".camera.yaml"), c);
      break;
    }
    case 2: {
      loc::LandmarkMap m;
      (void)m.load(fuzz::scratchFile(body, n, ".landmarks.yaml"));
      break;
    }
    case 3: {
      map::OccupancyGrid g;
      (void)map::OccupancyGrid::load(fuzz::scratchFile(body, n, ".map.yaml"), g);
      break;
    }
    case 4: {
      vision::QrPipelineParams p;
      (void)vision::loadProfile(fuzz::scratchFile(body, n, ".profile.yaml"), p);
      break;
    }
    case 5: {
      std::istringstream in(std::string(reinterpret_cast<const char*>(body), n));
      dev::arcos::RobotModel m;
      (void)dev::arcos::parseRobotParams(in, "fuzz.p", m);
      break;
    }
    case 6: {
      cv::Mat gray;
      dev::ImageLimits limits;
      limits.max_pixels = 1 << 20;
      (void)dev::loadGrayImage(fuzz::scratchFile(body, n, ".img"), gray, limits);
      break;
    }
  }
  return 0;
}
