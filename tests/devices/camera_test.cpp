// Frame sources and exposure control.
#include <gtest/gtest.h>

#include <fstream>

#include <opencv2/imgcodecs.hpp>

#include "camera/capture.h"
#include "sim/sim_camera_source.h"
#include "vision/exposure.h"

namespace waymark {
namespace {

TEST(ImageFolder, ReadsImagesInOrderWithStampsAndSkipsBrokenFiles) {
  const std::string dir = testing::TempDir() + "/waymark-folder";
  EXPECT_EQ(std::system(("rm -rf " + dir + " && mkdir -p " + dir).c_str()), 0) << dir;
  for (int i = 0; i < 3; ++i)
    cv::imwrite(dir + "/f" + std::to_string(i) + ".png",
                cv::Mat(8, 8, CV_8UC3, cv::Scalar(i * 50)));
  std::ofstream(dir + "/f1b.png") << "not a png";
  Status st;
  auto src = dev::openImageFolder(dir, st, 10);
  ASSERT_TRUE(src) << st.text();
  dev::CameraFrame f;
  std::vector<double> stamps;
  while (src->read(f)) stamps.push_back(f.stamp_s);
  ASSERT_EQ(stamps.size(), 3u);
  EXPECT_DOUBLE_EQ(stamps[2], 0.2);
  EXPECT_NE(src->read(f).message().find("1 unreadable"), std::string::npos);
  EXPECT_FALSE(dev::openImageFolder(dir + "/none", st));
  EXPECT_FALSE(dev::openVideoSource("/nonexistent.avi", st));
}

TEST(Exposure, ParameterDefaultsLieInTheirRanges) {
  const vision::ExposureParams p;
  for (const auto& s : vision::exposureParamGroup().specs) {
    EXPECT_GE(s.get(p), s.info.min) << s.info.key;
    EXPECT_LE(s.get(p), s.info.max) << s.info.key;
  }
}

TEST(Exposure, MeanTargetControllerConvergesOnTheSimulatedCamera) {
  sim::World w = sim::defaultWorld();
  w.ceiling_camera.exposure_ms = 0.1;  // far too dark
  sim::Simulation s(w);
  sim::SimCameraSource cam(
      s.ceilingCamera(), [&] { return s.renderCeiling(); }, "ceiling");
  vision::ExposureParams p;
  p.target_mean = 120;
  dev::CameraFrame f;
  double mean = 0;
  for (int i = 0; i < 25; ++i) {
    ASSERT_TRUE(cam.read(f));
    mean = vision::meanGray(f.image);
    dev::regulateExposure(cam, f, p);
  }
  EXPECT_NEAR(mean, 120, p.deadband + 2);
  p.mode = vision::ExposureMode::kFixed;
  p.fixed_ms = 0.7;
  dev::regulateExposure(cam, f, p);
  EXPECT_DOUBLE_EQ(cam.exposure(), 0.7);
  // A saturated frame still moves the exposure down.
  p.mode = vision::ExposureMode::kMeanTarget;
  EXPECT_LT(vision::nextExposure(255, 10, p), 10);
}

}  // namespace
}  // namespace waymark
