// The replay port: the console opened on a recording (waymark --replay FILE) drives no robot. Its
// commands are refused with the reason ("teleop refused: this is a replay, robot commands are
// disabled"); what is not a command (the link's state, an E-STOP that finds no robot, a goal or
// mission to cancel) is the idle local port's answer. The recording's streams come through the
// player (controller_replay.cpp), into the same topics as a robot's.
#pragma once

#include <memory>
#include <string>

#include "console/robot_port.h"

namespace waymark::console {

class ReplayRobot : public RobotPort {
 public:
  ReplayRobot(std::unique_ptr<RobotPort> idle,
              std::function<void(LogLine::Level, const std::string&)> log)
      : idle_(std::move(idle)), log_(std::move(log)) {}

  Kind kind() const override { return Kind::kReplay; }
  void start() override { idle_->start(); }
  void stop() override { idle_->stop(); }
  void connect(const std::string&, int) override { refuse("connecting a robot"); }
  void disconnect() override { idle_->disconnect(); }
  RobotSnapshot snapshot() const override { return idle_->snapshot(); }

  bool hold(double, double) override { return refuse("teleop"); }
  void release() override { idle_->release(); }
  Status estop(EstopScope scope, bool& had_robot) override {
    return idle_->estop(scope, had_robot);
  }
  void enableMotors(bool) override { refuse("motors"); }
  void gripper(dev::arcos::GripperCmd) override { refuse("gripper"); }
  void grasp() override { refuse("grasp"); }
  void goal(cv::Point2d, std::optional<double>) override { refuse("goal"); }
  void cancelGoal(const std::string& why) override { idle_->cancelGoal(why); }
  bool startMission(servo::ControllerKind) override { return refuse("mission"); }
  void abortMission(const std::string& why) override { idle_->abortMission(why); }
  MissionSnapshot mission() const override { return idle_->mission(); }
  bool missionActive() const override { return idle_->missionActive(); }
  bool call(const std::string& service) override { return idle_->call(service); }

 private:
  /// Logs the refusal; false.
  bool refuse(const char* what) const {
    if (log_)
      log_(LogLine::kWarning,
           std::string(what) + " refused: this is a replay, robot commands are disabled");
    return false;
  }

  std::unique_ptr<RobotPort> idle_;
  std::function<void(LogLine::Level, const std::string&)> log_;
};

}  // namespace waymark::console
