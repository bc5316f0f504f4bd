// The remote robot port: the console attached to a robot over the network (waymark --agent
// ws://HOST:PORT), through the remote link service (remote_link.h), and the other robots of a
// fleet watched on the map (RemotePoseWatch). The robot runs its own navigation and mission; the
// operator's commands go to it: teleop as a re-sent Twist (the robot's deadman stops it when they
// stop), E-STOP (to every robot of the fleet), goals, the mission's and the recorder's services,
// and every parameter changed in the tuning forms. Its streams come through the feed sink, as a
// recording's do.
#pragma once

#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "bus/topics.h"
#include "console/remote_link.h"
#include "console/robot_port.h"

namespace waymark::console {

class RemoteRobot : public RobotPort {
 public:
  using Values = std::vector<std::pair<std::string, double>>;
  struct Env {
    bus::Bus* bus = nullptr;
    std::string url;                        // the driven robot (--agent)
    std::vector<std::string> other_agents;  // more robots, on the map
    std::string token;                      // for a URL without its own ?token=…
    TlsTrust tls;
    RemoteTopics topics;
    int teleop_period_ms = 100;
    std::function<void(LogLine::Level, const std::string&)> log;
    /// Where the robot's streams go (called on the link's network thread).
    rec::PlayerSink* sink = nullptr;
    /// LINK LOST: the console's own motion ends with the link.
    std::function<void()> lost;
    /// Another robot was picked: the console's pose and navigation start again.
    std::function<void()> picked;
    /// The console's parameters by name, and setting one (empty: set; else why not).
    std::function<Values()> get_parameters;
    std::function<std::string(const std::string&, double)> set_parameter;
  };
  explicit RemoteRobot(Env env);
  ~RemoteRobot() override { stop(); }

  Kind kind() const override { return Kind::kRemote; }
  void start() override;
  void stop() override;
  void connect(const std::string& port, int baud) override;
  void disconnect() override {}
  RobotSnapshot snapshot() const override { return link_->snapshot(); }

  bool hold(double v_mps, double w_radps) override;
  void release() override;
  Status estop(EstopScope scope, bool& had_robot) override;
  void enableMotors(bool on) override;
  void gripper(dev::arcos::GripperCmd cmd) override;
  void grasp() override;
  void goal(cv::Point2d goal, std::optional<double> yaw_rad) override;
  void cancelGoal(const std::string& why) override;
  bool startMission(servo::ControllerKind controller) override;
  void abortMission(const std::string&) override {
    sendOrLog(link_->call(bus::kMissionAbort), "aborting the mission");
  }
  MissionSnapshot mission() const override;
  bool missionActive() const override;
  bool call(const std::string& service) override {
    return sendOrLog(link_->call(service), service);
  }
  void parametersChanged() override;

  std::vector<std::string> robots() const override;
  int activeRobot() const override { return active_robot_; }
  void selectRobot(int index) override;
  std::vector<bool> latches() const override;
  void fillOthers(map::MapScene& m) const override;
  RemoteStatus networkStatus() const override { return link_->status(); }

 private:
  /// The token for a robot's URL (none when the URL carries its own).
  std::string tokenFor(const std::string& url) const;
  /// The robot's parameters, as it reports them: they become the console's.
  void takeParameters(const Values& values);
  /// An event of the robot's mission: the Mission panel follows it.
  void missionEvent(const bus::MissionEvent& e);
  bool sendOrLog(const Status& st, const std::string& what) const;
  /// What the operator asked, on /operator/commands as the local robot puts it there.
  void publish(bus::OperatorCommand c) const { publishCommand(*env_.bus, std::move(c)); }
  void log(LogLine::Level l, const std::string& s) const {
    if (env_.log) env_.log(l, s);
  }

  Env env_;
  std::unique_ptr<RemoteLink> link_;
  std::vector<std::unique_ptr<RemotePoseWatch>> watches_;  // every robot, when there are several
  std::atomic<int> active_robot_{0};
  // The parameters as last sent to the robot.
  std::mutex params_mu_;
  std::map<std::string, double> params_;
  std::atomic<bool> applying_params_{false};  // the robot's values being applied here
  mutable std::mutex mission_mu_;
  MissionSnapshot mission_;  // the robot's mission, from its events
};

}  // namespace waymark::console
