// The console controller, part 3: the wall-target mission on the forward camera.
#include "console/controller_internal.h"

#include <cmath>

#include "common/stats.h"

namespace waymark::console {

using dev::arcos::LinkState;

// ---------------------------------------------------------------------------------------------
// The wall-target mission

bool ConsoleController::startMission(servo::ControllerKind controller) {
  if (refuseInReplay("mission")) return false;
  bool has_front = false;
  for (const auto& c : cameras_) has_front = has_front || c->role == CameraRole::kFront;
  if (!has_front) {
    log(LogLine::kWarning, "mission refused: no forward camera");
    return false;
  }
  if (robot().link != LinkState::kConnected) {
    log(LogLine::kWarning, "mission refused: the robot link is not connected");
    return false;
  }
  link_.release();  // the mission has the wheels now
  estop_flag_ = false;
  const servo::MissionParams base = missionTuning().mission;
  std::lock_guard<std::mutex> lk(mission_mu_);
  mission_controller_ = controller;
  servo::MissionParams p = base;
  p.servo.controller = controller;
  mission_ = std::make_unique<servo::MissionDriver>(p);
  mission_t0_ = steadySeconds();
  mission_->start(0);
  mission_view_ = {};
  mission_view_.active = true;
  mission_view_.state = mission_->mission().state();
  mission_view_.controller = servo::controllerName(controller);
  mission_view_.history = mission_->mission().history();
  log(LogLine::kInfo, std::string("mission: started (") + servo::controllerName(controller) + " controller)");
  publishCommand({"mission_start", 0, 0, 0, 0, servo::controllerName(controller)});
  publishMissionEvent(0, mission_->mission().state(), "started");
  return true;
}

void ConsoleController::abortMission(const std::string& why) {
  {
    std::lock_guard<std::mutex> lk(mission_mu_);
    if (!mission_ || !mission_->active()) return;
    mission_->abort(steadySeconds() - mission_t0_, why);
    publishMissionEvent(steadySeconds() - mission_t0_, mission_->mission().state(), why);
    mission_view_.active = false;
    mission_view_.state = mission_->mission().state();
    mission_view_.reason = mission_->mission().reason();
    mission_view_.history = mission_->mission().history();
  }
  {
    std::lock_guard<std::mutex> nk(nav_mu_);
    if (nav_ && nav_->state() == plan::NavState::kActive) nav_->cancel("mission " + why);
  }
  link_.stopRobot("mission: " + why);
  log(LogLine::kWarning, "mission: FAILED — " + why);
}

void ConsoleController::setMissionPaused(bool paused) {
  mission_paused_ = paused;
  if (paused && missionActive()) link_.stopRobot("mission paused");
}

ConsoleController::MissionTuning ConsoleController::missionTuning() const {
  std::lock_guard<std::mutex> lk(params_mu_);
  return {marker_params_, mission_params_};
}

void ConsoleController::setMissionTuning(const MissionTuning& t) {
  {
    std::lock_guard<std::mutex> lk(params_mu_);
    marker_params_ = t.marker;
    mission_params_ = t.mission;
  }
  bus::ParameterChange c{"mission", {}, {}};
  c.add(marker::markerParamGroup(), t.marker).add(servo::servoParamGroup(), t.mission.servo);
  c.add(servo::missionParamGroup(), t.mission);
  bus_.publish(bus::kParametersTopic, bus::wallNs(steadySeconds()), std::move(c), bus::Delivery::kReliable);
}

void ConsoleController::publishMissionEvent(double t, servo::MissionState state, const std::string& text) {
  bus_.publish(bus::kMissionEventsTopic, bus::wallNs(steadySeconds()),
               bus::MissionEvent{t, servo::missionStateName(state), text}, bus::Delivery::kReliable);
}

bool ConsoleController::missionActive() const {
  std::lock_guard<std::mutex> lk(mission_mu_);
  return mission_view_.active;
}

MissionSnapshot ConsoleController::mission() const {
  std::lock_guard<std::mutex> lk(mission_mu_);
  MissionSnapshot m = mission_view_;
  m.paused = mission_paused_;
  return m;
}

namespace {

/// The mission's commands to the robot link and the console's navigator. Used on the forward
/// camera's thread, with no mission lock held.
class RobotActuators : public servo::MissionActuators {
 public:
  RobotActuators(RobotLink& robot, std::function<void(cv::Point2d, std::optional<double>)> go)
      : robot_(robot), go_(std::move(go)) {}
  void stop() override { robot_.stopRobot("mission"); }
  void drive(double v, double w) override { robot_.setVelocity(v, w); }
  void gripper(servo::GripperRequest r) override {
    using namespace dev::arcos;
    switch (r) {
      case servo::GripperRequest::kOpen: robot_.gripper(kGripOpen); break;
      case servo::GripperRequest::kClose: robot_.gripper(kGripClose); break;
      case servo::GripperRequest::kLiftUp: robot_.gripper(kLiftUp); break;
      case servo::GripperRequest::kLiftDown: robot_.gripper(kLiftDown); break;
      case servo::GripperRequest::kNone: break;
    }
  }
  void startGoto(cv::Point2d goal, std::optional<double> yaw) override { go_(goal, yaw); }

 private:
  RobotLink& robot_;
  std::function<void(cv::Point2d, std::optional<double>)> go_;
};

}  // namespace

void ConsoleController::missionTick(const cv::Mat& gray, const marker::MarkerResult& m) {
  // Everything from other locks first: the robot link's hooks take mission_mu_.
  const RobotSnapshot r = robot();
  servo::RobotSense sense;
  {
    std::lock_guard<std::mutex> lk2(loc_mu_);
    sense.w = odom_w_;
  }
  const vision::QrPipelineParams qp = params();
  // The code is read before the mission's lock is taken: a read takes tens of milliseconds, and
  // the window asks for the mission's state every refresh.
  bool want_read;
  {
    std::lock_guard<std::mutex> lk(mission_mu_);
    if (!mission_ || !mission_->active() || (mission_paused_ && mission_steps_ <= 0)) return;
    want_read = mission_->wantsRead();
  }
  const servo::CodeRead read = servo::MissionDriver::readCode(want_read, gray, m, qp);
  sense.estop = estop_flag_;
  sense.link_ok = r.link == LinkState::kConnected;
  sense.v = r.state.v_mps;
  const dev::arcos::GripperStatus g = dev::arcos::gripperStatus(r.state);
  sense.gripper_present = g.present;
  sense.paddles_open = g.open;
  sense.paddles_closed = g.closed;
  sense.lift_up = g.lift_up;
  sense.lift_down = g.lift_down;
  sense.beam_broken = g.inner_beam || g.outer_beam;
  sense.nav = navState();
  std::unique_lock<std::mutex> lk(mission_mu_);
  if (!mission_ || !mission_->active()) return;
  if (mission_paused_) {
    if (mission_steps_ <= 0) return;
    --mission_steps_;
  }
  const servo::MissionOutput out = mission_->step(steadySeconds() - mission_t0_, &m, read, sense);
  const servo::Mission& mi = mission_->mission();
  mission_view_.state = mi.state();
  mission_view_.active = mi.active();
  mission_view_.reason = mi.reason();
  mission_view_.read_text = mi.readText();
  if (mi.action()) mission_view_.action = std::string(servo::actionName(mi.action()->action)) + " " + mi.action()->object;
  mission_view_.history = mi.history();
  mission_view_.time_to_align_s = mi.timeToAlign();
  if (out.drive) {
    mission_view_.last_v = out.v;
    mission_view_.last_w = out.w;
  }
  const double mission_t = mi.history().empty() ? 0 : mi.history().back().t;
  lk.unlock();
  if (!out.event.empty()) {
    log(out.state == servo::MissionState::kFailed ? LogLine::kError : LogLine::kInfo, "mission: " + out.event);
    publishMissionEvent(mission_t, out.state, out.event);
  }
  RobotActuators act(link_, [this](cv::Point2d goal, std::optional<double> yaw) {
    std::lock_guard<std::mutex> nk(nav_mu_);
    nav_->setGoal(goal, yaw);
    goal_ = goal;
  });
  servo::MissionDriver::dispatch(out, act);
}

}  // namespace waymark::console
