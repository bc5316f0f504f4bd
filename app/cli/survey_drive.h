// The survey's inputs, from the simulator or from a recording: the ceiling frames, each with the
// codes it decoded and the odometry (and, in the simulator, the truth) at its exposure.
#pragma once

#include <string>
#include <vector>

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
