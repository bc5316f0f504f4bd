// waymark-sim: the simulated robot (ARCOS) and laser (SCIP 2.0) behind pseudo-terminals or TCP,
// in real time until SIGINT/SIGTERM; or, with --bench, headless and as fast as it goes.
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <memory>
#include <string>
#include <thread>

#include "sim/sim_bench.h"
#include "sim/simulation.h"
#include "transport/faulty_link.h"
#include "transport/pty_pair.h"

namespace {

volatile std::sig_atomic_t g_stop = 0;
void onSignal(int) { g_stop = 1; }

void usage(std::ostream& o) {
  o << "usage: waymark-sim [--world FILE] [--robot-pty LINK | --robot-tcp PORT] [--laser-pty LINK]\n"
       "                   [--speed X] [--robot-model NAME] [--robot-params FILE]\n"
       "                   [--line-noise RATE] [--drop RATE] [--delay-ms MS]\n"
       "       waymark-sim [--world FILE] --bench SECONDS\n\n"
       "Runs the simulated world: an ARCOS robot server and a SCIP 2.0 laser server. Each\n"
       "--*-pty creates a pseudo-terminal pair and links LINK to its slave side; --robot-tcp\n"
       "listens on 127.0.0.1:PORT (8101 is the Pioneer simulators' port). Without a robot\n"
       "option a pty is created and its path printed. --bench runs SECONDS of simulated time\n"
       "headless (both cameras at 30 Hz, laser at 10 Hz) and prints the real-time factor.\n\n"
       "--robot-model NAME emulates that Pioneer model (SYNC2 subtype, SIP units, geometry,\n"
       "limits; default p3dx-sh); --robot-params FILE reads a standard parameter file over it.\n"
       "Known models: "
    << waymark::dev::arcos::builtinRobotModelNames() << ".\n"
       "Faults on the robot and laser links, both directions: --line-noise RATE flips a bit in\n"
       "a byte with that probability (1e-3 is a bad cable), --drop RATE loses bytes, --delay-ms\n"
       "delays every byte.\n";
}

}  // namespace

int main(int argc, char** argv) {
  using namespace waymark;
  std::string world_path, robot_pty, laser_pty, robot_model, robot_params;
  int robot_tcp = -1;
  double speed = 1.0, bench = -1;
  dev::LinkFaults faults;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << "waymark-sim: " << a << " needs a value\n";
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--world") world_path = value();
    else if (a == "--robot-pty") robot_pty = value();
    else if (a == "--robot-tcp") robot_tcp = std::atoi(value().c_str());
    else if (a == "--laser-pty") laser_pty = value();
    else if (a == "--speed") speed = std::atof(value().c_str());
    else if (a == "--bench") bench = std::atof(value().c_str());
    else if (a == "--robot-model") robot_model = value();
    else if (a == "--robot-params") robot_params = value();
    else if (a == "--line-noise") faults.bit_error_rate = std::atof(value().c_str());
    else if (a == "--drop") faults.drop_rate = std::atof(value().c_str());
    else if (a == "--delay-ms") faults.delay_ms = std::atoi(value().c_str());
    else if (a == "--help" || a == "-h") { usage(std::cout); return 0; }
    else { std::cerr << "waymark-sim: unknown argument " << a << "\n"; usage(std::cerr); return 2; }
  }
  if (!robot_pty.empty() && robot_tcp >= 0) {
    std::cerr << "waymark-sim: --robot-pty and --robot-tcp exclude each other\n";
    return 2;
  }
  if (robot_tcp > 65535 || !(speed > 0)) {
    std::cerr << "waymark-sim: bad --robot-tcp port or --speed\n";
    return 2;
  }
  if (!(faults.bit_error_rate >= 0 && faults.bit_error_rate <= 1) ||
      !(faults.drop_rate >= 0 && faults.drop_rate <= 1) || faults.delay_ms < 0 || faults.delay_ms > 10000) {
    std::cerr << "waymark-sim: --line-noise and --drop take a probability (0 to 1), --delay-ms 0 to 10000\n";
    return 2;
  }
  sim::World world = sim::defaultWorld();
  if (!world_path.empty()) {
    const Status st = sim::loadWorld(world_path, world);
    if (!st) {
      std::cerr << "waymark-sim: " << st.text() << "\n";
      return 2;
    }
  }
  if (!robot_model.empty() || !robot_params.empty()) {
    dev::arcos::RobotModel m;
    const Status st = dev::arcos::resolveRobotModel(robot_model, robot_params, m);
    if (!st) {
      std::cerr << "waymark-sim: " << st.text() << "\n";
      return 2;
    }
    sim::applyRobotModel(world.robot, m);
  }
  if (bench > 0) return sim::runSimBenchmark(world, bench, std::cout) ? 0 : 1;

  sim::Simulation simulation(world);
  // Every link the simulator serves goes through the same fault injector (clean by default).
  uint64_t seed = 1;
  auto wire = [&](dev::ByteStream& link) {
    auto w = std::make_unique<dev::FaultyLink>(link, seed++);
    w->setFaults(faults);
    return w;
  };
  std::unique_ptr<dev::FaultyLink> robot_wire, laser_wire;
  Status st;
  std::unique_ptr<dev::PtyPair> robot_pair, laser_pair;
  std::unique_ptr<dev::TcpServer> tcp;
  if (robot_tcp >= 0) {
    tcp = dev::TcpServer::listen(robot_tcp, st);
    if (!tcp) { std::cerr << "waymark-sim: " << st.text() << "\n"; return 1; }
    std::cout << "robot: tcp 127.0.0.1:" << tcp->port() << std::endl;
  } else {
    robot_pair = dev::PtyPair::create(st, robot_pty);
    if (!robot_pair) { std::cerr << "waymark-sim: " << st.text() << "\n"; return 1; }
    robot_wire = wire(robot_pair->master());
    simulation.attachRobotLink(robot_wire.get());
    std::cout << "robot: " << robot_pair->slavePath()
              << (robot_pty.empty() ? "" : " (linked as " + robot_pty + ")") << std::endl;
  }
  if (!laser_pty.empty()) {
    laser_pair = dev::PtyPair::create(st, laser_pty);
    if (!laser_pair) { std::cerr << "waymark-sim: " << st.text() << "\n"; return 1; }
    laser_wire = wire(laser_pair->master());
    simulation.attachLaserLink(laser_wire.get());
    std::cout << "laser: " << laser_pair->slavePath() << " (linked as " << laser_pty << ")"
              << std::endl;
  }
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  std::signal(SIGPIPE, SIG_IGN);
  std::cout << "world: " << world.name << "; robot: " << dev::arcos::describeRobotModel(world.robot.model)
            << "; running at " << speed << "x real time; Ctrl-C stops" << std::endl;
  if (faults.any())
    std::cout << "faults on every link: " << faults.bit_error_rate << " bit errors/byte, "
              << faults.drop_rate << " lost/byte, " << faults.delay_ms << " ms delay" << std::endl;

  sim::RealTimeRunner runner(simulation, speed);
  std::unique_ptr<dev::ByteStream> client;
  if (tcp) {
    // One TCP client at a time; when it goes, wait for the next.
    runner.setTickHook([&](sim::Simulation& s) {
      if (client && !client->isOpen()) {
        s.attachRobotLink(nullptr);
        robot_wire.reset();
        client.reset();
        s.robot().stop();
      }
      if (!client) {
        client = tcp->accept(0);
        if (client) {
          robot_wire = wire(*client);
          s.attachRobotLink(robot_wire.get());
        }
      }
    });
  }
  runner.start();
  while (!g_stop) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (simulation.arcos() && simulation.arcos()->exitRequested()) break;
  }
  runner.stop();
  std::cout << "waymark-sim: stopped after " << simulation.time() << " s simulated" << std::endl;
  return 0;
}
