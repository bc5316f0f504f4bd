// The robot ports answer for themselves (issue 33): a replay's port refuses every command with
// the reason and hands what is not a command to the idle port it wraps; the local port refuses
// commands while its link is not connected; the drive's E-STOP says when there was no robot.
#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "console/local_robot.h"
#include "console/replay_robot.h"
#include "console/robot_drive.h"
#include "console/sim_host.h"
#include "sim/world.h"

namespace waymark::console {
namespace {

struct Log {
  std::vector<std::string> lines;
  std::function<void(LogLine::Level, const std::string&)> fn() {
    return [this](LogLine::Level, const std::string& s) { lines.push_back(s); };
  }
  bool has(const std::string& text) const {
    for (const auto& l : lines)
      if (l == text) return true;
    return false;
  }
};

/// A port that records what reached it.
class StubPort : public RobotPort {
 public:
  std::vector<std::string> calls;
  Kind kind() const override { return Kind::kLocal; }
  void start() override { calls.push_back("start"); }
  void stop() override { calls.push_back("stop"); }
  void connect(const std::string&, int) override { calls.push_back("connect"); }
  void disconnect() override { calls.push_back("disconnect"); }
  RobotSnapshot snapshot() const override {
    RobotSnapshot s;
    s.port = "stub";
    return s;
  }
  bool hold(double, double) override { return note("hold"); }
  void release() override { calls.push_back("release"); }
  Status estop(EstopScope, bool& had_robot) override {
    calls.push_back("estop");
    had_robot = false;
    return Status::ok();
  }
  void enableMotors(bool) override { calls.push_back("motors"); }
  void gripper(dev::arcos::GripperCmd) override { calls.push_back("gripper"); }
  void grasp() override { calls.push_back("grasp"); }
  void goal(cv::Point2d, std::optional<double>) override { calls.push_back("goal"); }
  void cancelGoal(const std::string&) override { calls.push_back("cancel_goal"); }
  bool startMission(servo::ControllerKind) override { return note("mission"); }
  void abortMission(const std::string&) override { calls.push_back("abort_mission"); }
  MissionSnapshot mission() const override { return {}; }
  bool missionActive() const override { return false; }
  bool call(const std::string& service) override { return note("call " + service); }

 private:
  bool note(const std::string& what) {
    calls.push_back(what);
    return true;
  }
};

TEST(ReplayRobot, RefusesEveryCommandWithTheReasonAndPassesTheRestToTheIdlePort) {
  Log log;
  auto stub = std::make_unique<StubPort>();
  StubPort& idle = *stub;
  ReplayRobot replay(std::move(stub), log.fn());
  EXPECT_EQ(replay.kind(), RobotPort::Kind::kReplay);
  EXPECT_FALSE(replay.hold(0.2, 0));
  EXPECT_FALSE(replay.startMission(servo::ControllerKind::kProportional));
  replay.connect("/dev/ttyUSB0", 9600);
  replay.enableMotors(true);
  replay.gripper(dev::arcos::kGripOpen);
  replay.grasp();
  replay.goal({1, 2}, std::nullopt);
  for (const char* what :
       {"teleop", "mission", "connecting a robot", "motors", "gripper", "grasp", "goal"})
    EXPECT_TRUE(
        log.has(std::string(what) + " refused: this is a replay, robot commands are disabled"))
        << what;
  // None of the commands reached the robot's side.
  EXPECT_TRUE(idle.calls.empty());
  // What is not a command is the idle port's.
  bool had_robot = true;
  EXPECT_TRUE(replay.estop(EstopScope::kFleet, had_robot));
  EXPECT_FALSE(had_robot);
  replay.release();
  replay.cancelGoal("x");
  replay.abortMission("x");
  EXPECT_EQ(replay.snapshot().port, "stub");
  EXPECT_EQ(idle.calls,
            (std::vector<std::string>{"estop", "release", "cancel_goal", "abort_mission"}));
}

struct LocalRig {
  bus::Bus bus;
  RobotLink link{bus, "", "", 100};
  NavigationService nav{bus};
  Localization loc{bus};
  MissionRunner mission{bus, link};
  Log log;
  LocalRobot::Env env() {
    LocalRobot::Env e;
    e.bus = &bus;
    e.link = &link;
    e.nav = &nav;
    e.loc = &loc;
    e.mission = &mission;
    e.log = log.fn();
    e.has_front_camera = [] { return true; };
    return e;
  }
};

TEST(LocalRobot, RefusesCommandsWhileTheLinkIsNotConnected) {
  LocalRig rig;
  LocalRobot local(rig.env());
  EXPECT_EQ(local.kind(), RobotPort::Kind::kLocal);
  EXPECT_FALSE(local.hold(0.2, 0));
  EXPECT_TRUE(rig.log.has("teleop refused: the robot link is not connected"));
  EXPECT_FALSE(local.startMission(servo::ControllerKind::kProportional));
  EXPECT_TRUE(rig.log.has("mission refused: the robot link is not connected"));
  local.goal({1, 2}, std::nullopt);
  EXPECT_TRUE(rig.log.has("goal refused: the robot link is not connected"));
  EXPECT_FALSE(local.call("/mission/start"));
  EXPECT_TRUE(rig.log.has("/mission/start refused: the console is not attached to a remote robot"));
}

TEST(RobotDrive, AnEstopWithNoRobotSaysSoAndStillCancelsTheServices) {
  LocalRig rig;
  RobotDrive drive(rig.link, rig.nav, rig.mission, rig.log.fn());
  auto stub = std::make_unique<StubPort>();
  StubPort& port = *stub;
  drive.setPort(std::move(stub));
  drive.estop();
  EXPECT_EQ(port.calls, std::vector<std::string>{"estop"});
  EXPECT_TRUE(rig.log.has("E-STOP: no robot link — use the robot's own stop button"));
  EXPECT_TRUE(drive.holdMotion(0.1, 0));  // the port decides (the stub takes it)
}

// An E-STOP pressed while there is no robot client (before the first connection, or between a
// lost one and the next) holds on the connection that follows: the robot comes up latched, not
// with its motors on, and motion is refused until Motors on.
TEST(RobotLink, AnEstopPressedWithNoRobotHoldsOnTheConnectionThatFollows) {
  SimHost host;
  ASSERT_TRUE(host.start(sim::defaultWorld(), 1.0));
  bus::Bus bus;
  RobotLink link{bus, "", "", 100};
  link.start({});
  bool had_robot = true;
  EXPECT_FALSE(link.estop(had_robot));
  EXPECT_FALSE(had_robot);
  link.connect(host.robotPort(), 9600);
  // The connection's last step: the latch again, or motors on (a busy machine's guard).
  RobotSnapshot s;
  for (int i = 0; i < 6000; ++i) {
    s = link.snapshot();
    if (s.link == dev::arcos::LinkState::kConnected && (s.estop_latched || s.state.motors_enabled))
      break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_EQ(s.link, dev::arcos::LinkState::kConnected);
  EXPECT_TRUE(s.estop_latched);
  EXPECT_FALSE(link.hold(0.2, 0));
  ASSERT_TRUE(link.enableMotors(true));
  EXPECT_FALSE(link.snapshot().estop_latched);
  EXPECT_TRUE(link.hold(0.2, 0));
  link.stop();
  host.stop();
}

}  // namespace
}  // namespace waymark::console
