// The console controller, part 3: the wall-target mission on the forward camera.
#include "console/controller_internal.h"

#include <cmath>

#include "common/stats.h"

namespace waymark::console {

using dev::arcos::LinkState;

// ---------------------------------------------------------------------------------------------
// The wall-target mission

bool ConsoleController::startMission(servo::ControllerKind controller) {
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
  {
    std::lock_guard<std::mutex> tk(teleop_mu_);
    held_ = false;
  }
  estop_flag_ = false;
  const servo::MissionParams base = missionTuning().mission;
  std::lock_guard<std::mutex> lk(mission_mu_);
  mission_controller_ = controller;
  servo::MissionParams p = base;
  p.servo.controller = controller;
  mission_ = std::make_unique<servo::Mission>(p);
  mission_t0_ = steadySeconds();
  mission_->start(0);
  mission_want_read_ = false;
  mission_last_nav_.clear();
  mission_view_ = {};
  mission_view_.active = true;
  mission_view_.state = mission_->state();
  mission_view_.controller = servo::controllerName(controller);
  mission_view_.history = mission_->history();
  log(LogLine::kInfo, std::string("mission: started (") + servo::controllerName(controller) + " controller)");
  return true;
}

void ConsoleController::abortMission(const std::string& why) {
  {
    std::lock_guard<std::mutex> lk(mission_mu_);
    if (!mission_ || !mission_->active()) return;
    mission_->abort(steadySeconds() - mission_t0_, why);
    mission_view_.active = false;
    mission_view_.state = mission_->state();
    mission_view_.reason = mission_->reason();
    mission_view_.history = mission_->history();
  }
  {
    std::lock_guard<std::mutex> nk(nav_mu_);
    if (nav_ && nav_->state() == plan::NavState::kActive) nav_->cancel("mission " + why);
  }
  std::lock_guard<std::mutex> rk(robot_mu_);
  if (robot_) robot_->stop();
  log(LogLine::kWarning, "mission: FAILED — " + why);
}

void ConsoleController::setMissionPaused(bool paused) {
  mission_paused_ = paused;
  if (paused) {
    std::lock_guard<std::mutex> rk(robot_mu_);
    if (robot_ && missionActive()) robot_->stop();
  }
}

ConsoleController::MissionTuning ConsoleController::missionTuning() const {
  std::lock_guard<std::mutex> lk(params_mu_);
  return {marker_params_, mission_params_};
}

void ConsoleController::setMissionTuning(const MissionTuning& t) {
  std::lock_guard<std::mutex> lk(params_mu_);
  marker_params_ = t.marker;
  mission_params_ = t.mission;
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

void ConsoleController::missionTick(const dev::CameraFrame&, const cv::Mat& gray, const marker::MarkerResult& m) {
  // Everything from other locks first: the robot thread takes robot_mu_ then mission_mu_.
  const RobotSnapshot r = robot();
  double w_now;
  {
    std::lock_guard<std::mutex> lk2(loc_mu_);
    w_now = odom_w_;
  }
  const vision::QrPipelineParams qp = params();
  // The code is read before the mission's lock is taken: a read takes tens of milliseconds, and
  // the window asks for the mission's state every refresh.
  bool want_read;
  {
    std::lock_guard<std::mutex> lk(mission_mu_);
    if (!mission_ || !mission_->active() || (mission_paused_ && mission_steps_ <= 0)) return;
    want_read = mission_want_read_;
  }
  bool read_attempted = false;
  std::string read_text;
  if (want_read && m.found && !m.inner.empty()) {
    read_attempted = true;
    const vision::PipelineTrace tr = vision::runQrPipeline(gray(m.inner), qp);
    if (!tr.decoded.empty()) read_text = tr.decoded.front().text;
  }
  std::unique_lock<std::mutex> lk(mission_mu_);
  if (!mission_ || !mission_->active()) return;
  if (mission_paused_) {
    if (mission_steps_ <= 0) return;
    --mission_steps_;
  }
  servo::MissionInput in;
  in.t = steadySeconds() - mission_t0_;
  in.have_frame = true;
  in.marker_found = m.found;
  in.marker_size_px = m.box.height;
  in.marker_centre_x_px = m.box.x + m.box.width / 2.0;
  in.read_attempted = read_attempted;
  in.read_text = read_text;
  in.estop = estop_flag_;
  in.link_ok = r.link == LinkState::kConnected;
  in.v = r.state.v_mps;
  in.w = w_now;
  using namespace dev::arcos;
  const GripperStatus g = gripperStatus(r.state);
  in.gripper_present = g.present;
  in.paddles_open = g.open;
  in.paddles_closed = g.closed;
  in.lift_up = g.lift_up;
  in.lift_down = g.lift_down;
  in.beam_broken = g.inner_beam || g.outer_beam;
  {
    std::lock_guard<std::mutex> nk(nav_mu_);
    in.nav_state = mission_last_nav_.empty() ? "" : plan::navStateName(nav_->state());
  }
  const servo::MissionOutput out = mission_->step(in);
  mission_want_read_ = out.want_read;
  mission_view_.state = mission_->state();
  mission_view_.active = mission_->active();
  mission_view_.reason = mission_->reason();
  mission_view_.read_text = mission_->readText();
  if (mission_->action())
    mission_view_.action = std::string(servo::actionName(mission_->action()->action)) + " " + mission_->action()->object;
  mission_view_.history = mission_->history();
  mission_view_.time_to_align_s = mission_->timeToAlign();
  if (out.drive) {
    mission_view_.last_v = out.v;
    mission_view_.last_w = out.w;
  }
  lk.unlock();
  if (!out.event.empty())
    log(out.state == servo::MissionState::kFailed ? LogLine::kError : LogLine::kInfo, "mission: " + out.event);
  std::lock_guard<std::mutex> rk(robot_mu_);
  if (!robot_) return;
  if (out.stop) robot_->stop();
  if (out.drive) robot_->setVelocity(out.v, out.w);
  switch (out.gripper) {
    case servo::GripperRequest::kOpen: robot_->gripper(kGripOpen); break;
    case servo::GripperRequest::kClose: robot_->gripper(kGripClose); break;
    case servo::GripperRequest::kLiftUp: robot_->gripper(kLiftUp); break;
    case servo::GripperRequest::kLiftDown: robot_->gripper(kLiftDown); break;
    case servo::GripperRequest::kNone: break;
  }
  if (out.start_goto) {
    {
      std::lock_guard<std::mutex> nk(nav_mu_);
      nav_->setGoal(out.start_goto->goal, out.start_goto->goal_yaw_deg
                                              ? std::optional<double>(*out.start_goto->goal_yaw_deg * M_PI / 180)
                                              : std::nullopt);
      goal_ = out.start_goto->goal;
    }
    std::lock_guard<std::mutex> lk3(mission_mu_);
    mission_last_nav_ = "started";
  }
}

}  // namespace waymark::console
