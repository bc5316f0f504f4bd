#include "console/console_controller.h"
#include "bus/topics.h"
#include "common/last_good.h"
#include "console/controller_internal.h"
#include "console/view_topics.h"

#include <chrono>
#include <cmath>
#include <future>

#include "common/stats.h"
#include "sim/sim_nav.h"
#include "sim/simulation.h"
#include "sim/wall_trial.h"
#include "transport/pty_pair.h"

namespace waymark::console {

using dev::arcos::LinkState;

ConsoleController::ConsoleController(ConsoleOptions options)
    : opt_(std::move(options)),
      link_(bus_, opt_.robot_model, opt_.robot_params, opt_.teleop_period_ms),
      drive_(std::make_unique<RobotDrive>(link_, nav_, mission_, logFn())),
      deck_(std::make_unique<CameraDeck>(
          cameras_, sim_,
          CameraDeck::Hooks{[this] { return missionActive() || recorder_->active(); },
                            [this](const CameraOptions& ceiling, const CameraOptions& front) {
                              return replaceHardwareCameras(ceiling, front);
                            },
                            [this] { startCameras(); }})),
      tuning_(std::make_unique<TuningService>(bus_, settings_, loc_, nav_, mission_,
                                              [this] { drive_->port().parametersChanged(); })),
      sim_controls_(std::make_unique<SimControls>(sim_, link_, loc_, cameras_, logFn())),
      recorder_(std::make_unique<RecordingService>(
          bus_, RecordingService::Env{opt_.record_dir, opt_.record_images, opt_.record_min_free_mb,
                                      logFn(), [this](uint64_t t0) { return latchedTopics(t0); }})),
      survey_(std::make_unique<SurveyService>(loc_, logFn())) {
  drive_->setPort(makeLocalRobot());
  loc_.setOdometryTap([this](double t, const loc::Pose2D& odom) { survey_->odometry(t, odom); });
}

ConsoleController::~ConsoleController() {
  shutdown();
}

Status ConsoleController::start() {
  loc_.setLog([this](LogLine::Level l, const std::string& text) { log(l, text); });
  Status st = parseMount(opt_.laser_mount, laser_mount_);
  if (!st) return {st.code(), "--laser-mount: " + st.message()};
  plan::NavigatorParams np;
  // The map grows as the laser sees more; its first extent is the world's (or ±10 m).
  cv::Rect2d bounds{-10, -10, 20, 20};
  double radius = 0.26;
  // The source of the robot and its streams: each builds its port and its cameras.
  if (!opt_.replay_path.empty()) {
    opt_.simulate = false;
    st = startReplay(bounds, radius);
  } else if (!opt_.agent_url.empty()) {
    opt_.simulate = false;
    st = startRemote(bounds, radius);
  } else if (opt_.simulate) {
    st = startSimulator(bounds, radius, np);
  } else {
    startHardware();
  }
  if (!st) return st;
  nav_.configure(np, bounds, radius);
  loc::PoseParams pose = settings_.pose();
  pose.ceiling_height_m = opt_.ceiling_height_m;
  settings_.setPose(pose);

  setupMission();
  if (!opt_.fleet_url.empty()) {
    fleet_ = std::make_unique<FleetLink>(logFn());
    if (Status fs = fleet_->start({opt_.fleet_url, opt_.fleet_ca, opt_.fleet_interface}); !fs)
      return fs;
    drive_->setAlsoOnEstop([this] {
      if (const int n = fleet_->pauseAll(); n > 0)
        log(LogLine::kWarning, "E-STOP: startPause sent to " + std::to_string(n) +
                                   " fleet vehicle(s) on the broker (Resume in the Fleet panel)");
    });
  }
  drive_->port().start();
  if (!opt_.robot_port.empty()) drive_->connectRobot(opt_.robot_port, opt_.baud);
  if (!opt_.laser_port.empty()) connectLaser(opt_.laser_port);
  startCameras();
  views_.start(
      [this] {
        if (bus_.wanted(kMapViewTopic, bus::Delivery::kState))
          bus_.publish(kMapViewTopic, bus::wallNs(steadySeconds()), map(), bus::Delivery::kState);
      },
      200);
  return Status::ok();
}

Status ConsoleController::startSimulator(cv::Rect2d& bounds, double& radius,
                                         plan::NavigatorParams& np) {
  Status st;
  sim::World world = sim::defaultWorld();
  if (!opt_.world_path.empty()) {
    st = sim::loadWorld(opt_.world_path, world);
    if (!st) return st;
  }
  if (!opt_.sim_ceiling_size.empty()) {
    st = sim::setCameraResolution(world.ceiling_camera, opt_.sim_ceiling_size);
    if (!st) return st;
  }
  if (!opt_.robot_model.empty() || !opt_.robot_params.empty()) {
    dev::arcos::RobotModel m;
    st = dev::arcos::resolveRobotModel(opt_.robot_model, opt_.robot_params, m);
    if (!st) return st;
    sim::applyRobotModel(world.robot, m);
  }
  bounds = world.bounds;
  radius = world.robot.radius_m;
  np = sim::navigatorParamsFor(world);
  laser_mount_ = world.laser.mount;
  opt_.ceiling_height_m = world.ceiling_height_m;
  for (const auto& l : world.landmarks)
    loc_.landmarks().add({l.id, l.x, l.y, l.yaw_deg * M_PI / 180, l.size_m});
  st = sim_.start(world, opt_.sim_speed);
  if (!st) return st;
  log(LogLine::kInfo, "simulator: world '" + world.name + "', robot on " + sim_.robotPort() +
                          ", laser on " + sim_.laserPort());
  opt_.robot_port = sim_.robotPort();
  opt_.laser_port = sim_.laserPort();
  // The simulated cameras, rendered on the simulation thread.
  auto simChannel = [&](const std::string& name, CameraRole role, const sim::CameraSpec& spec,
                        bool ceiling) {
    CameraService& c = addCamera(name, role);
    c.setCalibration(spec.info, spec.mount);
    c.setGrab(sim_.camera(ceiling, c.simFault()));
  };
  if (world.ceiling_camera.enabled)
    simChannel("ceiling (simulated)", CameraRole::kCeiling, world.ceiling_camera, true);
  if (world.front_camera.enabled)
    simChannel("front (simulated)", CameraRole::kFront, world.front_camera, false);
  if (!world.targets.empty())
    mission_.setTuning({mission_.tuning().marker,
                        sim::wallMissionParams(world, 0, servo::ControllerKind::kProportional)});
  return Status::ok();
}

void ConsoleController::startHardware() {
  if (!opt_.landmarks_path.empty())
    loadFile("landmarks", opt_.landmarks_path,
             [this](const std::string& p) { return loc_.landmarks().load(p); });
  if (!opt_.ceiling_camera.source.empty())
    addHardwareCamera("ceiling", opt_.ceiling_camera, CameraRole::kCeiling);
  if (!opt_.front_camera.source.empty())
    addHardwareCamera("front", opt_.front_camera, CameraRole::kFront);
  if (!opt_.camera.empty())
    addHardwareCamera("camera", {opt_.camera, opt_.camera_info_path, opt_.mount},
                      CameraRole::kGeneric);
}

void ConsoleController::shutdown() {
  views_.stop();
  if (fleet_) fleet_->stop();
  if (player_) player_->stop();
  drive_->port().stop();
  for (auto& c : cameras_) c->stop();
  laser_.stop();
  link_.stop();
  sim_.stop();
  // Last, with every publisher stopped: what is queued is written, and the file is closed.
  recorder_->stopRecording();
}

// ---------------------------------------------------------------------------------------------
// Laser

void ConsoleController::connectLaser(const std::string& port) {
  LaserService::Hooks h;
  h.log = [this](LogLine::Level l, const std::string& text) { log(l, text); };
  // A scan's time is the middle of its sweep (it arrives at the end).
  h.scan = [this](const dev::scip::LaserScan& scan) {
    integrateScan(scan, steadySeconds() - 0.05);
  };
  h.lost = [this](const std::string& why) {
    drive_->cancelGoal("stopped: the laser is lost (" + why + ")");
  };
  laser_.start(port, std::move(h));
}

LaserSnapshot ConsoleController::laser() const {
  return laser_.snapshot();
}

void ConsoleController::integrateScan(const dev::scip::LaserScan& scan, double stamp_s) {
  map::Scan s;
  s.angle_min = scan.angle_min;
  s.angle_increment = scan.angle_increment;
  s.ranges_m = scan.ranges_m;
  bus_.publish(bus::kScanTopic, bus::wallNs(steadySeconds()),
               bus::LaserScan{s, scan.range_min_m, scan.range_max_m, 0.1});
  bool valid = false;
  const loc::Pose2D pose = currentPose(&valid);
  // With a ceiling camera the map is drawn in the world frame, so only once a code has fixed
  // the pose (odometry alone starts at the origin, wherever the robot stands), and only while
  // the codes agree with it: a robot that was picked up and moved would smear the map.
  if (loc_.hasCeilingCamera() && (!valid || !loc_.confident())) {
    pending_scans_.clear();  // taken at a pose the codes now dispute
    return;
  }
  const loc::Pose2D sensor = loc::compose(pose, mountPose2D(laser_mount_));
  std::vector<cv::Point2d> pts;
  for (size_t i = 0; i < s.ranges_m.size(); ++i) {
    const float r = s.ranges_m[i];
    if (!(r > scan.range_min_m) || r >= scan.range_max_m) continue;
    const double a = sensor.yaw + s.angle_min + s.angle_increment * i;
    pts.push_back({sensor.x + r * std::cos(a), sensor.y + r * std::sin(a)});
  }
  loc_.setScan(std::move(pts));
  if (!loc_.hasCeilingCamera()) {
    nav_.addScan(s, sensor);
    return;
  }
  // A robot picked up and put down shows only in the next code frame: a scan waits until a frame
  // taken after it agrees with the pose. Out of the codes' sight for a second (no pose from them
  // for a second: a busy camera's late poses still count), the odometry bridges the gap for the
  // map as it does for the pose; no scan waits over 3 s.
  const uint64_t epoch = loc_.epoch();
  while (!pending_scans_.empty() && pending_scans_.front().epoch != epoch)
    pending_scans_.pop_front();  // in doubt
  pending_scans_.push_back({stamp_s, std::move(s), sensor, epoch});
  const double confirmed = loc_.confirmedUntil();
  const bool out_of_sight = loc_.sinceMeasurementS() > 1.0;
  // Confirmed by a frame taken after the sweep's end (its stamp is the middle of 100 ms): a robot
  // moved during the sweep is seen in that frame.
  while (!pending_scans_.empty() &&
         (pending_scans_.front().stamp_s + 0.05 <= confirmed ||
          (out_of_sight && pending_scans_.front().stamp_s < stamp_s - 1.0) ||
          pending_scans_.front().stamp_s < stamp_s - 3.0)) {
    nav_.addScan(pending_scans_.front().scan, pending_scans_.front().sensor);
    pending_scans_.pop_front();
  }
}

// ---------------------------------------------------------------------------------------------
// Map, localization, navigation

bool ConsoleController::loadFile(const std::string& what, const std::string& path,
                                 const std::function<Status(const std::string&)>& load) {
  const LastGoodResult r = loadKeepingLastGood(path, opt_.last_good_dir, load);
  if (r.status) return true;
  if (r.used_copy) {
    log(LogLine::kError, what + ": " + r.status.text() + " — using the last good copy (" +
                             r.copy_path + "); " + path + " is left as it is");
    return true;
  }
  log(LogLine::kError, what + ": " + r.status.text() + " (no good copy of it was kept)");
  return false;
}

int ConsoleController::relocalizations() const {
  return loc_.relocalizations();
}
int ConsoleController::odometryResets() const {
  return loc_.odometryResets();
}
loc::Pose2D ConsoleController::currentPose(bool* valid) const {
  return loc_.pose(valid);
}

MapSnapshot ConsoleController::map() const {
  MapSnapshot m;
  m.ceiling_height_m = opt_.ceiling_height_m;
  loc_.fill(m);
  nav_.fill(m);
  // A survey's codes, with their uncertainty and whether they still want views.
  const SurveyService::View sv = survey_->view();
  if (sv.result && sv.result->status)
    for (const survey::SurveyedCode& c : sv.result->codes)
      m.survey.push_back({c.landmark, c.covariance, !c.advice.empty(), c.anchored});
  m.colour = drive_->activeRobot();
  drive_->port().fillOthers(m);
  if (fleet_) {
    // The fleet's vehicles after the console's own robots, each in its colour, with what is left
    // of its order: the base to its decision point, then the horizon.
    const double now = steadySeconds();
    const int first = static_cast<int>(m.others.size()) + 1;
    for (const fleet::FleetVehicle& v : fleet_->vehicles()) {
      if (!v.has_position) continue;
      map::OtherRobot o;
      o.name = v.serial;
      o.pose = {v.x, v.y, v.theta};
      o.live =
          v.connection != "CONNECTIONBROKEN" && v.connection != "OFFLINE" && now - v.heard_s < 2;
      o.colour = first + v.colour - 1;
      std::vector<cv::Point2d>* line = &o.base;
      line->push_back({v.x, v.y});
      for (const fleet::FleetNode& n : v.nodes) {
        if (!n.has_position) continue;
        if (!n.released && line == &o.base) {
          o.horizon.push_back(o.base.back());
          line = &o.horizon;
        }
        line->push_back({n.x, n.y});
      }
      if (o.base.size() < 2) o.base.clear();
      m.others.push_back(std::move(o));
    }
  }
  return m;
}

plan::NavState ConsoleController::navState() const {
  return nav_.state();
}

// ---------------------------------------------------------------------------------------------
// Log

void ConsoleController::log(LogLine::Level level, const std::string& text) {
  const double now = steadySeconds();
  bus::LogLine l;
  l.level = level == LogLine::kError     ? bus::LogLine::kError
            : level == LogLine::kWarning ? bus::LogLine::kWarn
                                         : bus::LogLine::kInfo;
  l.text = text;
  {
    std::lock_guard<std::mutex> lk(log_mu_);
    l.seq = ++log_seq_;
    log_.push_back({now, level, text, l.seq});
    if (log_.size() > 2000) log_.pop_front();
  }
  bus_.publish(bus::kLogTopic, bus::wallNs(now), std::move(l), bus::Delivery::kReliable);
}

std::vector<LogLine> ConsoleController::takeLog() {
  std::lock_guard<std::mutex> lk(log_mu_);
  std::vector<LogLine> out(log_.begin(), log_.end());
  log_.clear();
  return out;
}

}  // namespace waymark::console
