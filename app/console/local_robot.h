// The local robot port: the robot on the console's own cable (a serial port, a pty of the built-in
// simulator, tcp:HOST:PORT), through the robot link service (robot_link.h), with the console's
// navigation and mission runner driving it. On the robot thread's ticks it feeds the odometry to
// localization and runs navigation at 10 Hz; a lost link stops navigation and the mission.
#pragma once

#include <functional>
#include <string>

#include "console/localization.h"
#include "console/mission_runner.h"
#include "console/navigation_service.h"
#include "console/robot_link.h"
#include "console/robot_port.h"

namespace waymark::console {

class LocalRobot : public RobotPort {
 public:
  /// The services it drives the robot with (each outlives the port).
  struct Env {
    bus::Bus* bus = nullptr;
    RobotLink* link = nullptr;
    NavigationService* nav = nullptr;
    Localization* loc = nullptr;
    MissionRunner* mission = nullptr;
    std::function<void(LogLine::Level, const std::string&)> log;
    /// Whether the console has a forward camera (the mission needs one).
    std::function<bool()> has_front_camera;
  };
  explicit LocalRobot(Env env) : env_(std::move(env)) {}

  Kind kind() const override { return Kind::kLocal; }
  /// Starts the robot thread. The link itself stops with the console, after the cameras that
  /// command it through the mission: stop() leaves it running.
  void start() override;
  void stop() override {}
  void connect(const std::string& port, int baud) override { env_.link->connect(port, baud); }
  void disconnect() override { env_.link->disconnect(); }
  RobotSnapshot snapshot() const override { return env_.link->snapshot(); }

  bool hold(double v_mps, double w_radps) override;
  void release() override { env_.link->release(); }
  Status estop(EstopScope scope, bool& had_robot) override;
  void enableMotors(bool on) override;
  void gripper(dev::arcos::GripperCmd cmd) override;
  void grasp() override;
  void goal(cv::Point2d goal, std::optional<double> yaw_rad) override;
  void cancelGoal(const std::string& why) override;
  bool startMission(servo::ControllerKind controller) override;
  void abortMission(const std::string& why) override { env_.mission->abort(why); }
  MissionSnapshot mission() const override { return env_.mission->snapshot(); }
  bool missionActive() const override { return env_.mission->active(); }
  bool call(const std::string& service) override;

 private:
  /// On the robot thread, each tick with a client: odometry, and navigation at 10 Hz.
  void tick(double now, const dev::arcos::RobotState& rs);
  bool sendOrLog(const Status& st, const std::string& what) const;
  void log(LogLine::Level l, const std::string& s) const {
    if (env_.log) env_.log(l, s);
  }
  void publishCommand(bus::OperatorCommand c);

  Env env_;
  double last_nav_t_ = -1;  // robot thread
};

}  // namespace waymark::console
