// The survey's inputs, from the simulator or from a recording: the ceiling frames, each with the
// codes it decoded and the odometry (and, in the simulator, the truth) at its exposure.
#pragma once

#include <string>
#include <vector>

#include "cli/cli_common.h"
#include "loc/pose_from_codes.h"
#include "sim/world.h"
#include "survey/survey.h"
#include "vision/qr_pipeline.h"

namespace waymark::cli {

struct DrivenFrame {
  double t = 0;
  loc::Pose2D odom, truth;
  bool has_truth = false;
  std::vector<loc::CodeObservation> codes;
};

/// The options survey and bench-mapcheck share for their frames: REC.mcap, or a drive in the
/// simulator (--world, --duration, --fps, --lane-m), and the pipeline's --profile.
struct DriveOptions {
  explicit DriveOptions(const char* default_duration_s) : duration_s_(default_duration_s) {}
  std::string recording, world_path, profile;
  double duration = 0, lane_m = 1.2;
  int fps = 10;
  /// Takes the next argument when it is one of these options (the recording is the command's
  /// file argument: Args::file).
  bool take(Args& a);
  /// Checks the values taken; sets a.error.
  void check(Args& a);

 private:
  std::string duration_s_, fps_s_ = "10", lane_s_ = "1.2";
};

struct DrivenFrame;
/// The frames the options ask for, decoded with `vp`; false (said on stderr) when there are none
/// to be had. `camera` is the recording's (else the world's ceiling camera).
bool collectFrames(const DriveOptions& o, const sim::World& world,
                   const vision::QrPipelineParams& vp, std::vector<DrivenFrame>& out,
                   loc::CameraInfo& camera);

/// Drives the simulator's lawnmower route (lanes `lane_m` apart), lap after lap, for
/// `duration_s`, and decodes the ceiling camera at `fps`. False (said on stderr) when the world
/// leaves no room for a route.
bool driveLawnmower(const sim::World& world, double duration_s, int fps, double lane_m,
                    const vision::QrPipelineParams& vp, std::vector<DrivenFrame>& out);

/// Reads a recording's ceiling frames (raw or compressed), its camera_info and /odom, and decodes
/// every frame; the ground truth where it was recorded. False (said on stderr) when the recording
/// lacks them.
bool framesFromRecording(const std::string& path, const vision::QrPipelineParams& vp,
                         std::vector<DrivenFrame>& out, loc::CameraInfo& camera);

/// The survey's frames: each frame's codes as sightings through the camera and its mount.
std::vector<survey::Frame> surveyFrames(const std::vector<DrivenFrame>& driven,
                                        const loc::CameraInfo& cam, const loc::Mount& mount,
                                        double ceiling_height_m, const loc::LandmarkMap* sizes);

}  // namespace waymark::cli
