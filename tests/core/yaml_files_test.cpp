// The YAML files a lab hands Waymark, in the layouts the ROS tools write them, and the errors a
// user gets for broken ones: "file:line:column: key: what was expected".
#include <gtest/gtest.h>

#include <fstream>

#include "common/yaml_io.h"
#include "loc/camera_model.h"
#include "loc/landmark.h"
#include "map/occupancy_grid.h"
#include "vision/pipeline_profile.h"

namespace waymark {
namespace {

std::string write(const std::string& name, const std::string& text) {
  const std::string path = testing::TempDir() + "/" + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

// camera_calibration's ost.yaml, as image_pipeline's camera_calibration_parsers writes it:
// matrices as {rows, cols, data}, data lists wrapped over lines, "0." floats.
const char* kRosCameraInfo = R"(image_width: 640
image_height: 480
camera_name: ceiling
camera_matrix:
  rows: 3
  cols: 3
  data: [612.51, 0., 321.75,
         0., 611.92, 238.40,
         0., 0., 1.]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [-0.041, 0.0102, 0.0003, -0.0001, 0.]
rectification_matrix:
  rows: 3
  cols: 3
  data: [1., 0., 0., 0., 1., 0., 0., 0., 1.]
projection_matrix:
  rows: 3
  cols: 4
  data: [612.51, 0., 321.75, 0., 0., 611.92, 238.40, 0., 0., 0., 1., 0.]
)";

TEST(YamlFiles, RosCameraInfoLoadsWithEveryValue) {
  loc::CameraInfo c;
  const Status st = loc::loadCameraInfo(write("ost.yaml", kRosCameraInfo), c);
  ASSERT_TRUE(st) << st.text();
  EXPECT_EQ(c.width, 640);
  EXPECT_EQ(c.height, 480);
  EXPECT_EQ(c.name, "ceiling");
  EXPECT_DOUBLE_EQ(c.fx, 612.51);
  EXPECT_DOUBLE_EQ(c.fy, 611.92);
  EXPECT_DOUBLE_EQ(c.cx, 321.75);
  EXPECT_DOUBLE_EQ(c.cy, 238.40);
  EXPECT_DOUBLE_EQ(c.dist[0], -0.041);
  EXPECT_DOUBLE_EQ(c.dist[3], -0.0001);
  // What Waymark writes, ROS reads the same way: the same layout back.
  const std::string path = testing::TempDir() + "/saved.yaml";
  ASSERT_TRUE(loc::saveCameraInfo(path, c));
  YamlFile f;
  ASSERT_TRUE(YamlFile::load(path, f));
  EXPECT_EQ(f["camera_matrix"]["rows"].integer(0, 9), 3);
  EXPECT_EQ(f["projection_matrix"].numbers(12, 12).size(), 12u);
  EXPECT_EQ(f["rectification_matrix"].numbers(9, 9)[4], 1.0);
  EXPECT_EQ(f["distortion_model"].text(), "plumb_bob");
  loc::CameraInfo back;
  ASSERT_TRUE(loc::loadCameraInfo(path, back));
  EXPECT_NEAR(back.fx, c.fx, 1e-6);
  EXPECT_NEAR(back.dist[0], c.dist[0], 1e-9);
}

TEST(YamlFiles, OpenCvAndJsonCameraFilesLoadToo) {
  // cv::FileStorage's own output: the "%YAML:1.0" directive and !!opencv-matrix tags.
  loc::CameraInfo c;
  Status st = loc::loadCameraInfo(
      write("opencv.yml",
            "%YAML:1.0\n---\nimage_width: 800\nimage_height: 600\n"
            "camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n"
            "   data: [ 538.6, 0., 457.7, 0., 539.7, 297.0, 0., 0., 1. ]\n"
            "distortion_coefficients: !!opencv-matrix\n   rows: 1\n   cols: 5\n   dt: d\n"
            "   data: [ -0.3, 0.08, 0.002, -0.0001, 0. ]\n"),
      c);
  ASSERT_TRUE(st) << st.text();
  EXPECT_DOUBLE_EQ(c.fx, 538.6);
  EXPECT_DOUBLE_EQ(c.dist[1], 0.08);
  st = loc::loadCameraInfo(
      write("cam.json",
            R"({"image_width": 320, "image_height": 240, "camera_matrix": {"rows": 3, "cols": 3,
                "data": [300, 0, 160, 0, 300, 120, 0, 0, 1]}, "distortion_coefficients": [0.1]})"),
      c);
  ASSERT_TRUE(st) << st.text();
  EXPECT_EQ(c.width, 320);
  EXPECT_DOUBLE_EQ(c.dist[0], 0.1);
}

TEST(YamlFiles, ErrorsNameFileLineColumnAndKey) {
  loc::CameraInfo c;
  // A syntax error: the unclosed list on line 7 is reported where the parser gives up.
  std::string broken = kRosCameraInfo;
  broken.replace(broken.find("238.40,\n"), 8, "238.40,\n  nonsense: [\n");
  const std::string path = write("broken.yaml", broken);
  Status st = loc::loadCameraInfo(path, c);
  ASSERT_FALSE(st);
  EXPECT_EQ(st.where().rfind(path + ":", 0), 0u) << st.text();
  EXPECT_NE(st.where().find_first_of("0123456789", path.size()), std::string::npos) << st.text();

  // A value of the wrong kind: line 2, column 15, with the key and what was found.
  std::string wrong = kRosCameraInfo;
  wrong.replace(wrong.find("480"), 3, "tall");
  const std::string wpath = write("wrong.yaml", wrong);
  st = loc::loadCameraInfo(wpath, c);
  ASSERT_FALSE(st);
  EXPECT_EQ(st.where(), wpath + ":2:15");
  EXPECT_EQ(st.text(), wpath + ":2:15: image_height: expected a whole number, found 'tall'");

  // A matrix one number short: the place is the matrix map.
  std::string short_k = kRosCameraInfo;
  short_k.replace(short_k.find("0., 0., 1.]"), 11, "0., 0.]");
  st = loc::loadCameraInfo(write("short.yaml", short_k), c);
  ASSERT_FALSE(st);
  EXPECT_NE(st.text().find(":5:3: camera_matrix: expected 9 numbers, found 8"), std::string::npos)
      << st.text();

  // A landmark list item: the key path names the item.
  loc::LandmarkMap m;
  const std::string lpath =
      write("lm.yaml", "landmarks:\n  - {id: 1, x: 0.2, y: 0.1}\n  - {id: 2, x: far, y: 1}\n");
  st = m.load(lpath);
  ASSERT_FALSE(st);
  EXPECT_EQ(st.text(), lpath + ":3:16: landmarks[1].x: expected a finite number, found 'far'");
  EXPECT_TRUE(m.all().empty());  // nothing half-loaded
  // A typo that is still valid YAML: "x: 1,6" is x: 1 and a key "6".
  const std::string typo = write("typo.yaml", "landmarks:\n  - {id: 1, x: 1,6, y: 0}\n");
  st = m.load(typo);
  ASSERT_FALSE(st);
  EXPECT_EQ(st.text(), typo +
                           ":2:5: landmarks[0]: unknown key '6' (a landmark has id, x, y, yaw, "
                           "size, sigma_x, sigma_y, "
                           "sigma_yaw)");
  // A key that is not there at all (yaml-cpp throws if an absent node is asked its type).
  const std::string none = write("nolist.yaml", "landmark:\n  - {id: 1, x: 0, y: 0}\n");
  st = m.load(none);
  ASSERT_FALSE(st);
  EXPECT_EQ(st.text(), none + ":1:1: landmarks: needs a list of landmarks");
}

TEST(YamlFiles, MapServerYamlInTheRosToolsLayout) {
  // map_saver's output (ROS 1 map_server; nav2 adds `mode`): negate as 0/1, a three-value
  // origin, ROS 1's thresholds (205 = 0.196 occupancy sits between them: unknown). The PGM beside
  // it is what map_saver writes: P5, 0 occupied, 254 free.
  const std::string dir = testing::TempDir();
  {
    std::ofstream pgm(dir + "/ros_map.pgm", std::ios::binary);
    pgm << "P5\n# CREATOR: map_saver.cpp 0.050 m/pix\n4 2\n255\n";
    const unsigned char px[8] = {0, 254, 205, 254, 254, 254, 0, 0};
    pgm.write(reinterpret_cast<const char*>(px), 8);
  }
  const std::string yaml = write("ros_map.yaml",
                                 "image: ros_map.pgm\nmode: trinary\nresolution: 0.050\n"
                                 "origin: [-1.000000, -2.000000, 0.000000]\nnegate: 0\n"
                                 "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  map::OccupancyGrid g;
  const Status st = map::OccupancyGrid::load(yaml, g);
  ASSERT_TRUE(st) << st.text();
  EXPECT_EQ(g.width(), 4);
  EXPECT_EQ(g.height(), 2);
  EXPECT_DOUBLE_EQ(g.origin().x, -1.0);
  EXPECT_DOUBLE_EQ(g.origin().y, -2.0);
  // The PGM's first row is the map's top (y = 1).
  EXPECT_EQ(g.state(0, 1), map::CellState::kOccupied);
  EXPECT_EQ(g.state(1, 1), map::CellState::kFree);
  EXPECT_EQ(g.state(2, 1), map::CellState::kUnknown);
  EXPECT_EQ(g.state(3, 0), map::CellState::kOccupied);

  const std::string bad =
      write("bad_map.yaml", "image: ros_map.pgm\nresolution: 0.05\norigin: [0, zero]\n");
  const Status b = map::OccupancyGrid::load(bad, g);
  ASSERT_FALSE(b);
  EXPECT_EQ(b.text(), bad + ":3:13: origin[1]: expected a finite number, found 'zero'");
}

TEST(YamlFiles, ProfilesSavedByOpenCvStillLoadAndNewOnesRoundTrip) {
  vision::QrPipelineParams p;
  const int old_block = p.binarize.block_px;
  // A profile as the OpenCV-based writer saved it before yaml-cpp.
  const std::string old = write("old.profile.yaml",
                                "%YAML:1.0\n---\nformat: waymark-tuning-profile\nversion: 1\n"
                                "binarize:\n   block_px: 12\n");
  Status st = vision::loadProfile(old, p);
  ASSERT_TRUE(st) << st.text();
  EXPECT_EQ(p.binarize.block_px, 12);
  p.binarize.block_px = old_block + 4;
  const std::string path = testing::TempDir() + "/new.profile.yaml";
  ASSERT_TRUE(vision::saveProfile(path, p));
  vision::QrPipelineParams back;
  ASSERT_TRUE(vision::loadProfile(path, back));
  EXPECT_EQ(back.binarize.block_px, old_block + 4);
  // Out of range: the key, the range and the place.
  const std::string bad =
      write("bad.profile.yaml",
            "format: waymark-tuning-profile\nversion: 1\nbinarize:\n  block_px: 700\n");
  st = vision::loadProfile(bad, back);
  ASSERT_FALSE(st);
  EXPECT_EQ(st.text(), bad + ":4:13: binarize.block_px: expected a value from 4 to 64, found 700");
}

}  // namespace
}  // namespace waymark
