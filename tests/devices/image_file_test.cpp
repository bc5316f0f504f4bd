// Bad image files get a clear error, never a crash or an out-of-memory kill.
#include <gtest/gtest.h>

#include <unistd.h>

#include <fstream>
#include <random>

#include <opencv2/imgcodecs.hpp>

#include "camera/image_file.h"
#include "testkit/qr_render.h"

namespace waymark::dev {
namespace {

class ImageFile : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/waymark-img-XXXXXX";
    ASSERT_NE(mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
  }
  void TearDown() override { EXPECT_EQ(std::system(("rm -rf " + dir_).c_str()), 0) << dir_; }
  std::string write(const std::string& name, const std::string& bytes) {
    const std::string p = dir_ + "/" + name;
    std::ofstream(p, std::ios::binary) << bytes;
    return p;
  }
  std::string dir_;
};

std::string pngBytes() {
  std::vector<uint8_t> buf;
  cv::imencode(".png", testkit::cleanImage("PNG", 3, 1), buf);
  return {buf.begin(), buf.end()};
}

TEST_F(ImageFile, GoodPngLoads) {
  cv::Mat g;
  ASSERT_TRUE(loadGrayImage(write("ok.png", pngBytes()), g));
  EXPECT_EQ(g.type(), CV_8UC1);
  EXPECT_EQ(g.cols, (21 + 8) * 3);
}

TEST_F(ImageFile, MissingEmptyTruncatedAndRandomAreRefusedClearly) {
  cv::Mat g;
  Status s = loadGrayImage(dir_ + "/nope.png", g);
  EXPECT_EQ(s.code(), StatusCode::kNotFound);
  s = loadGrayImage(write("empty.png", ""), g);
  EXPECT_EQ(s.code(), StatusCode::kCorrupt);
  EXPECT_NE(s.message().find("empty"), std::string::npos);
  const std::string png = pngBytes();
  for (size_t cut : {size_t(10), size_t(30), png.size() / 2}) {
    s = loadGrayImage(write("cut.png", png.substr(0, cut)), g);
    EXPECT_FALSE(s) << cut;
    EXPECT_TRUE(g.empty());
  }
  std::mt19937 rng(3);
  std::string noise(5000, '\0');
  for (auto& c : noise) c = static_cast<char>(rng());
  s = loadGrayImage(write("noise.bin", noise), g);
  EXPECT_FALSE(s);
  s = loadGrayImage(dir_, g);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
}

TEST_F(ImageFile, HugeDimensionsAreRefusedBeforeDecoding) {
  // A valid PNG header that claims 100000 × 100000 pixels (10 GP), with no data behind it.
  std::string png = pngBytes();
  const unsigned char dims[8] = {0x00, 0x01, 0x86, 0xA0, 0x00, 0x01, 0x86, 0xA0};
  png.replace(16, 8, reinterpret_cast<const char*>(dims), 8);
  cv::Mat g;
  const Status s = loadGrayImage(write("huge.png", png), g);
  EXPECT_EQ(s.code(), StatusCode::kTooLarge);
  EXPECT_NE(s.message().find("100000x100000"), std::string::npos);
}

TEST(PeekImageSize, ReadsPngJpegAndPnmHeaders) {
  std::vector<uint8_t> buf;
  const cv::Mat img(37, 53, CV_8UC1, cv::Scalar(9));
  int w = 0, h = 0;
  for (const char* ext : {".png", ".jpg", ".pgm", ".bmp"}) {
    cv::imencode(ext, img, buf);
    ASSERT_TRUE(peekImageSize(std::string(buf.begin(), buf.end()), w, h)) << ext;
    EXPECT_EQ(w, 53) << ext;
    EXPECT_EQ(h, 37) << ext;
  }
}

}  // namespace
}  // namespace waymark::dev
