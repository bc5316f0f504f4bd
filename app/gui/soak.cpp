#include "gui/soak.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include <QApplication>
#include <QDir>
#include <QImage>
#include <QKeyEvent>
#include <QPainter>
#include <QToolButton>

#include "arcos/messages.h"
#include "common/json.h"
#include "common/stats.h"
#include "gui/main_window.h"
#include "sim/sim_robot.h"
#include "sim/world.h"
#include "vision/pipeline_profile.h"

#include <X11/Xlib.h>
#include <X11/extensions/XTest.h>
#include <X11/keysym.h>
#undef KeyPress  // Xlib's event-type macros would shadow QEvent's names below
#undef KeyRelease

namespace waymark::gui {
namespace {

double rssMb() {
  std::ifstream f("/proc/self/statm");
  long pages = 0, resident = 0;
  f >> pages >> resident;
  return resident * double(sysconf(_SC_PAGESIZE)) / 1e6;
}

}  // namespace

const char* SoakDriver::kindName(int k) {
  static const char* names[] = {"goal",        "mission", "teleop", "robot_cable",
                                "laser_cable", "noise",   "params"};
  return k >= 0 && k < kKinds ? names[k] : "?";
}

SoakDriver::SoakDriver(MainWindow& window, console::ConsoleController& controller,
                       SoakOptions options)
    : w_(window),
      c_(controller),
      opt_(std::move(options)),
      rng_(opt_.seed),
      estop_seed_(opt_.seed * 7919 + 1) {}

SoakDriver::~SoakDriver() {
  stop_ = true;
  if (estop_thread_.joinable()) estop_thread_.join();
  if (log_sub_) c_.messageBus().unsubscribe(log_sub_);
  if (csv_) std::fclose(csv_);
}

double SoakDriver::elapsed() const {
  return steadySeconds() - t0_;
}

double SoakDriver::limitS(double normal) const {
  // A short soak (the CI share) still goes through every kind of action in its first cycle; a
  // calm one runs fewer kinds, and gives a mission the time to finish.
  return std::min(normal, std::max(calm() ? 45.0 : 6.0, opt_.minutes * 60 / 5));
}

void SoakDriver::start() {
  QDir().mkpath(QString::fromStdString(opt_.out_dir));
  csv_ = std::fopen((opt_.out_dir + "/samples.csv").c_str(), "w");
  if (csv_) std::fprintf(csv_, "t_s,rss_mb,ui_stall_max_ms,action\n");
  log_sub_ = c_.messageBus().subscribe({bus::kLogTopic}, 256);
  t0_ = steadySeconds();
  next_action_at_ = 3;  // the handshake and the first code
  if (calm() && c_.recorder().startRecording()) recording_ = c_.recorder().recording().path;
  w_.resetUiStats();
  w_.activateWindow();  // the keyboard's focus, as an operator's click gives it
  x_keys_ = QGuiApplication::platformName() == "xcb";
  w_.setTickObserver([this](double late) {
    // Start-up (the first layout, the map's first render, the handshake) is not normal use: its
    // worst stall is reported on its own.
    if (elapsed() < kWarmupS)
      startup_stall_ = std::max(startup_stall_, late);
    else
      stalls_.push_back(late);
    second_stall_ = std::max(second_stall_, late);
  });
  connect(&step_timer_, &QTimer::timeout, this, &SoakDriver::step);
  connect(&sample_timer_, &QTimer::timeout, this, &SoakDriver::sample);
  step_timer_.start(100);
  sample_timer_.start(1000);
  if (!calm()) estop_thread_ = std::thread([this] { estopLoop(); });
}

void SoakDriver::readLog() {
  bus::Message m;
  while (log_sub_ && log_sub_->wait(m, 0)) {
    const auto* l = m.as<bus::LogLine>();
    if (!l) continue;
    ++log_lines_;
    const double t = elapsed();
    if (still_since_ >= 0 && l->text.find("relocaliz") != std::string::npos)
      ++relocalized_while_still_;
    if (l->level == bus::LogLine::kInfo) continue;
    logged_.push_back({t, l->level >= bus::LogLine::kError,
                       cur_                ? kindName(cur_->kind)
                       : still_since_ >= 0 ? "standing still"
                                           : "between actions",
                       l->text});
  }
}

void SoakDriver::postKey(int key, bool press) {
  // Into the window, as the keyboard's events arrive: through its event filter, its E-STOP
  // and teleop keys.
  QCoreApplication::postEvent(
      &w_, new QKeyEvent(press ? QEvent::KeyPress : QEvent::KeyRelease, key, Qt::NoModifier));
}

void SoakDriver::estopLoop() {
  // Through the X server when there is one (XTest: the press reaches the console as a keyboard's
  // does, to its key watcher and its window alike); posted into the window otherwise.
  Display* dpy = x_keys_ ? XOpenDisplay(nullptr) : nullptr;
  int ev = 0, err = 0, major = 0, minor = 0;
  if (dpy && !XTestQueryExtension(dpy, &ev, &err, &major, &minor)) {
    XCloseDisplay(dpy);
    dpy = nullptr;
  }
  x_keys_ = dpy != nullptr;
  std::mt19937_64 rng(estop_seed_);
  const double mean = std::min(40.0, std::max(4.0, opt_.minutes * 60 / 5));
  std::uniform_real_distribution<double> gap(0.5 * mean, 1.5 * mean);
  int n = 0;
  double next = steadySeconds() + 4 + gap(rng) / 2;
  while (!stop_) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    if (steadySeconds() < next) continue;
    Press p;
    p.link_up = c_.robot().link == dev::arcos::LinkState::kConnected;
    // Escape, Space and (through the X server) a click on the E-STOP button, in turn.
    p.source = n++ % (dpy ? 3 : 2);
    const int key = p.source == 1 ? Qt::Key_Space : Qt::Key_Escape;
    if (dpy && p.source == 2) {
      const uint64_t at = estop_button_at_;
      XTestFakeMotionEvent(dpy, -1, int(at & 0xFFFFFFFF), int(at >> 32), CurrentTime);
      XFlush(dpy);
      std::this_thread::sleep_for(std::chrono::milliseconds(20));  // the hand is there
      p.t0 = steadySeconds();
      XTestFakeButtonEvent(dpy, 1, True, CurrentTime);
      XFlush(dpy);
      XTestFakeButtonEvent(dpy, 1, False, 80);
      XFlush(dpy);
    } else if (dpy) {
      const unsigned code = XKeysymToKeycode(dpy, key == Qt::Key_Space ? XK_space : XK_Escape);
      p.t0 = steadySeconds();
      XTestFakeKeyEvent(dpy, code, True, CurrentTime);
      XFlush(dpy);
      XTestFakeKeyEvent(dpy, code, False, 60);  // released 60 ms later, as a finger does
      XFlush(dpy);
    } else {
      p.t0 = steadySeconds();
      postKey(key, true);
      postKey(key, false);
    }
    {
      std::lock_guard<std::mutex> lk(press_mu_);
      pending_.push_back(p);
    }
    next = steadySeconds() + gap(rng);
  }
  if (dpy) XCloseDisplay(dpy);
}

void SoakDriver::matchPresses() {
  std::lock_guard<std::mutex> lk(press_mu_);
  const double now = steadySeconds();
  for (auto it = pending_.begin(); it != pending_.end();) {
    for (const auto& s : c_.drive().sentCommandsSince(it->t0))
      if (s.cmd == dev::arcos::kEStop) {
        it->wire_ms = (s.t - it->t0) * 1000;
        break;
      }
    if (it->wire_ms >= 0 || now - it->t0 > 2.0) {
      presses_.push_back(*it);
      if (it->wire_ms >= 0) motors_on_at_ = now + 1.5;  // the operator re-arms, as the banner asks
      it = pending_.erase(it);
    } else {
      ++it;
    }
  }
}

void SoakDriver::begin(Kind k) {
  Action a;
  a.kind = k;
  a.start = elapsed();
  a.collisions_at_start = c_.sim().simCollisions();
  ++started_[k];
  std::uniform_real_distribution<double> u(0, 1);
  switch (k) {
    case kGoal: {
      const sim::World* world = c_.sim().simWorld();
      if (!world) return;
      const cv::Rect2d b = world->bounds;
      cv::Point2d g;
      for (int tries = 0; tries < 200; ++tries) {
        g = {b.x + 0.8 + u(rng_) * (b.width - 1.6), b.y + 0.8 + u(rng_) * (b.height - 1.6)};
        if (sim::worldClearance(*world, g) >= 0.7) break;
      }
      c_.drive().setGoal(g);
      a.deadline = a.start + limitS(90);
      break;
    }
    case kMission:
      c_.drive().cancelGoal("soak: a wall mission next");
      c_.sim().placeBeforeTarget(0.8 + u(rng_) * 0.8, (u(rng_) - 0.5) * 0.4, (u(rng_) - 0.5) * 20);
      a.end_at = a.start + 1.0;  // start once the pose has settled on the new place
      a.deadline = a.start + limitS(120);
      break;
    case kTeleop: {
      // Turns on the spot, or a short drive where the way is clear (teleop into a wall is the
      // operator's doing, not navigation's).
      const auto truth = c_.sim().simTruePose();
      const sim::World* world = c_.sim().simWorld();
      std::vector<int> keys = {Qt::Key_Left, Qt::Key_Right};
      if (truth && world) {
        const cv::Point2d p(truth->x, truth->y), ahead(std::cos(truth->yaw), std::sin(truth->yaw));
        const double r = c_.drive().robotModel().radiusM() + 0.15;
        if (sim::worldClearance(*world, p + 0.6 * ahead) > r) keys.push_back(Qt::Key_Up);
        if (sim::worldClearance(*world, p - 0.6 * ahead) > r) keys.push_back(Qt::Key_Down);
      }
      a.key = keys[std::uniform_int_distribution<size_t>(0, keys.size() - 1)(rng_)];
      c_.drive().cancelGoal("soak: teleop");
      postKey(a.key, true);
      a.end_at = a.start + 0.5 + u(rng_);
      break;
    }
    case kRobotCable:
      c_.sim().setRobotCableCut(true);
      a.end_at = a.start + 2 + 2 * u(rng_);
      break;
    case kLaserCable:
      c_.sim().setLaserCableCut(true);
      a.end_at = a.start + 3;
      break;
    case kNoise:
      c_.sim().setRobotCableNoise(1e-3);
      a.end_at = a.start + limitS(10);
      break;
    case kParams: {
      // A tweak an operator would try: one numeric row, within 20 % of where it is.
      vision::QrPipelineParams p = c_.tuning().params();
      a.restore = p;
      std::vector<ParamRow> rows;
      for (auto& r : vision::pipelineParamTable().bind(p))
        if (r.info.unit != "enum" && r.info.unit != "bool") rows.push_back(std::move(r));
      const ParamRow& row = rows[std::uniform_int_distribution<size_t>(0, rows.size() - 1)(rng_)];
      row.set(clampToSpec(row.info, row.get() * (0.8 + 0.4 * u(rng_))));
      c_.tuning().setParams(p);
      a.end_at = a.start + 5;
      break;
    }
    case kKinds:
      break;
  }
  cur_ = a;
}

void SoakDriver::finish(const std::string& outcome) {
  Action& a = *cur_;
  switch (a.kind) {
    case kTeleop:
      postKey(a.key, false);
      break;
    case kRobotCable:
      c_.sim().setRobotCableCut(false);
      break;
    case kLaserCable:
      c_.sim().setLaserCableCut(false);
      break;
    case kNoise:
      c_.sim().setRobotCableNoise(0);
      break;
    case kParams:
      if (a.restore) c_.tuning().setParams(*a.restore);
      break;
    default:
      break;
  }
  if (a.kind == kGoal || a.kind == kMission)
    nav_collisions_ += c_.sim().simCollisions() - a.collisions_at_start;
  ++outcomes_[a.kind][outcome];
  cur_.reset();
  next_action_at_ = elapsed() + 1 + std::uniform_real_distribution<double>(0, 3)(rng_);
}

void SoakDriver::step() {
  if (ended_) return;
  const double t = elapsed();
  matchPresses();
  readLog();
  if (motors_on_at_ > 0 && steadySeconds() >= motors_on_at_) {
    motors_on_at_ = -1;
    c_.drive().enableMotors(true);
  }
  if (const int col = c_.sim().simCollisions(); col > collisions_seen_) {
    // Where and in what each collision happened, for the report: the pose and what drove.
    collisions_seen_ = col;
    const auto truth = c_.sim().simTruePose();
    char what[200];
    std::snprintf(what, sizeof what, "%.1f s, during %s%s%s, robot at (%.2f, %.2f) m, %.0f°", t,
                  cur_ ? kindName(cur_->kind) : "no action", c_.missionActive() ? " in " : "",
                  c_.missionActive() ? servo::missionStateName(c_.mission().state) : "",
                  truth ? truth->x : 0.0, truth ? truth->y : 0.0,
                  truth ? truth->yaw * 180 / M_PI : 0.0);
    collision_notes_.push_back(what);
  }
  if (!estop_button_)
    estop_button_ = w_.findChild<QToolButton*>("estop");  // looked up once, not every step
  if (auto* b = estop_button_) {
    // Where the E-STOP button is on the screen, for the presses' thread.
    const QPoint g = b->mapToGlobal(b->rect().center());
    estop_button_at_ = uint64_t(uint32_t(g.x())) | uint64_t(uint32_t(g.y())) << 32;
  }
  const auto cam = c_.cameras().camera();
  if (cam.seq != last_frame_seq_ && cam.latency_ms > 0) latencies_.push_back(cam.latency_ms);
  last_frame_seq_ = cam.seq;
  if (t >= opt_.minutes * 60) {
    endSoak();
    return;
  }
  // The calm script's second half is still, however long its last action took on a busy machine.
  if (calm() && t >= opt_.minutes * 30) cutAction("the robot stands still from here");
  if (cur_) {
    Action& a = *cur_;
    if (a.kind == kGoal) {
      const plan::NavState nav = c_.navState();
      if (nav == plan::NavState::kActive)
        a.seen_active = true;
      else if (a.seen_active || t - a.start > 3)
        finish(plan::navStateName(nav));
      if (cur_ && t > a.deadline) {
        c_.drive().cancelGoal("soak: time limit");
        finish("time limit");
      }
    } else if (a.kind == kMission) {
      if (!a.started && t >= a.end_at) {
        a.started = true;
        const auto kind = std::uniform_int_distribution<int>(0, 1)(rng_)
                              ? servo::ControllerKind::kPaper
                              : servo::ControllerKind::kProportional;
        // Refused (no link, say): no mission ran, so none has to end; counted as an outcome.
        if (!c_.drive().startMission(kind)) finish("refused");
      } else if (a.started) {
        if (t > a.deadline && c_.missionActive()) c_.drive().abortMission("soak: time limit");
        if (!c_.missionActive()) {
          const auto m = c_.mission();
          const std::string state = servo::missionStateName(m.state);
          mission_endings_.push_back(state + ": " + (m.reason.empty() ? m.action : m.reason));
          finish(state);
        }
      }
    } else if (t >= a.end_at) {
      finish("done");
    }
    return;
  }
  // The calm script drives for its first half (recording its first minute), then leaves the robot
  // standing.
  if (calm() && t >= std::min(opt_.minutes * 30, 60.0) && c_.recorder().active())
    c_.recorder().stopRecording();  // a minute of it: a PNG recording takes about 1 GB a minute
  if (calm() && t >= opt_.minutes * 30) {
    if (still_since_ < 0) still_since_ = t;
    return;
  }
  if (t < next_action_at_) return;
  Kind k;
  while (first_cycle_ < kKinds && !scripted(static_cast<Kind>(first_cycle_))) ++first_cycle_;
  if (first_cycle_ < kKinds) {
    k = static_cast<Kind>(first_cycle_++);
  } else {
    // Goals and missions most, then teleop and parameter edits, faults least.
    double weights[kKinds] = {4, 3, 2, 1, 1, 1, 2};
    for (int i = 0; i < kKinds; ++i)
      if (!scripted(static_cast<Kind>(i))) weights[i] = 0;
    k = static_cast<Kind>(
        std::discrete_distribution<int>(std::begin(weights), std::end(weights))(rng_));
  }
  begin(k);
}

void SoakDriver::sample() {
  if (ended_) return;
  const Sample s{elapsed(), rssMb(), second_stall_};
  second_stall_ = 0;
  samples_.push_back(s);
  if (csv_) {
    std::fprintf(csv_, "%.1f,%.2f,%.1f,%s\n", s.t, s.rss_mb, s.stall_ms,
                 cur_ ? kindName(cur_->kind) : "");
    std::fflush(csv_);
  }
}

void SoakDriver::cutAction(const std::string& why) {
  if (!cur_) return;
  if (cur_->kind == kGoal) c_.drive().cancelGoal("soak: " + why);
  if (cur_->kind == kMission && c_.missionActive()) {
    c_.drive().abortMission("soak: " + why);
    const auto m = c_.mission();
    mission_endings_.push_back(std::string(servo::missionStateName(m.state)) + ": " + m.reason);
  }
  finish(why);
}

void SoakDriver::endSoak() {
  ended_ = true;
  stop_ = true;
  if (estop_thread_.joinable()) estop_thread_.join();
  cutAction("the soak ended");
  // Presses still waiting get their last chance to be seen on the wire.
  QCoreApplication::processEvents();
  {
    std::lock_guard<std::mutex> lk(press_mu_);
    for (const auto& p : pending_) presses_.push_back(p);
    pending_.clear();
  }
  if (c_.recorder().active()) c_.recorder().stopRecording();
  readLog();
  w_.setTickObserver({});
  writeReport();
  w_.close();
}

}  // namespace waymark::gui
