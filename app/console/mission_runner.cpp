#include "console/mission_runner.h"

#include "bus/topics.h"
#include "common/stats.h"
#include "console/parameter_tables.h"
#include "console/view_topics.h"

namespace waymark::console {

namespace {

/// The mission's commands to the robot link, and its goto to navigation. Used on the forward
/// camera's thread, with no mission lock held.
class LinkActuators : public servo::MissionActuators {
 public:
  using Log = std::function<void(LogLine::Level, const std::string&)>;
  LinkActuators(RobotLink& robot, const std::function<void(cv::Point2d, std::optional<double>)>& go,
                Log log)
      : robot_(robot), go_(go), log_(std::move(log)) {}
  void stop() override { robot_.stopRobot("mission"); }
  void drive(double v, double w) override { robot_.drive(v, w); }
  // A gripper command refused is told; the mission then fails on the switches it waits for.
  void gripper(servo::GripperRequest r) override {
    if (const Status st = robot_.gripper(dev::arcos::gripperCommandFor(r)); !st)
      log_(LogLine::kWarning, "mission: gripper command refused: " + st.text());
  }
  void startGoto(cv::Point2d goal, std::optional<double> yaw) override {
    if (go_) go_(goal, yaw);
  }

 private:
  RobotLink& robot_;
  const std::function<void(cv::Point2d, std::optional<double>)>& go_;
  Log log_;
};

}  // namespace

void MissionRunner::event(double t, servo::MissionState state, const std::string& text) {
  bus_.publish(bus::kMissionEventsTopic, bus::wallNs(steadySeconds()),
               bus::MissionEvent{t, servo::missionStateName(state), text},
               bus::Delivery::kReliable);
}

void MissionRunner::publishView() {
  bus_.publish(kMissionViewTopic, bus::wallNs(steadySeconds()), snapshot(), bus::Delivery::kState);
}

void MissionRunner::start(servo::ControllerKind controller) {
  estop_ = false;
  servo::MissionParams p = tuning().mission;
  p.servo.controller = controller;
  servo::MissionState first;
  {
    std::lock_guard<std::mutex> lk(mu_);
    driver_ = std::make_unique<servo::MissionDriver>(p);
    t0_ = steadySeconds();
    driver_->start(0);
    view_ = {};
    view_.active = true;
    view_.state = driver_->mission().state();
    view_.controller = servo::controllerName(controller);
    view_.history = driver_->mission().history();
    first = view_.state;
  }
  publishView();
  log(LogLine::kInfo,
      std::string("mission: started (") + servo::controllerName(controller) + " controller)");
  event(0, first, "started");
}

void MissionRunner::abort(const std::string& why) {
  {
    std::lock_guard<std::mutex> lk(mu_);
    if (!driver_ || !driver_->active()) return;
    const double t = steadySeconds() - t0_;
    driver_->abort(t, why);
    event(t, driver_->mission().state(), why);
    view_.active = false;
    view_.state = driver_->mission().state();
    view_.reason = driver_->mission().reason();
    view_.history = driver_->mission().history();
  }
  publishView();
  if (env_.cancel_navigation) env_.cancel_navigation("mission " + why);
  link_.stopRobot("mission: " + why);
  // Ended from outside, by an operator, an E-STOP or a lost link: whoever ended it said so (the
  // E-STOP and the loss have their own lines), so this is no alarm of its own.
  log(LogLine::kInfo, "mission: FAILED — " + why);
}

void MissionRunner::estop() {
  estop_ = true;
  abort("e-stop");
}

void MissionRunner::setPaused(bool paused) {
  paused_ = paused;
  publishView();
  if (paused && active()) link_.stopRobot("mission paused");
}

MissionRunner::Tuning MissionRunner::tuning() const {
  std::lock_guard<std::mutex> lk(tuning_mu_);
  return tuning_;
}

void MissionRunner::setTuning(const Tuning& t) {
  {
    std::lock_guard<std::mutex> lk(tuning_mu_);
    tuning_ = t;
  }
  bus_.publish(bus::kParametersTopic, bus::wallNs(steadySeconds()),
               bus::ParameterChange::of(missionTable(), t), bus::Delivery::kReliable);
}

bool MissionRunner::active() const {
  std::lock_guard<std::mutex> lk(mu_);
  return view_.active;
}

MissionSnapshot MissionRunner::snapshot() const {
  std::lock_guard<std::mutex> lk(mu_);
  MissionSnapshot m = view_;
  m.paused = paused_;
  return m;
}

void MissionRunner::tick(const cv::Mat& gray, const marker::MarkerResult& m) {
  // The code is read before the mission's lock is taken: a read takes tens of milliseconds, and
  // the window asks for the mission's state every refresh.
  bool want_read;
  {
    std::lock_guard<std::mutex> lk(mu_);
    if (!driver_ || !driver_->active() || (paused_ && steps_ <= 0)) return;
    want_read = driver_->wantsRead();
  }
  // The senses from the other services first, with no lock of this one held.
  servo::RobotSense sense = env_.sense ? env_.sense() : servo::RobotSense{};
  sense.estop = estop_;
  const vision::QrPipelineParams qp = env_.pipeline ? env_.pipeline() : vision::QrPipelineParams{};
  const servo::CodeRead read = servo::MissionDriver::readCode(want_read, gray, m, qp);
  std::unique_lock<std::mutex> lk(mu_);
  if (!driver_ || !driver_->active()) return;
  if (paused_) {
    if (steps_ <= 0) return;
    --steps_;
  }
  const servo::MissionOutput out = driver_->step(steadySeconds() - t0_, &m, read, sense);
  const servo::Mission& mi = driver_->mission();
  view_.state = mi.state();
  view_.active = mi.active();
  view_.reason = mi.reason();
  view_.read_text = mi.readText();
  if (mi.action()) view_.action = servo::describeAction(*mi.action());
  view_.history = mi.history();
  view_.time_to_align_s = mi.timeToAlign();
  if (out.drive) {
    view_.last_v = out.v;
    view_.last_w = out.w;
  }
  const double mission_t = mi.history().empty() ? 0 : mi.history().back().t;
  lk.unlock();
  publishView();
  if (!out.event.empty()) {
    log(out.state == servo::MissionState::kFailed ? LogLine::kError : LogLine::kInfo,
        "mission: " + out.event);
    event(mission_t, out.state, out.event);
  }
  LinkActuators act(link_, env_.go, [this](LogLine::Level l, const std::string& s) { log(l, s); });
  servo::MissionDriver::dispatch(out, act);
}

}  // namespace waymark::console
