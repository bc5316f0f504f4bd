// Robot models: the built-in table against docs/robot-models.md, the parameter-file reader, SIPs
// in legacy units read through the client, the simulator emulating a model (client and
// simulator agree to the millimetre), SIM_SET_POSE's bytes against the protocol notes, the config
// packet, and the baud switch after the handshake with its fallback.
#include <gtest/gtest.h>

#include <map>

#include <chrono>
#include <cmath>
#include <sstream>
#include <thread>

#include "arcos/messages.h"
#include "arcos/robot_client.h"
#include "arcos/robot_model.h"
#include "sim/simulation.h"
#include "sim/sonar_sim.h"
#include "testkit/scripted_robot.h"
#include "testkit/sim_harness.h"
#include "transport/loopback.h"

namespace waymark::dev::arcos {
namespace {

using Bytes = std::vector<uint8_t>;

using testkit::spinFor;

TEST(RobotModel, BuiltinTableHoldsTheSubtypesOfTheNotesButTheMtxOne) {
  const auto& t = builtinRobotModels();
  // docs/robot-models.md lists fifteen; pioneer-lx is an MTX robot with its own battery and
  // light protocol that a standard client needs, so the simulator does not claim it.
  EXPECT_EQ(t.size(), 14u);
  RobotModel lx;
  EXPECT_FALSE(findRobotModel("pioneer-lx", lx));
  RobotModel m;
  // Spot checks, one per column that differs between models (docs/robot-models.md).
  ASSERT_TRUE(findRobotModel("p3dx", m));
  EXPECT_DOUBLE_EQ(m.dist_conv, 0.485);
  EXPECT_DOUBLE_EQ(m.diff_conv, 0.0056);
  EXPECT_DOUBLE_EQ(m.radius_mm, 250);
  EXPECT_DOUBLE_EQ(m.lengthFront(), 210);
  ASSERT_TRUE(findRobotModel("P3AT", m)) << "case-insensitive";
  EXPECT_DOUBLE_EQ(m.dist_conv, 0.465);
  EXPECT_DOUBLE_EQ(m.max_vel_mmps, 1200);
  ASSERT_TRUE(findRobotModel("amigo", m));
  EXPECT_DOUBLE_EQ(m.vel_conv, 0.6154);
  ASSERT_TRUE(findRobotModel("p2at", m));
  EXPECT_DOUBLE_EQ(m.dist_conv, 1.32);
  EXPECT_DOUBLE_EQ(m.range_conv, 0.268);
  ASSERT_TRUE(findRobotModel("peoplebot-sh", m));
  EXPECT_DOUBLE_EQ(m.lengthFront(), 513 / 2.0) << "0 means half the length";
  ASSERT_TRUE(findRobotModel("seekurjr", m));
  EXPECT_FALSE(m.has_move_command);
  EXPECT_DOUBLE_EQ(m.max_rvel_dps, 80);
  for (const RobotModel& r : t) {
    EXPECT_NEAR(r.angle_conv, 0.00153, 1e-5) << r.subtype;
    EXPECT_EQ(r.switch_to_baud, 38400) << r.subtype;
  }
  EXPECT_FALSE(findRobotModel("hoverbot", m));
}

TEST(RobotModel, EachModelHasItsSonarRingAndADriveWhoseTopsCoverItsAccelerations) {
  const std::map<std::string, size_t> rings = {
      {"p3dx-sh", 16}, {"p3at", 16},         {"peoplebot-sh", 32}, {"powerbot", 32},
      {"amigo", 8},    {"patrolbot-sh", 16}, {"p2at", 16},         {"seekurjr", 0}};
  for (const auto& [name, count] : rings) {
    RobotModel m;
    ASSERT_TRUE(findRobotModel(name, m));
    EXPECT_EQ(m.sonars.size(), count) << name;
    EXPECT_EQ(m.sonar_units.size(), count) << name;
  }
  RobotModel m;
  ASSERT_TRUE(findRobotModel("p3dx-sh", m));
  // The standard parameter file's SonarUnit 3 and 12 (x, y mm, heading deg).
  EXPECT_EQ(m.sonars[3].index, 3);
  EXPECT_DOUBLE_EQ(m.sonars[3].x_mm, 166);
  EXPECT_DOUBLE_EQ(m.sonars[3].th_deg, 10);
  EXPECT_DOUBLE_EQ(m.sonars[12].y_mm, 27);
  EXPECT_DOUBLE_EQ(m.sonars[12].th_deg, 170);
  EXPECT_TRUE(hasFrontSonar(m) && hasRearSonar(m));
  for (const RobotModel& r : builtinRobotModels()) {
    EXPECT_GE(r.trans_acc_top_mmps2, std::max(r.trans_accel_mmps2, r.trans_decel_mmps2))
        << r.subtype;
    EXPECT_GE(r.rot_acc_top_dps2, std::max(r.rot_accel_dps2, r.rot_decel_dps2)) << r.subtype;
  }
  // A file's SonarUnit lines replace the ring; its accelerations replace the model's unless 0.
  std::istringstream file(
      "SonarUnit 0 10 20 90\nSonarUnit 9 -10 -20 -90\nTransAccel 0\nTransDecel 800\n");
  ASSERT_TRUE(parseRobotParams(file, "lab.p", m));
  ASSERT_EQ(m.sonars.size(), 2u);
  EXPECT_EQ(m.sonars[1].index, 9);
  EXPECT_DOUBLE_EQ(m.trans_accel_mmps2, 300) << "0 is the flash's value: the model's stays";
  EXPECT_DOUBLE_EQ(m.trans_decel_mmps2, 800);
  RobotModel before = m;
  std::istringstream bad("SonarUnit 0 10 twenty 90\n");
  const Status st = parseRobotParams(bad, "lab.p", m);
  EXPECT_EQ(st.code(), StatusCode::kCorrupt);
  EXPECT_NE(st.text().find("SonarUnit '0 10 twenty 90'"), std::string::npos) << st.text();
  EXPECT_EQ(m.sonars.size(), before.sonars.size()) << "a refused file changes nothing";
  std::istringstream twice("SonarUnit 1 0 0 0\nSonarUnit 1 5 5 5\n");
  EXPECT_EQ(parseRobotParams(twice, "lab.p", m).code(), StatusCode::kCorrupt);
}

TEST(RobotModel, ParameterFileOverridesKnownKeysIgnoresOthersAndNamesBadLines) {
  std::istringstream good(
      "ConfigVersion 2.0\n"
      ";SectionFlags for : \n"
      "Section General settings\n"
      "Class Pioneer                 ; Class of robot this param file is for\n"
      "Subclass p3dx                 ; Subclass of robot this param file is for\n"
      "RobotRadius 260               ; Radius of the robot (in mm)\n"
      "Holonomic true                ; an unknown key: ignored\n"
      "MaxVelocity 1800\n"
      "HasMoveCommand false\n"
      "SwitchToBaudRate 115200\n"
      "Section Conversion factors\n"
      "DistConvFactor 0.49\n"
      "AngleConvFactor 0.001534\n"
      "Section Sonar parameters\n"
      "SonarUnit 0 69 136 90\n"
      "SonarUnit 1 114 119 50\n"
      "LaserPossessed true\n"
      "LaserX 18\n");
  RobotModel m;
  ASSERT_TRUE(parseRobotParams(good, "lab.p", m));
  EXPECT_EQ(m.subtype, "p3dx");
  EXPECT_DOUBLE_EQ(m.radius_mm, 260);
  EXPECT_DOUBLE_EQ(m.max_vel_mmps, 1800);
  EXPECT_FALSE(m.has_move_command);
  EXPECT_EQ(m.switch_to_baud, 115200);
  EXPECT_DOUBLE_EQ(m.dist_conv, 0.49);
  EXPECT_DOUBLE_EQ(m.angle_conv, 0.001534);
  ASSERT_EQ(m.sonar_units.size(), 2u);
  EXPECT_EQ(m.sonar_units[1], "1 114 119 50");
  EXPECT_TRUE(m.has_laser);
  EXPECT_DOUBLE_EQ(m.laser_x_mm, 18);

  std::istringstream bad(
      "Subclass p3dx\n"
      "DistConvFactor half\n"
      "RobotRadius 250\n"
      "HasMoveCommand maybe\n"
      "VelConvFactor -1\n");
  RobotModel before;
  RobotModel kept = before;
  const Status st = parseRobotParams(bad, "bad.p", kept);
  ASSERT_FALSE(st);
  EXPECT_EQ(st.code(), StatusCode::kCorrupt);
  EXPECT_NE(st.message().find("bad.p:2: DistConvFactor"), std::string::npos) << st.message();
  EXPECT_NE(st.message().find("bad.p:4: HasMoveCommand"), std::string::npos) << st.message();
  EXPECT_NE(st.message().find("bad.p:5: VelConvFactor"), std::string::npos) << st.message();
  EXPECT_EQ(st.message().find("bad.p:3"), std::string::npos);
  EXPECT_EQ(kept.subtype, before.subtype) << "a bad file changes nothing";
  EXPECT_DOUBLE_EQ(kept.dist_conv, before.dist_conv);

  EXPECT_EQ(resolveRobotModel("hoverbot", "", m).code(), StatusCode::kNotFound);
  ASSERT_TRUE(resolveRobotModel("amigo", "", m));
  EXPECT_DOUBLE_EQ(m.dist_conv, 0.5083);
  EXPECT_EQ(resolveRobotModel("", "/nonexistent/robot.p", m).code(), StatusCode::kIoError);
}

// SIPs in each model's legacy units, played by a scripted robot, read through the client.
TEST(ArcosUnits, LegacySipsReadAsTrueMetresAndDegrees) {
  struct Case {
    const char* subtype;
    double mm_per_unit, vel_factor;
  };
  for (const Case& k :
       {Case{"p3dx", 0.485, 1}, Case{"p3at", 0.465, 1}, Case{"amigo", 0.5083, 0.6154}}) {
    SCOPED_TRACE(k.subtype);
    auto [x, y] = makeLoopback();
    RobotClient c(*x);
    // 1.73 m straight ahead in 0.1 m steps from x = 0, heading 90°, wheels at 300 units/s.
    std::vector<Bytes> sips;
    const int steps = 18;
    for (int i = 0; i <= steps; ++i) {
      Sip s;
      const double mm = std::min(1730.0, 100.0 * i);
      s.xpos = static_cast<uint16_t>(std::lround(mm / k.mm_per_unit)) & 0x7FFF;
      s.thpos = 1024;  // a quarter turn of 4096
      s.lvel = s.rvel = 300;
      s.sonars = {{3, 1000}};
      sips.push_back(encodeSip(s));
    }
    testkit::ScriptedRobot robot(*y, k.subtype, sips, 10);
    ASSERT_TRUE(c.connect());
    EXPECT_EQ(c.model().subtype, k.subtype);
    EXPECT_TRUE(c.modelWarning().empty()) << c.modelWarning();
    robot.join();
    spinFor(c, 0.1);
    const RobotState s = c.state();
    EXPECT_NEAR(s.x_m, 1.73, 0.0005);
    EXPECT_NEAR(s.theta_rad * 180 / M_PI, 90.0, 0.01);
    EXPECT_NEAR(s.v_left_mps, 0.3 * k.vel_factor, 1e-9);
    ASSERT_EQ(s.sonar_m.size(), 1u);
    EXPECT_NEAR(s.sonar_m[0].second, 1.0, 1e-9);  // RangeConvFactor 1 on all three
  }
}

// Waymark's own client reads the simulated ring: every transducer of a p2dx (RangeConvFactor
// 0.268 mm a unit) in metres, as the simulator's truth has them to within one sonar unit.
TEST(ArcosUnits, TheClientReadsEveryTransducerOfTheSimulatedRingInMetres) {
  sim::World w = sim::defaultWorld();
  RobotModel m;
  ASSERT_TRUE(findRobotModel("p2dx", m));
  sim::applyRobotModel(w.robot, m);
  w.robot.sonar.noise_mm = 0;
  w.robot.sonar.specular_miss_prob = 0;
  auto [a, b] = makeLoopback();
  testkit::SimHarness h(b.get(), nullptr, w, 2.0);
  RobotClient c(*a);
  ASSERT_TRUE(c.connect());
  std::map<int, double> got;
  for (int i = 0; i < 200 && got.size() < m.sonars.size(); ++i) {
    spinFor(c, 0.05);
    for (const auto& [index, range] : c.state().sonar_m) got[index] = range;
  }
  ASSERT_EQ(got.size(), 16u);
  const sim::Pose2 pose = h.with([](sim::Simulation& s) { return s.robot().truePose(); });
  for (const auto& u : m.sonars) {
    const double c0 = std::cos(pose.th), s0 = std::sin(pose.th);
    const cv::Point2d o(pose.x + (c0 * u.x_mm - s0 * u.y_mm) / 1000,
                        pose.y + (s0 * u.x_mm + c0 * u.y_mm) / 1000);
    const double want =
        std::min(5.0, sim::castSonarCone(w, o, pose.th + u.th_deg * M_PI / 180, 15 * M_PI / 180));
    EXPECT_NEAR(got[u.index], want, 0.268e-3) << "transducer " << u.index;
  }
}

TEST(ArcosUnits, FifteenBitWrapIsTakenOnRawUnitsBeforeConversion) {
  // On a p3dx the position counter wraps every 32768 × 0.485 mm = 15.9 m.
  auto [x, y] = makeLoopback();
  RobotClient c(*x);
  std::vector<Bytes> sips;
  for (int i = 0; i < 8; ++i) {
    Sip s;
    s.xpos = static_cast<uint16_t>((32700 + 40 * i) & 0x7FFF);  // crosses 32767 → 0
    sips.push_back(encodeSip(s));
  }
  testkit::ScriptedRobot robot(*y, "p3dx", sips, 10);
  ASSERT_TRUE(c.connect());
  robot.join();
  spinFor(c, 0.1);
  EXPECT_NEAR(c.state().x_m, (-68 + 7 * 40) * 0.485e-3, 1e-9);  // 32700 reads as −68
}

TEST(ArcosUnits, AnUnknownSubtypeWarnsAndFallsBackToMillimetres) {
  auto [x, y] = makeLoopback();
  RobotClient c(*x);
  Sip s;
  s.xpos = 1000;
  testkit::ScriptedRobot robot(*y, "hoverbot", {encodeSip(s)}, 10);
  ASSERT_TRUE(c.connect());
  robot.join();
  spinFor(c, 0.05);
  EXPECT_NE(c.modelWarning().find("unknown robot subtype 'hoverbot'"), std::string::npos);
  EXPECT_NEAR(c.state().x_m, 1.0, 1e-9);
}

// The simulator emulating a model, driven 2 m by the client: both report the same odometry.
TEST(ArcosUnits, SimulatorAndClientAgreeToTheMillimetreAfterTwoMetres) {
  for (const char* name : {"p3dx", "p3dx-sh", "p3at"}) {
    SCOPED_TRACE(name);
    sim::World w = sim::defaultWorld();
    RobotModel m;
    ASSERT_TRUE(findRobotModel(name, m));
    sim::applyRobotModel(w.robot, m);
    w.robot.odo_scale_error = 0.01;  // the odometry the SIPs carry drifts from the truth
    auto [a, b] = makeLoopback();
    testkit::SimHarness h(b.get(), nullptr, w, 4.0);
    RobotClient c(*a);
    std::string id;
    ASSERT_TRUE(c.connect(&id));
    EXPECT_EQ(id, std::string("Waymark/Pioneer/") + name);
    EXPECT_EQ(c.model().subtype, name);
    ASSERT_TRUE(c.enableMotors(true));
    ASSERT_TRUE(c.setVelocity(0.5, 0));
    // Until the robot has gone 2 m (an event, not a time: the machine may be busy).
    for (int i = 0;
         i < 300 && h.with([](sim::Simulation& s) { return s.robot().odometry().x; }) < 2.0; ++i)
      spinFor(c, 0.1);
    ASSERT_TRUE(c.stop());
    spinFor(c, 0.6);
    const sim::Pose2 odo = h.with([](sim::Simulation& s) { return s.robot().odometry(); });
    const RobotState s = c.state();
    EXPECT_GT(odo.x, 1.8);
    EXPECT_NEAR(s.x_m, odo.x, 0.001);
    EXPECT_NEAR(s.y_m, odo.y, 0.001);
    EXPECT_NEAR(s.theta_rad, odo.th, 0.002);
    std::printf(
        "%s: simulator odometry (%.4f, %.4f) m, client (%.4f, %.4f) m: %.2f mm apart after %.3f "
        "m\n",
        name, odo.x, odo.y, s.x_m, s.y_m, 1000 * std::hypot(s.x_m - odo.x, s.y_m - odo.y),
        std::hypot(odo.x, odo.y));
    // The config packet carries the model's real limits.
    const auto cfg = c.config();
    ASSERT_TRUE(cfg);
    EXPECT_EQ(cfg->subtype, name);
    EXPECT_EQ(cfg->transvel_max, static_cast<uint16_t>(m.max_vel_mmps));
    EXPECT_EQ(cfg->rotvel_max, static_cast<uint16_t>(m.max_rvel_dps));
    EXPECT_GT(cfg->trans_accel, 0);
    EXPECT_EQ(cfg->watchdog_ms, 2000);
  }
}

TEST(SimSetPose, TheClientsBytesFollowTheStandardLayout) {
  auto [a, b] = makeLoopback();
  RobotClient c(*a);
  ASSERT_TRUE(c.simSetPose(1.0, 2.0, M_PI / 2));
  uint8_t buf[64];
  const int n = b->read(buf, sizeof buf, 100);
  // docs/arcos.md: FA FB N ID, then one byte 0, then int32 LE x (mm), y (mm), heading (deg).
  ASSERT_EQ(n, 3 + 1 + 1 + 12 + 2);
  EXPECT_EQ(buf[0], 0xFA);
  EXPECT_EQ(buf[1], 0xFB);
  EXPECT_EQ(buf[2], 16);  // ID + 13 argument bytes + checksum
  EXPECT_EQ(buf[3], 224);
  EXPECT_EQ(buf[4], 0);
  auto le32 = [&](int o) {
    return static_cast<int32_t>(buf[o] | (buf[o + 1] << 8) | (buf[o + 2] << 16) |
                                (static_cast<uint32_t>(buf[o + 3]) << 24));
  };
  EXPECT_EQ(le32(5), 1000);
  EXPECT_EQ(le32(9), 2000);
  EXPECT_EQ(le32(13), 90);
  EXPECT_EQ(checksum(buf + 3, 14), (buf[17] << 8) | buf[18]);
  // And a negative pose, as two's complement.
  ASSERT_TRUE(c.simSetPose(-0.5, -1.25, -M_PI / 4));
  ASSERT_EQ(b->read(buf, sizeof buf, 100), 19);
  EXPECT_EQ(le32(5), -500);
  EXPECT_EQ(le32(9), -1250);
  EXPECT_EQ(le32(13), -45);
}

TEST(SimSetPose, TheSimulatorReadsTheStandardLayout) {
  auto [a, b] = makeLoopback();
  testkit::SimHarness h(b.get(), nullptr);
  RobotClient c(*a);
  ASSERT_TRUE(c.connect());
  ASSERT_TRUE(c.simSetPose(1.0, 2.0, M_PI / 2));
  spinFor(c, 0.2);
  const sim::Pose2 p = h.pose();
  EXPECT_NEAR(p.x, 1.0, 1e-9);
  EXPECT_NEAR(p.y, 2.0, 1e-9);
  EXPECT_NEAR(p.th, M_PI / 2, 1e-9);
}

// A serial line in memory: each end has a baud rate, and bytes arrive only when both ends run
// at the same rate that the cable can carry; otherwise they arrive as framing garbage, as on a
// real UART.
class SerialEnd : public ByteStream {
 public:
  struct Wire {
    std::mutex mu;
    int baud[2] = {9600, 9600};
    int max_baud = 115200;
  };
  SerialEnd(std::unique_ptr<LoopbackEnd> inner, std::shared_ptr<Wire> wire, int side)
      : inner_(std::move(inner)), wire_(std::move(wire)), side_(side) {}
  using ByteStream::write;
  Status write(const uint8_t* d, size_t n) override {
    std::vector<uint8_t> out(d, d + n);
    {
      std::lock_guard<std::mutex> lk(wire_->mu);
      const bool ok = wire_->baud[0] == wire_->baud[1] && wire_->baud[side_] <= wire_->max_baud;
      if (!ok)
        for (uint8_t& b : out) b = static_cast<uint8_t>((b * 7 + 0x3D) ^ 0xA5);
    }
    return inner_->write(out);
  }
  int read(uint8_t* buf, size_t max, int timeout_ms) override {
    return inner_->read(buf, max, timeout_ms);
  }
  bool isOpen() const override { return inner_->isOpen(); }
  void close() override { inner_->close(); }
  std::string describe() const override { return "serial loopback"; }
  Status setBaud(int baud) override {
    std::lock_guard<std::mutex> lk(wire_->mu);
    wire_->baud[side_] = baud;
    return Status::ok();
  }
  double secondsPerByte() const override {
    std::lock_guard<std::mutex> lk(wire_->mu);
    return 10.0 / wire_->baud[side_];
  }

 private:
  std::unique_ptr<LoopbackEnd> inner_;
  std::shared_ptr<SerialEnd::Wire> wire_;
  int side_;
};

// The simulated robot on a serial line whose cable carries at most `max_baud`, and a client
// that shakes hands at 9600.
struct SerialRobot {
  explicit SerialRobot(int max_baud) {
    auto [x, y] = makeLoopback();
    auto wire = std::make_shared<SerialEnd::Wire>();
    wire->max_baud = max_baud;
    client_end = std::make_unique<SerialEnd>(std::move(x), wire, 0);
    robot_end = std::make_unique<SerialEnd>(std::move(y), wire, 1);
    harness = std::make_unique<testkit::SimHarness>(robot_end.get(), nullptr);
    RobotClientParams p;
    p.baud_rates = {9600};
    client = std::make_unique<RobotClient>(*client_end, p);
  }
  int robotBaud() {
    return harness->with([](sim::Simulation& s) { return s.arcos()->baud(); });
  }
  // SIPs keep coming at the rate the link settled on.
  bool sipsFlow() {
    const uint64_t before = client->state().sip_count;
    spinFor(*client, 0.5);
    return client->state().sip_count >= before + 3 && client->linkState() == LinkState::kConnected;
  }
  std::unique_ptr<SerialEnd> client_end, robot_end;
  std::unique_ptr<testkit::SimHarness> harness;
  std::unique_ptr<RobotClient> client;
};

TEST(ArcosBaud, ClientSwitchesToTheModelsRateWithHostbaud) {
  SerialRobot r(115200);
  ASSERT_TRUE(r.client->connect());
  EXPECT_EQ(r.client->stats().baud, 38400) << r.client->baudNote();
  EXPECT_EQ(r.robotBaud(), 38400);
  EXPECT_TRUE(r.sipsFlow());
}

TEST(ArcosBaud, ClientFallsBackTo9600WhenTheCableCannotCarryTheRate) {
  SerialRobot r(19200);
  ASSERT_TRUE(r.client->connect());
  EXPECT_EQ(r.client->stats().baud, 9600);
  EXPECT_NE(r.client->baudNote().find("staying at 9600"), std::string::npos)
      << r.client->baudNote();
  EXPECT_EQ(r.client->baudNote().find("either"), std::string::npos) << r.client->baudNote();
  EXPECT_TRUE(r.sipsFlow());
  EXPECT_EQ(r.robotBaud(), 9600);
}

}  // namespace
}  // namespace waymark::dev::arcos
