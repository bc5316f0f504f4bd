// waymark-cli record / info / bench-record: simulator sessions to MCAP (ROS 2 messages), what a
// recording holds, and how fast recording goes.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <iostream>

#include <cerrno>
#include <cstring>
#include <map>

#include <sys/stat.h>
#include <unistd.h>
#include <random>

#include <opencv2/imgproc.hpp>

#include "arcos/robot_client.h"
#include "bus/topics.h"
#include "cli/cli_common.h"
#include "cli/commands.h"
#include "cli/png_bench.h"
#include "cli/sim_mission.h"
#include "common/json.h"
#include "record/bag_metadata.h"
#include "record/mcap_reader.h"
#include "record/recorder.h"
#include "record/session_writer.h"
#include "sim/scip_server.h"
#include "sim/wall_trial.h"

namespace waymark::cli {
namespace {

uint64_t epochNs() {
  return static_cast<uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                   std::chrono::system_clock::now().time_since_epoch())
                                   .count());
}

double threadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + ts.tv_nsec * 1e-9;
}

rec::Pose2D pose2(const sim::Pose2& p) {
  return {p.x, p.y, p.th};
}

}  // namespace

void loadWorldOption(Args& a, const std::string& path, sim::World& world) {
  if (!a.error.empty() || path.empty()) return;
  const Status st = sim::loadWorld(path, world);
  if (!st) a.error = st.text();
}

bool pipelineSettings(bool paper, const std::string& profile, vision::QrPipelineParams& params,
                      std::string& name) {
  params = paper ? vision::paperParams() : vision::QrPipelineParams{};
  name = !profile.empty() ? profile : paper ? "paper" : "defaults";
  if (!profile.empty() && !applyProfile(profile, params)) return false;
  params = vision::forPose(params);  // the ceiling camera's: full frames
  return true;
}

loc::LandmarkMap landmarkMapOf(const sim::World& w) {
  loc::LandmarkMap map;
  for (const auto& l : w.landmarks) map.add({l.id, l.x, l.y, l.yaw_deg * M_PI / 180, l.size_m});
  return map;
}

namespace {

bool parseOptions(Args& a, std::string& compression_s, const std::string& images_s,
                  rec::McapWriterOptions& o, rec::ImageRecording& images) {
  if (!rec::parseCompression(compression_s, o.compression)) {
    a.error = "--compression takes zstd, lz4 or none";
    return false;
  }
  if (!rec::parseImageRecording(images_s, images)) {
    a.error = "--record-images takes raw, png, jpeg or jpeg:Q (Q 1-100), not '" + images_s + "'";
    return false;
  }
  o.library = std::string("waymark-cli ") + WAYMARK_VERSION;
  return true;
}

// What a ROS recorder receives first: both cameras' mounts and the laser's (/tf_static) and
// each camera's calibration (camera_info).
rec::LatchedTopics latched(const sim::World& w, uint64_t t0) {
  rec::LatchedTopics l;
  l.static_tf = {rec::mountTransform(t0, "laser", w.laser.mount),
                 rec::mountTransform(t0, "ceiling_camera_optical_frame", w.ceiling_camera.mount),
                 rec::mountTransform(t0, "front_camera_optical_frame", w.front_camera.mount)};
  if (w.ceiling_camera.enabled) l.cameras.emplace_back("ceiling_camera", w.ceiling_camera.info);
  if (w.front_camera.enabled) l.cameras.emplace_back("front_camera", w.front_camera.info);
  return l;
}

// A line of the recorder's own log, on /rosout.
Status logLine(rec::SessionWriter& session, uint64_t stamp, uint64_t& seq,
               const std::string& text) {
  bus::LogLine l;
  l.seq = ++seq;
  l.name = "waymark_cli";
  l.text = text;
  return session.log(stamp, l);
}

}  // namespace

namespace {

/// The recording closed; false, said on stderr with what the file kept, when it or the session
/// failed.
bool closeRecording(rec::McapWriter& writer, Status& st, const std::string& out) {
  const Status closed = writer.close();
  if (st) st = closed;
  if (st) return true;
  std::cerr << "waymark-cli record: " << st.text() << " (" << writer.messageCount()
            << " messages kept in " << out << ")\n";
  return false;
}

// --route lawnmower: the navigator drives the lawnmower route, lap after lap, until the duration
// is used up; both cameras, the laser, odometry and truth, the commands, the map and the plans.
template <class Ns, class Ceiling, class Sensors, class Poll>
int recordLawnmower(const sim::World& world, int duration, int fps, Ns ns, Ceiling recordCeiling,
                    Sensors recordSensors, Poll poll, rec::SessionWriter& session,
                    rec::McapWriter& writer, Status& st, const std::string& out,
                    const std::string& compression_s) {
  const std::vector<cv::Point2d> route_pts = lawnmowerRoute(world);
  if (route_pts.empty()) {
    std::cerr << "waymark-cli record: the world leaves no room for a route\n";
    return kExitSomeFailed;
  }
  MissionOptions o;
  for (int lap = 0; lap < 50; ++lap)  // laps until the duration runs out
    o.then.insert(o.then.end(), lap == 0 ? route_pts.begin() + 1 : route_pts.begin(),
                  route_pts.end());
  o.timeout_s = duration;
  const double frame_period = 1.0 / fps;
  double next_frame = 0, next_map = 0;
  size_t last_plan = 0;
  long frames = 0;
  o.on_step = [&](double t, sim::Simulation& sim, const plan::Navigator& nav,
                  const map::Scan* scan) {
    if (!st) return false;
    const sim::SimRobot& robot = sim.robot();
    if (scan) recordSensors(ns(t), robot, *scan);
    // The navigator decides on each scan; the velocity it sent the robot is its DWA's output.
    if (scan && st) st = session.cmdVel(ns(t), nav.lastDwa().v, nav.lastDwa().w);
    if (t + 1e-9 >= next_frame) {
      next_frame += frame_period;
      if (st && world.ceiling_camera.enabled) {
        const sim::SimFrame f = sim.renderCeiling();
        recordCeiling(ns(f.stamp_s), f.image);
      }
      if (st && world.front_camera.enabled) {
        const sim::SimFrame f = sim.renderFront();
        st = session.frame("front_camera", ns(f.stamp_s), f.image, world.front_camera.info);
      }
      ++frames;
    }
    if (st && t >= next_map) {
      next_map += 2.0;
      st = session.map(ns(t), nav.grid());
    }
    if (st && nav.planTimesMs().size() != last_plan) {
      last_plan = nav.planTimesMs().size();
      st = session.path(ns(t), nav.lastPlan().path);
    }
    if (st) st = poll();
    return static_cast<bool>(st);
  };
  const auto wall0 = std::chrono::steady_clock::now();
  const MissionResult r =
      runMission(world, {world.robot.x, world.robot.y}, world.robot.yaw_deg * M_PI / 180,
                 route_pts.front(), std::nullopt, o);
  const bool closed = closeRecording(writer, st, out);
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  if (!closed) return kExitSomeFailed;
  std::printf(
      "recorded %.1f s of simulation (%ld camera frames per camera, %llu messages) in %.1f s "
      "to %s: %.1f MB (%.1f MB uncompressed, %s); drive %s, %d collision(s)\n",
      std::min<double>(duration, r.time_s), frames,
      static_cast<unsigned long long>(writer.messageCount()), wall, out.c_str(),
      writer.bytesWritten() / 1e6, writer.uncompressedBytes() / 1e6, compression_s.c_str(),
      r.outcome == "timeout" ? "ran for the whole duration" : r.outcome.c_str(), r.collisions);
  return r.collisions == 0 ? kExitOk : kExitSomeFailed;
}

// --route mission: wall-target trials one after another (the operator's mission path, from
// starts 0.8-1.6 m before the target), both cameras, the laser, odometry and truth, and the
// mission's events and commands, until the duration is used up.
template <class Ns, class Ceiling, class Sensors, class Poll>
int recordMissions(const sim::World& world, int duration, int fps, Ns ns, Ceiling recordCeiling,
                   Sensors recordSensors, Poll poll, rec::SessionWriter& session,
                   rec::McapWriter& writer, Status& st, const std::string& out) {
  const auto wall0 = std::chrono::steady_clock::now();
  std::mt19937_64 rng(1);
  double offset = 0;
  int trials = 0, done = 0;
  long frames = 0;
  uint64_t log_seq = 1;  // line 1 is the recording's start
  while (offset < duration && st) {
    sim::WallTrialSpec spec;
    spec.distance_m = 0.8 + 0.2 * (trials % 5);
    spec.lateral_m = 0.1 * ((trials % 3) - 1);
    spec.heading_deg = 5.0 * ((trials % 4) - 1.5);
    spec.frame_hz = fps;
    spec.max_time_s = duration - offset;
    spec.seed = static_cast<uint64_t>(trials + 1);
    double last_scan = -1;
    const servo::MissionParams mp =
        sim::wallMissionParams(world, 0, servo::ControllerKind::kProportional);
    auto observe = [&](sim::Simulation& sim, const sim::SimFrame* front,
                       const servo::MissionOutput& o, const servo::Mission&) {
      if (!st) return;
      const uint64_t stamp = ns(offset + sim.time());
      if (sim.time() - last_scan >= 0.1 - 1e-9) {
        last_scan = sim.time();
        recordSensors(stamp, sim.robot(),
                      sim::simulatedScan(sim.world(), sim.robot().truePose(), &rng));
      }
      if (st && world.ceiling_camera.enabled) recordCeiling(stamp, sim.renderCeiling().image);
      if (st && front)
        st = session.frame("front_camera", stamp, front->image, world.front_camera.info);
      ++frames;
      if (st && !o.event.empty())
        st = session.missionEvent(stamp, {sim.time(), servo::missionStateName(o.state), o.event});
      if (st && o.drive) st = session.command(stamp, {bus::CommandKind::kMissionDrive, o.v, o.w});
      if (st && o.drive) st = session.cmdVel(stamp, o.v, o.w);
      if (st && o.stop)
        st = session.command(stamp, {bus::CommandKind::kStop, 0, 0, 0, 0, "mission"});
      if (st && o.stop) st = session.cmdVel(stamp, 0, 0);
      if (st && !o.event.empty())
        st = logLine(session, stamp, log_seq,
                     std::string("mission ") + servo::missionStateName(o.state) + ": " + o.event);
      if (st && o.gripper != servo::GripperRequest::kNone)
        st = session.command(
            stamp, {bus::CommandKind::kGripper, 0, 0, 0, 0,
                    std::to_string(static_cast<int>(dev::arcos::gripperCommandFor(o.gripper)))});
      if (st) st = poll();
    };
    const sim::WallTrialResult r = sim::runWallTrial(world, spec, mp, {}, {}, observe);
    offset += r.sim_time_s + 1.0;  // a second between trials
    ++trials;
    done += r.acted;
  }
  const bool closed = closeRecording(writer, st, out);
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  if (!closed) return kExitSomeFailed;
  std::printf(
      "recorded %d wall-mission trial(s), %d done, over %.1f s of simulation (%ld steps, %llu "
      "messages) "
      "in %.1f s to %s: %.1f MB\n",
      trials, done, std::min<double>(duration, offset), frames,
      static_cast<unsigned long long>(writer.messageCount()), wall, out.c_str(),
      writer.bytesWritten() / 1e6);
  return kExitOk;
}

struct RecordOptions {
  std::string route = "lawnmower", out, compression = "zstd", profile, bag;
  int duration = 0, fps = 0, min_free_mb = 0;
  bool paper = false;
  rec::McapWriterOptions writer;
  rec::ImageRecording images;
};

/// record's options and its world; a --bag directory made (as `ros2 bag record -o DIR`); false
/// after saying what is wrong on stderr.
bool readRecordOptions(int argc, char** argv, int first, RecordOptions& o, sim::World& world) {
  Args a(argc, argv, first);
  std::string world_path, duration_s = "60", fps_s = "30", images_s = "png", min_free_s = "256";
  std::string &route = o.route, &out = o.out, &compression_s = o.compression, &profile = o.profile,
              &bag = o.bag;
  while (!a.done() && a.error.empty()) {
    if (a.option("--world", &world_path) || a.option("--route", &route) ||
        a.option("--duration", &duration_s) || a.option("--out", &out) ||
        a.option("--compression", &compression_s) || a.option("--fps", &fps_s) ||
        a.option("--profile", &profile) || a.option("--record-images", &images_s) ||
        a.option("--bag", &bag) || a.option("--min-free", &min_free_s))
      continue;
    if (a.flag("--paper", o.paper)) continue;
    a.error = "unknown argument " + a.peek();
  }
  if (a.error.empty() && out.empty() == bag.empty())
    a.error = "one of --out FILE and --bag DIR is required";
  if (a.error.empty() && !parseInt(min_free_s, 0, 1 << 20, o.min_free_mb))
    a.error = "--min-free takes whole MB";
  if (a.error.empty() && !bag.empty()) {
    // As `ros2 bag record -o DIR`: a new directory, the storage file named after it.
    while (bag.size() > 1 && bag.back() == '/') bag.pop_back();
    const std::string name = bag.substr(bag.find_last_of('/') + 1) + "_0.mcap";
    if (::mkdir(bag.c_str(), 0755) != 0)
      a.error = "--bag " + bag + ": " +
                (errno == EEXIST ? "the directory exists already" : std::strerror(errno));
    out = bag + "/" + name;
  }
  if (a.error.empty() && route != "lawnmower" && route != "mission")
    a.error = "--route takes lawnmower or mission";
  if (a.error.empty() &&
      (!parseInt(duration_s, 1, 24 * 3600, o.duration) || !parseInt(fps_s, 1, 120, o.fps)))
    a.error = "--duration takes whole seconds, --fps frames per second";
  if (a.error.empty()) parseOptions(a, compression_s, images_s, o.writer, o.images);
  loadWorldOption(a, world_path, world);
  if (a.error.empty() && route == "mission" && world.targets.empty())
    a.error = "--route mission needs a wall target in the world";
  if (!a.error.empty()) {
    std::cerr << "waymark-cli record: " << a.error << "\n";
    return false;
  }
  return true;
}

}  // namespace

int runRecord(int argc, char** argv, int first) {
  RecordOptions ro;
  sim::World world = sim::defaultWorld();
  if (!readRecordOptions(argc, argv, first, ro, world)) return kExitUsage;
  const std::string &route = ro.route, &profile = ro.profile, &bag = ro.bag,
                    &compression_s = ro.compression;
  std::string& out = ro.out;
  const int duration = ro.duration, fps = ro.fps, min_free_mb = ro.min_free_mb;
  const bool paper = ro.paper;
  const rec::McapWriterOptions& wo = ro.writer;
  const rec::ImageRecording& images = ro.images;
  // The ceiling camera's pipeline, as the console runs it: its codes and the pose they give are
  // recorded with every frame, for replay to compare against.
  vision::QrPipelineParams vp;
  std::string settings;
  if (!pipelineSettings(paper, profile, vp, settings)) return kExitUsage;
  const loc::LandmarkMap landmarks = landmarkMapOf(world);
  loc::PoseParams pp;
  pp.ceiling_height_m = world.ceiling_height_m;
  rec::DiskGuard disk(static_cast<uint64_t>(min_free_mb) * 1000000ull);
  rec::McapWriter writer;
  Status st = disk.check(out, 0, true);
  if (st) st = writer.open(out, wo);
  if (!st) {
    std::cerr << "waymark-cli record: " << st.text() << "\n";
    return kExitSomeFailed;
  }
  // The open chunk's age, and the disk about once a second: below the margin the recording ends
  // with a whole file.
  auto poll = [&]() {
    Status p = writer.poll();
    if (p) p = disk.check(out, writer.bytesWritten());
    return p;
  };
  // A bag directory gets rosbag2's metadata.yaml beside its MCAP once the MCAP is whole.
  auto finish = [&](int rc) {
    if (bag.empty() || rc == kExitUsage || !writer.error().isOk()) return rc;
    const Status m = rec::writeBagMetadata(bag, out.substr(bag.size() + 1));
    if (!m) {
      std::cerr << "waymark-cli record: " << m.text() << "\n";
      return kExitSomeFailed;
    }
    std::printf("bag: %s (metadata.yaml, %s)\n", bag.c_str(), out.substr(bag.size() + 1).c_str());
    return rc;
  };
  rec::SessionWriter session(writer);
  session.setImages(images);
  const uint64_t t0 = epochNs();
  auto ns = [&](double t) { return t0 + static_cast<uint64_t>(std::llround(t * 1e9)); };
  st = session.latched(t0, latched(world, t0));
  uint64_t log_seq = 0;
  if (st)
    st = logLine(session, t0, log_seq,
                 "recording a simulated " + route + " session, frames as " +
                     rec::imageRecordingName(images));
  // A ceiling frame with what its pipeline decoded and the pose those codes give.
  auto recordCeiling = [&](uint64_t stamp, const cv::Mat& image) {
    st = session.frame("ceiling_camera", stamp, image, world.ceiling_camera.info);
    const auto p0 = std::chrono::steady_clock::now();
    const vision::PipelineTrace trace = vision::runQrPipeline(image, vp);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - p0).count();
    if (st) st = session.codes("ceiling_camera", stamp, ms, trace.decoded, settings);
    if (st)
      st = session.codePose(
          "ceiling_camera", stamp,
          loc::poseFromCodesFull(loc::observationsFrom(trace.decoded), world.ceiling_camera.info,
                                 world.ceiling_camera.mount, &landmarks, pp));
  };
  // The laser, the SIP odometry and the ground truth (10 Hz).
  auto recordSensors = [&](uint64_t stamp, const sim::SimRobot& robot, const map::Scan& scan) {
    st = session.scan(stamp, scan, world.laser.range_min_m, world.laser.range_max_m, 0.1);
    if (st) st = session.odometry(stamp, pose2(robot.odometry()), robot.v(), robot.w());
    if (st) st = session.groundTruth(stamp, pose2(robot.truePose()));
  };
  if (route == "mission")
    return finish(recordMissions(world, duration, fps, ns, recordCeiling, recordSensors, poll,
                                 session, writer, st, out));
  return finish(recordLawnmower(world, duration, fps, ns, recordCeiling, recordSensors, poll,
                                session, writer, st, out, compression_s));
}

namespace {

struct SeekFigures {
  double open_ms = 0;
  size_t chunks = 0;
  std::vector<double> ms;  // each seek's
};

/// The recording at `path` opened (footer, summary, chunk indexes), then 25 seeks to the first
/// message of `topic` at or after times spread over its `seconds` from `t0`.
Status measureSeeks(const std::string& path, const std::string& topic, uint64_t t0, int seconds,
                    SeekFigures& out) {
  const auto o0 = std::chrono::steady_clock::now();
  rec::McapReader reader;
  Status st = reader.open(path);
  out.open_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - o0).count();
  out.chunks = reader.chunks().size();
  const uint16_t channel = reader.channelOf(topic);
  std::mt19937_64 pick(7);
  for (int i = 0; st && i < 25; ++i) {
    const uint64_t t = t0 + pick() % (static_cast<uint64_t>(seconds) * 1000000000ull);
    rec::McapMessage m;
    const auto s0 = std::chrono::steady_clock::now();
    st = reader.seek(channel, t, m);
    out.ms.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - s0).count());
  }
  return st;
}

/// 60 frames of each camera and 60 scans along a drive through `world`: what bench-record
/// records over and over, rendered beforehand so that only recording is timed. `again`: the
/// last view of each camera rendered once more (new noise, the same picture).
void renderDrive(const sim::World& world, std::vector<cv::Mat>& ceiling,
                 std::vector<cv::Mat>& front, std::vector<map::Scan>& scans,
                 std::array<cv::Mat, 2>& again) {
  sim::Simulation sim(world);
  sim.robot().enable(true);
  sim.robot().setVelocity(0.4);
  sim.robot().setRotVelocity(0.3);
  std::mt19937_64 rng(1);
  for (int i = 0; i < 60; ++i) {
    sim.step(1.0 / 30);
    ceiling.push_back(sim.renderCeiling().image);
    front.push_back(sim.renderFront().image);
    scans.push_back(sim::simulatedScan(world, sim.robot().truePose(), &rng));
  }
  again = {sim.renderCeiling().image, sim.renderFront().image};
}

const char* verdict(bool met) {
  return met ? "met" : "MISSED";
}

/// bench-record's throughput, CPU and size lines, each with its target.
void printRecordingFigures(const rec::McapWriter& writer, int seconds, long frames, double cpu,
                           double wall, const std::string& compression_s,
                           const rec::ImageRecording& images) {
  const double raw_mb = writer.uncompressedBytes() / 1e6, file_mb = writer.bytesWritten() / 1e6;
  std::printf(
      "bench-record: %d s of two 640x480 cameras at 30 fps + laser + SIPs at 10 Hz (%ld frames, "
      "%llu messages), %s, frames as %s\n",
      seconds, frames, static_cast<unsigned long long>(writer.messageCount()),
      compression_s.c_str(), rec::imageRecordingName(images).c_str());
  // The targets: the first recorder's, for raw frames (and jpeg): 5 x real time, 25 % of a
  // core; issue 30's for compressed frames: 35 % of a core with png (the encoder's share), png
  // at most 300 MB per minute, jpeg:90 at most 60.
  const bool png = images.coding == rec::ImageCoding::kPng;
  const bool jpeg90 = images.coding == rec::ImageCoding::kJpeg && images.jpeg_quality == 90;
  const double cpu_target = png ? 35 : 25, mb_min = file_mb * 60 / seconds;
  std::printf(
      "CPU: %.3f s for %d s recorded = %.1f %% of one core at real time (target <= %.0f "
      "%%%s: %s), %.1f x real time; wall %.2f s, %.1f MB/s of messages\n",
      cpu, seconds, 100 * cpu / seconds, cpu_target, png ? ", png's" : "",
      verdict(100 * cpu / seconds <= cpu_target), seconds / cpu, wall, raw_mb / wall);
  const int size_target = png ? 300 : jpeg90 ? 60 : 0;
  const std::string size_note = size_target == 0
                                    ? std::string()
                                    : " (target <= " + std::to_string(size_target) +
                                          " MB per minute: " + verdict(mb_min <= size_target) + ")";
  std::printf(
      "size: %.1f MB per minute in the file%s; chunk compression kept %.0f %% of the "
      "messages' %.1f MB per minute\n",
      mb_min, size_note.c_str(), 100 * file_mb / raw_mb, raw_mb * 60 / seconds);
}

}  // namespace

int runBenchRecord(int argc, char** argv, int first) {
  Args a(argc, argv, first);
  std::string seconds_s = "60", out, compression_s = "zstd", images_s = "png";
  while (!a.done() && a.error.empty()) {
    if (a.option("--seconds", &seconds_s) || a.option("--out", &out) ||
        a.option("--compression", &compression_s) || a.option("--record-images", &images_s))
      continue;
    a.error = "unknown argument " + a.peek();
  }
  int seconds = 0;
  rec::McapWriterOptions wo;
  rec::ImageRecording images;
  if (a.error.empty() && !parseInt(seconds_s, 1, 3600, seconds))
    a.error = "--seconds takes whole seconds";
  if (a.error.empty()) parseOptions(a, compression_s, images_s, wo, images);
  if (!a.error.empty()) {
    std::cerr << "waymark-cli bench-record: " << a.error << "\n";
    return kExitUsage;
  }
  const bool keep = !out.empty();  // without --out, a scratch file removed at the end
  if (!keep) out = "/tmp/waymark-bench-record-" + std::to_string(::getpid()) + ".mcap";
  // The streams of a session: two 640x480 cameras at 30 fps (the ceiling one mono, the front one
  // colour), the laser and the SIPs at 10 Hz. Frames are rendered by the simulator beforehand
  // (60 distinct frames per camera along a drive), so only recording is timed.
  sim::World world = sim::defaultWorld();
  std::vector<cv::Mat> ceiling, front;
  std::vector<map::Scan> scans;
  std::array<cv::Mat, 2> again;
  renderDrive(world, ceiling, front, scans, again);
  rec::McapWriter writer;
  Status st = writer.open(out, wo);
  rec::SessionWriter session(writer);
  session.setImages(images);
  const uint64_t t0 = epochNs();
  const double cpu0 = threadCpuSeconds();
  const auto wall0 = std::chrono::steady_clock::now();
  long frames = 0;
  for (int tick = 0; st && tick < seconds * 30; ++tick) {  // 30 Hz ticks of simulated time
    const uint64_t t = t0 + static_cast<uint64_t>(tick) * 1000000000ull / 30;
    st = session.frame("ceiling_camera", t, ceiling[tick % 60], world.ceiling_camera.info);
    if (st)
      st = session.frame("front_camera", t + 1000000, front[tick % 60], world.front_camera.info);
    frames += 2;
    if (st && tick % 3 == 0) {
      st = session.scan(t, scans[tick % 60], 0.02, 5.6, 0.1);
      if (st) st = session.odometry(t, {0.01 * tick, 0, 0}, 0.3, 0);
    }
  }
  if (st) st = writer.close();
  const double cpu = threadCpuSeconds() - cpu0;
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  if (!st) {
    std::cerr << "waymark-cli bench-record: " << st.text() << "\n";
    return kExitSomeFailed;
  }
  printRecordingFigures(writer, seconds, frames, cpu, wall, compression_s, images);
  // Seeking: open the file, then the first ceiling frame at or after 25 times spread over it.
  SeekFigures seek;
  st = measureSeeks(out,
                    images.coding == rec::ImageCoding::kRaw
                        ? bus::kImage.on("ceiling_camera")
                        : bus::kCompressedImage.on("ceiling_camera"),
                    t0, seconds, seek);
  if (!keep) ::unlink(out.c_str());
  if (!st) {
    std::cerr << "waymark-cli bench-record: seek: " << st.text() << "\n";
    return kExitSomeFailed;
  }
  std::printf(
      "seek: open %.1f ms (footer, summary, %zu chunk indexes); 25 seeks to a frame: median %.1f "
      "ms, "
      "max %.1f ms (target <= 100 ms)\n",
      seek.open_ms, seek.chunks, median(seek.ms),
      *std::max_element(seek.ms.begin(), seek.ms.end()));
  if (images.coding == rec::ImageCoding::kPng)
    printPngComparison(ceiling, front, again[0], again[1], 2 * 30 * 60);
  if (images.coding == rec::ImageCoding::kJpeg)
    printJpegComparison(ceiling, front, 2 * 30 * 60, images.jpeg_quality);
  return kExitOk;
}

}  // namespace waymark::cli
