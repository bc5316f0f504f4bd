#include "cli/survey_drive.h"

#include <iostream>
#include <map>

#include "bus/topics.h"
#include "cli/sim_mission.h"
#include "record/mcap_reader.h"
#include "record/replay.h"
#include "record/ros_msgs.h"

namespace waymark::cli {

bool DriveOptions::take(Args& a) {
  return a.option("--world", &world_path) || a.option("--duration", &duration_s_) ||
         a.option("--fps", &fps_s_) || a.option("--lane-m", &lane_s_) ||
         a.option("--profile", &profile);
}

void DriveOptions::check(Args& a) {
  if (a.error.empty() && !parseDouble(duration_s_, 1, 36000, duration))
    a.error = "--duration takes 1..36000 s";
  if (a.error.empty() && !parseInt(fps_s_, 1, 60, fps)) a.error = "--fps takes 1..60";
  if (a.error.empty() && !parseDouble(lane_s_, 0.3, 20, lane_m)) a.error = "--lane-m takes 0.3..20";
}

bool collectFrames(const DriveOptions& o, const sim::World& world,
                   const vision::QrPipelineParams& vp, std::vector<DrivenFrame>& out,
                   loc::CameraInfo& camera) {
  camera = world.ceiling_camera.info;
  return o.recording.empty() ? driveLawnmower(world, o.duration, o.fps, o.lane_m, vp, out)
                             : framesFromRecording(o.recording, vp, out, camera);
}

bool driveLawnmower(const sim::World& world, double duration_s, int fps, double lane_m,
                    const vision::QrPipelineParams& vp, std::vector<DrivenFrame>& out) {
  const std::vector<cv::Point2d> route = lawnmowerRoute(world, lane_m);
  if (route.empty()) {
    std::cerr << "waymark-cli: the world leaves no room for a route\n";
    return false;
  }
  MissionOptions o;
  for (int lap = 0; lap < 200; ++lap)  // laps until the duration runs out
    o.then.insert(o.then.end(), lap == 0 ? route.begin() + 1 : route.begin(), route.end());
  o.timeout_s = duration_s;
  const double period = 1.0 / fps;
  double next = 0;
  o.on_step = [&](double t, sim::Simulation& sim, const plan::Navigator&, const map::Scan*) {
    if (t + 1e-9 < next) return true;
    next += period;
    const sim::SimFrame f = sim.renderCeiling();
    DrivenFrame d;
    d.t = f.stamp_s;
    d.odom = {f.odometry.x, f.odometry.y, f.odometry.th};
    d.truth = {f.true_pose.x, f.true_pose.y, f.true_pose.th};
    d.has_truth = true;
    d.codes = loc::observationsFrom(vision::runQrPipeline(f.image, vp).decoded);
    out.push_back(std::move(d));
    return true;
  };
  runMission(world, {world.robot.x, world.robot.y}, world.robot.yaw_deg * M_PI / 180, route.front(),
             std::nullopt, o);
  return true;
}

bool framesFromRecording(const std::string& path, const vision::QrPipelineParams& vp,
                         std::vector<DrivenFrame>& out, loc::CameraInfo& camera) {
  rec::McapReader r;
  Status st = r.open(path);
  if (!st) {
    std::cerr << "waymark-cli: " << st.text() << "\n";
    return false;
  }
  const rec::CameraChannels ch = rec::cameraChannels(r, "ceiling_camera");
  const uint16_t odom_ch = r.channelOf(bus::kOdom.name);
  if (!ch.ok() || odom_ch == 0) {
    std::cerr << "waymark-cli: " << path
              << ": a survey needs /ceiling_camera/image_raw (or image_raw/compressed), its "
                 "camera_info and /odom\n";
    return false;
  }
  rec::RecordedResults recorded;
  if (!(st = rec::loadRecordedResults(r, "ceiling_camera", recorded)))
    std::cerr << "waymark-cli: " << path << ": " << st.text() << "\n";
  std::map<uint64_t, rec::Pose2D> odom;
  std::map<uint64_t, std::vector<loc::CodeObservation>> frames;
  bool have_info = false;
  long bad = 0;
  st = r.readMessages(
      [&](const rec::McapMessage& m) {
        rec::Header h;
        if (m.channel_id == ch.info) {
          have_info = rec::decodeCameraInfo(m.data.data(), m.data.size(), h, camera) || have_info;
          return true;
        }
        if (m.channel_id == odom_ch) {
          rec::Pose2D p;
          double v = 0, w = 0;
          if (rec::decodeOdometry(m.data.data(), m.data.size(), h, p, v, w))
            odom[h.stamp_ns] = p;
          else
            ++bad;
          return true;
        }
        cv::Mat image;
        if (!ch.decode(m, h, image) || image.channels() != 1) {
          ++bad;
          return true;
        }
        frames[h.stamp_ns] = loc::observationsFrom(vision::runQrPipeline(image, vp).decoded);
        return true;
      },
      0, UINT64_MAX, {ch.info, ch.image, odom_ch});
  for (const std::string& p : r.problems())
    std::cerr << "waymark-cli: " << path << ": " << p << "\n";
  if (bad) std::cerr << "waymark-cli: " << path << ": " << bad << " message(s) would not decode\n";
  if (!have_info) {
    std::cerr << "waymark-cli: " << path << ": no camera_info could be read\n";
    return false;
  }
  long no_odom = 0;
  for (auto& [stamp, codes] : frames) {
    DrivenFrame d;
    d.t = stamp * 1e-9;
    if (!rec::poseAt(odom, stamp, d.odom)) {
      ++no_odom;
      continue;
    }
    d.has_truth = rec::poseAt(recorded.truth, stamp, d.truth);
    d.codes = std::move(codes);
    out.push_back(std::move(d));
  }
  if (no_odom)
    std::cerr << "waymark-cli: " << path << ": " << no_odom
              << " frame(s) without odometry around them were left out\n";
  return true;
}

std::vector<survey::Frame> surveyFrames(const std::vector<DrivenFrame>& driven,
                                        const loc::CameraInfo& cam, const loc::Mount& mount,
                                        double ceiling_height_m, const loc::LandmarkMap* sizes) {
  std::vector<survey::Frame> frames;
  frames.reserve(driven.size());
  for (const DrivenFrame& d : driven)
    frames.push_back(
        {d.t, d.odom, survey::sightingsFrom(d.codes, cam, mount, ceiling_height_m, sizes)});
  return frames;
}

}  // namespace waymark::cli
