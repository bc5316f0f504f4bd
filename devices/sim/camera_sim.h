// Simulated cameras: the upward camera sees the ceiling landmarks, the forward camera the wall
// targets (a QR code in a pink border). Rendered from the pinhole model and the calibration:
// each code is warped onto the image through the plane-to-image homography, supersampled and
// area-averaged (anti-aliased), lens distortion applied by a remap, motion blur from the robot's
// motion during the exposure, uneven light (vignetting) and sensor noise. Every frame carries its
// ground-truth pose.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "qr/bit_matrix.h"
#include "sim/sim_robot.h"
#include "sim/world.h"

namespace waymark::sim {

struct SimFrame {
  cv::Mat image;       // CV_8UC1 (ceiling) or CV_8UC3 BGR (front)
  double stamp_s = 0;  // mid-exposure, simulation time
  Pose2 true_pose;     // robot pose at mid-exposure
  Pose2 odometry;      // the robot's odometry at the same time
  double exposure_ms = 0;
};

/// Robot motion during the exposure (for blur): velocities in the robot frame.
struct Motion {
  double v = 0, w = 0;
};

class CameraSim {
 public:
  enum class Kind { kCeiling, kFront };
  CameraSim(const World& world, const CameraSpec& spec, Kind kind, uint64_t seed = 11);

  SimFrame render(const Pose2& pose, const Motion& motion, double stamp_s);
  void setExposure(double ms) { exposure_ms_ = ms; }
  double exposure() const { return exposure_ms_; }
  const CameraSpec& spec() const { return spec_; }

 private:
  struct Texture {
    cv::Mat img;                 // CV_32F reflectance (front: CV_32FC3)
    cv::Mat mask;                // CV_32F 1 inside the printed sheet
    cv::Point3d origin, e1, e2;  // world point of texture coordinate (−0.5, −0.5) and axes per px
  };
  void renderInto(cv::Mat& frame, const Pose2& pose);
  void buildTextures();
  void buildBackground();

  const World& world_;
  CameraSpec spec_;
  Kind kind_;
  double exposure_ms_;
  std::vector<Texture> textures_;
  cv::Mat gain_;                  // vignetting, CV_32F with the frame's channel count
  cv::Mat background_;            // the scene without codes (ceiling, or wall and floor)
  cv::Mat work_, acc_;            // frame buffers reused between frames
  cv::Mat noise_;                 // pre-drawn noise, CV_32F, larger than the frame
  cv::Mat map_x_, map_y_;         // distortion remap (empty when there is no distortion)
  cv::Mat map_fixed_, map_frac_;  // the same in OpenCV's fixed-point form
  std::vector<cv::Rect> rois_;    // where the last frame drew codes (undistorted image)
  uint64_t frame_ = 0;
  cv::RNG rng_;
};

}  // namespace waymark::sim
