// The mission runner: the wall-target mission on the forward camera, as a service of its own. It
// owns the mission (core's MissionDriver, the operator's path and the experiment's), its state,
// its tunables and its lock; it commands the robot through the robot link, reads the robot's
// senses and hands goto over to navigation through the console, and puts its events on the bus.
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "bus/bus.h"
#include "console/robot_link.h"
#include "marker/pink_border.h"
#include "servo/mission_driver.h"

namespace waymark::console {

struct MissionSnapshot {
  servo::MissionState state = servo::MissionState::kIdle;
  bool active = false, paused = false;
  std::string controller, reason, read_text, action;
  std::vector<servo::MissionEvent> history;
  double time_to_align_s = -1;
  double last_v = 0, last_w = 0;  // the last motion the mission commanded
  double size_error_px = 0, centre_error_px = 0;
};

class MissionRunner {
 public:
  /// The mission's tunables: border segmentation (applies from the next frame) and the servo and
  /// mission rows (from the next start).
  struct Tuning {
    marker::MarkerParams marker;
    servo::MissionParams mission;
  };
  /// What a mission needs from the rest of the console.
  struct Env {
    std::function<void(LogLine::Level, const std::string&)> log;
    /// The robot's senses now: link, velocities, gripper, navigation's state (no E-STOP: the
    /// runner keeps that).
    std::function<servo::RobotSense()> sense;
    /// The settings the code is read with.
    std::function<vision::QrPipelineParams()> pipeline;
    /// Hands the robot over to navigation (ACT's goto).
    std::function<void(cv::Point2d, std::optional<double>)> go;
    /// A navigation the mission started is cancelled with it.
    std::function<void(const std::string&)> cancel_navigation;
  };
  MissionRunner(bus::Bus& bus, RobotLink& link) : bus_(bus), link_(link) {}
  void setEnv(Env env) {
    env_ = std::move(env);
    publishView();  // the idle mission, for a panel that subscribes from the start
  }

  /// Starts the mission with the given controller; the caller has checked for a forward camera
  /// and a link.
  void start(servo::ControllerKind controller);
  void abort(const std::string& why);
  /// The E-STOP: the mission fails and the next one starts clear of it.
  void estop();
  void setPaused(bool paused);
  void step() { steps_++; }
  MissionSnapshot snapshot() const;
  bool active() const;
  Tuning tuning() const;
  void setTuning(const Tuning& t);
  /// One control cycle on a forward frame (the forward camera's thread).
  void tick(const cv::Mat& gray, const marker::MarkerResult& m);

 private:
  void event(double t, servo::MissionState state, const std::string& text);
  /// The mission's view on the bus (kMissionViewTopic), after each change of it.
  void publishView();
  void log(LogLine::Level l, const std::string& s) const {
    if (env_.log) env_.log(l, s);
  }
  bus::Bus& bus_;
  RobotLink& link_;
  Env env_;
  mutable std::mutex mu_;
  std::unique_ptr<servo::MissionDriver> driver_;
  MissionSnapshot view_;
  double t0_ = 0;
  std::atomic<bool> paused_{false};
  std::atomic<int> steps_{0};
  std::atomic<bool> estop_{false};
  mutable std::mutex tuning_mu_;
  Tuning tuning_;
};

}  // namespace waymark::console
