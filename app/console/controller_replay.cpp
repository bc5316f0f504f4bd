// The console controller, replay: the console opened on a recording (waymark --replay FILE).
// A rec::Player plays it on a timeline; its frames go through the cameras' own loops (so the
// pipeline runs on them with the settings of now), its odometry, scans and ground truth into
// localization and the map. Robot commands are refused (the replay's port, replay_robot.h). Each
// ceiling frame is scored against what the recording says was decoded then (rec::ReplayScore),
// and the score starts again when a setting changes.
#include <set>

#include "common/stats.h"
#include "console/controller_internal.h"
#include "console/replay_robot.h"
#include "sim/world.h"

namespace waymark::console {

/// A recording's streams, or a remote robot's, into the console.
class ConsoleController::FeedSink : public rec::PlayerSink {
 public:
  explicit FeedSink(ConsoleController& c) : c_(c) {}
  void frame(const std::string& camera, uint64_t stamp_ns, const cv::Mat& image,
             const loc::CameraInfo& info) override {
    for (auto& c : c_.cameras_)
      if (c->busName() == camera) c->feedReplay(stamp_ns, image, info);
  }
  void odometry(uint64_t stamp_ns, const rec::Pose2D& pose, double v, double) override {
    c_.loc_.odometry(stamp_ns * 1e-9, pose, v);
    c_.loc_.notePose(c_.loc_.pose());
  }
  void scan(uint64_t stamp_ns, const rec::LaserScan& s) override {
    dev::scip::LaserScan scan;
    scan.angle_min = s.angle_min;
    scan.angle_increment = s.angle_increment;
    scan.range_min_m = s.range_min;
    scan.range_max_m = s.range_max;
    scan.ranges_m = s.ranges;
    c_.integrateScan(scan, stamp_ns * 1e-9);
  }
  void truth(uint64_t, const rec::Pose2D& pose) override { c_.loc_.setTruth(pose); }
  void jumped(uint64_t) override {
    // The pose starts again from the next ceiling code there; the track is not drawn across.
    c_.loc_.restart();
  }

 private:
  ConsoleController& c_;
};

Status ConsoleController::useReferenceWorld(sim::World& world, cv::Rect2d& bounds,
                                            double& robot_radius_m) {
  world = sim::defaultWorld();
  if (!opt_.world_path.empty()) {
    if (Status st = sim::loadWorld(opt_.world_path, world); !st) return st;
  }
  // Its codes' positions, its ceiling, its sensors' mounts.
  bounds = world.bounds;
  robot_radius_m = world.robot.radius_m;
  laser_mount_ = world.laser.mount;
  opt_.ceiling_height_m = world.ceiling_height_m;
  for (const auto& l : world.landmarks)
    loc_.landmarks().add({l.id, l.x, l.y, l.yaw_deg * M_PI / 180, l.size_m});
  feed_sink_ = std::make_unique<FeedSink>(*this);
  return Status::ok();
}

CameraService& ConsoleController::addFedCamera(const std::string& bus_name, const std::string& how,
                                               const sim::World& world) {
  const CameraRole role = bus_name == "ceiling_camera" ? CameraRole::kCeiling
                          : bus_name == "front_camera" ? CameraRole::kFront
                                                       : CameraRole::kGeneric;
  CameraService& c = addCamera(bus_name + " (" + how + ")", role);
  // The calibration comes with the frames.
  c.setCalibration(
      {}, role == CameraRole::kFront ? world.front_camera.mount : world.ceiling_camera.mount);
  c.useReplayFeed(bus_name);
  return c;
}

Status ConsoleController::startReplay(cv::Rect2d& bounds, double& robot_radius_m) {
  sim::World world;
  if (Status st = useReferenceWorld(world, bounds, robot_radius_m); !st) return st;
  player_ = std::make_unique<rec::Player>();
  if (Status st = player_->open(opt_.replay_path); !st) return st;
  for (const std::string& p : player_->problems()) log(LogLine::kWarning, "replay: " + p);
  replay_score_ = std::make_unique<rec::ReplayScore>(player_->recorded());
  for (const std::string& camera : player_->cameras()) addFedCamera(camera, "replay", world);
  // The replay drives no robot: its port refuses the commands (set before the player's thread
  // starts, as nothing replaces the port once the streams flow).
  drive_->setPort(std::make_unique<ReplayRobot>(makeLocalRobot(), logFn()));
  player_->start(*feed_sink_);
  const rec::PlayerState s = player_->state();
  char buf[160];
  std::snprintf(
      buf, sizeof buf,
      "replay: %zu camera(s), %.1f s, %zu frames, recorded with '%s' — robot commands are disabled",
      player_->cameras().size(), (s.end_ns - s.start_ns) * 1e-9, player_->frameTimes().size(),
      player_->recorded().settings.c_str());
  log(LogLine::kInfo, "replay of " + opt_.replay_path);
  log(LogLine::kInfo, buf);
  return Status::ok();
}

void ConsoleController::scoreReplayFrame(uint64_t stamp_ns, const vision::PipelineTrace& trace,
                                         const loc::PoseEstimate* pose, double ms, uint64_t gen) {
  if (!replay_score_) return;
  std::set<std::string> now;
  for (const auto& d : trace.decoded) now.insert(d.text);
  std::lock_guard<std::mutex> lk(replay_mu_);
  // The first frame's settings are the ones the score counts (the console's start sets the
  // ceiling's height after the replay opens).
  if (!score_gen_) score_gen_ = gen;
  if (gen < *score_gen_) return;  // decoded with settings since replaced
  if (gen > *score_gen_) {
    score_gen_ = gen;
    replay_score_->clear();
    log(LogLine::kInfo, "replay: the settings changed — the score starts again");
  }
  replay_score_->frame(stamp_ns, now,
                       pose && pose->status ? std::optional<rec::Pose2D>(pose->pose) : std::nullopt,
                       ms);
  replay_frame_ = {};
  replay_frame_.stamp_ns = stamp_ns;
  replay_frame_.now.assign(now.begin(), now.end());
  const auto& then = player_->recorded().codes;
  if (const auto it = then.find(stamp_ns); it != then.end())
    replay_frame_.then.assign(it->second.begin(), it->second.end());
}

ConsoleController::ReplaySnapshot ConsoleController::replay() const {
  ReplaySnapshot r;
  if (!player_) return r;
  r.active = true;
  r.player = player_->state();
  std::lock_guard<std::mutex> lk(replay_mu_);
  r.score = replay_score_->summary();
  r.frame = replay_frame_;
  return r;
}

}  // namespace waymark::console
