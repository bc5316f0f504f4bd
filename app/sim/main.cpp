// waymark-sim: the simulated robot (ARCOS) and laser (SCIP 2.0) behind pseudo-terminals or TCP,
// in real time until SIGINT/SIGTERM; or, with --bench, headless and as fast as it goes.
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <memory>
#include <random>
#include <string>
#include <thread>

#include "common/cli_table.h"
#include "common/parse.h"
#include "sim/sim_bench.h"
#include "sim/simulation.h"
#include "transport/faulty_link.h"
#include "transport/pty_pair.h"

namespace {

volatile std::sig_atomic_t g_stop = 0;
void onSignal(int) {
  g_stop = 1;
}

constexpr const char* kUsage =
    "usage: waymark-sim [OPTIONS]\n"
    "       waymark-sim [--world FILE] --bench SECONDS\n\n"
    "Runs the simulated world: an ARCOS robot server and a SCIP 2.0 laser server, each behind a\n"
    "pseudo-terminal or a TCP port (one client at a time). Without a robot option a pty is\n"
    "created and its path printed.\n";

struct Options {
  std::string world_path, robot_pty, laser_pty, robot_model, robot_params;
  std::string robot_tcp, laser_tcp;  // [HOST:]PORT, "" = not asked
  double speed = 1.0, bench = -1;
  waymark::dev::LinkFaults faults;
  bool fault_seed_given = false;
  uint64_t fault_seed = 0;
};

using waymark::CliTable;
using waymark::readInt;
using waymark::readNumber;
using waymark::readText;

void linkOptions(CliTable& t, Options& o) {
  t.add("robot-pty", "LINK",
        "Create a pseudo-terminal pair for the robot and link LINK to its slave side.",
        readText(o.robot_pty));
  t.add("robot-tcp", "[HOST:]PORT",
        "Serve the robot on a TCP port instead (HOST defaults to 127.0.0.1; 8101 is the Pioneer "
        "simulators' robot port).",
        readText(o.robot_tcp));
  t.add("laser-pty", "LINK", "The laser's pseudo-terminal, as --robot-pty.", readText(o.laser_pty));
  t.add("laser-tcp", "[HOST:]PORT", "The laser on a TCP port, as --robot-tcp.",
        readText(o.laser_tcp));
  t.add("line-noise", "RATE",
        "Flip a bit in a byte with this probability, on both links and both ways (1e-3 is a bad "
        "cable).",
        readNumber(o.faults.bit_error_rate, 0, 1, "a probability, 0 to 1"));
  t.add("drop", "RATE", "Lose bytes with this probability.",
        readNumber(o.faults.drop_rate, 0, 1, "a probability, 0 to 1"));
  t.add("delay-ms", "MS", "Delay every byte by MS (0 to 10000).",
        readInt(o.faults.delay_ms, 0, 10000));
  t.add("fault-seed", "N",
        "Seed the faults (default: random, printed at start), so that a run that failed can be "
        "repeated byte for byte.",
        [&o](const std::string& v) {
          if (v.empty() || v.size() > 19 || v.find_first_not_of("0123456789") != std::string::npos)
            return "takes a whole number 0 to 10^19, not '" + v + "'";
          o.fault_seed = std::stoull(v);
          o.fault_seed_given = true;
          return std::string();
        });
}

/// Reads the command line; exits 0 for --help/--version, 2 for anything it cannot read.
Options parseArgs(int argc, char** argv) {
  Options o;
  CliTable t("waymark-sim", WAYMARK_VERSION, kUsage);
  t.add("world", "FILE", "The world file (default: the built-in lab).", readText(o.world_path));
  linkOptions(t, o);
  t.add("speed", "X", "Speed against real time (default 1).",
        readNumber(o.speed, 0.001, 1000, "0.001 to 1000"));
  t.add("robot-model", "NAME",
        "Emulate this Pioneer model: SYNC2 subtype, SIP units, geometry, limits, accelerations, "
        "E-STOP deceleration, sonar ring (default p3dx-sh). Known models: " +
            waymark::dev::arcos::builtinRobotModelNames() + ".",
        readText(o.robot_model));
  t.add("robot-params", "FILE", "A standard Pioneer parameter file (.p) read over the model.",
        readText(o.robot_params));
  t.add("bench", "SECONDS",
        "Run SECONDS of simulated time headless, as fast as it goes (both cameras at 30 Hz, the "
        "laser at 10 Hz), print the real-time factor and exit.",
        readNumber(o.bench, 0, 1e6, "seconds, 0 to 10^6"));
  if (const int rc = t.parse(argc, argv, std::cout, std::cerr); rc >= 0) std::exit(rc);
  return o;
}

// One TCP endpoint the simulator serves: a listening socket and at most one client, each
// client's bytes through its own fault injector.
struct TcpEndpoint {
  std::unique_ptr<waymark::dev::TcpServer> server;
  std::unique_ptr<waymark::dev::ByteStream> client;
  std::unique_ptr<waymark::dev::FaultyLink> wire;

  static std::unique_ptr<waymark::dev::TcpServer> open(const std::string& opt,
                                                       const std::string& text) {
    std::string host;
    int port = 0;
    waymark::Status st = waymark::dev::parseHostPort(text, host, port);
    std::unique_ptr<waymark::dev::TcpServer> s;
    if (st) s = waymark::dev::TcpServer::listen(host, port, st);
    if (!s) {
      std::cerr << "waymark-sim: " << opt << ": " << st.text() << "\n";
      std::exit(st.code() == waymark::StatusCode::kInvalidArgument ? 2 : 1);
    }
    return s;
  }
  // Drops a client that went, takes the next; `attach` is told of every change.
  template <class Wire, class Attach>
  void service(Wire&& make_wire, Attach&& attach) {
    if (client && !client->isOpen()) {
      attach(nullptr);
      wire.reset();
      client.reset();
    }
    if (!client && server) {
      client = server->accept(0);
      if (client) {
        wire = make_wire(*client);
        attach(wire.get());
      }
    }
  }
};

// The options that exclude each other (each one's range is its table row's); the exit status
// to stop with, or 0.
int refuseBadCombinations(const Options& o) {
  if (!o.robot_pty.empty() && !o.robot_tcp.empty()) {
    std::cerr << "waymark-sim: --robot-pty and --robot-tcp exclude each other\n";
    return 2;
  }
  if (!o.laser_pty.empty() && !o.laser_tcp.empty()) {
    std::cerr << "waymark-sim: --laser-pty and --laser-tcp exclude each other\n";
    return 2;
  }
  return 0;
}

// The world file (or the built-in lab) with the robot model asked for; false after a message.
bool buildWorld(const Options& o, waymark::sim::World& world) {
  using namespace waymark;
  world = sim::defaultWorld();
  if (!o.world_path.empty()) {
    const Status st = sim::loadWorld(o.world_path, world);
    if (!st) {
      std::cerr << "waymark-sim: " << st.text() << "\n";
      return false;
    }
  }
  if (!o.robot_model.empty() || !o.robot_params.empty()) {
    dev::arcos::RobotModel m;
    const Status st = dev::arcos::resolveRobotModel(o.robot_model, o.robot_params, m);
    if (!st) {
      std::cerr << "waymark-sim: " << st.text() << "\n";
      return false;
    }
    sim::applyRobotModel(world.robot, m);  // keeps what the world file narrowed
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace waymark;
  const Options o = parseArgs(argc, argv);
  if (const int rc = refuseBadCombinations(o)) return rc;
  sim::World world;
  if (!buildWorld(o, world)) return 2;
  if (o.bench > 0) return sim::runSimBenchmark(world, o.bench, std::cout) ? 0 : 1;
  const dev::LinkFaults& faults = o.faults;

  sim::Simulation simulation(world);
  // Every link the simulator serves goes through the same fault injector (clean by default),
  // each seeded from the run's fault seed in the order the links open.
  const uint64_t fault_seed =
      o.fault_seed_given ? o.fault_seed : std::random_device{}() & 0xFFFFFFFFu;
  uint64_t next_seed = fault_seed;
  auto wire = [&](dev::ByteStream& link) {
    auto w = std::make_unique<dev::FaultyLink>(link, next_seed++);
    w->setFaults(faults);
    return w;
  };
  std::unique_ptr<dev::FaultyLink> robot_wire, laser_wire;
  Status st;
  std::unique_ptr<dev::PtyPair> robot_pair, laser_pair;
  TcpEndpoint robot_tcp, laser_tcp;
  if (!o.robot_tcp.empty()) {
    robot_tcp.server = TcpEndpoint::open("--robot-tcp", o.robot_tcp);
    std::cout << "robot: tcp " << o.robot_tcp << " (port " << robot_tcp.server->port() << ")"
              << std::endl;
  } else {
    robot_pair = dev::PtyPair::create(st, o.robot_pty);
    if (!robot_pair) {
      std::cerr << "waymark-sim: " << st.text() << "\n";
      return 1;
    }
    robot_wire = wire(robot_pair->master());
    simulation.attachRobotLink(robot_wire.get());
    std::cout << "robot: " << robot_pair->slavePath()
              << (o.robot_pty.empty() ? "" : " (linked as " + o.robot_pty + ")") << std::endl;
  }
  if (!o.laser_tcp.empty()) {
    laser_tcp.server = TcpEndpoint::open("--laser-tcp", o.laser_tcp);
    std::cout << "laser: tcp " << o.laser_tcp << " (port " << laser_tcp.server->port() << ")"
              << std::endl;
  } else if (!o.laser_pty.empty()) {
    laser_pair = dev::PtyPair::create(st, o.laser_pty);
    if (!laser_pair) {
      std::cerr << "waymark-sim: " << st.text() << "\n";
      return 1;
    }
    laser_wire = wire(laser_pair->master());
    simulation.attachLaserLink(laser_wire.get());
    std::cout << "laser: " << laser_pair->slavePath() << " (linked as " << o.laser_pty << ")"
              << std::endl;
  }
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  std::signal(SIGPIPE, SIG_IGN);
  std::cout << "world: " << world.name
            << "; robot: " << dev::arcos::describeRobotModel(world.robot.model) << "; running at "
            << o.speed << "x real time; Ctrl-C stops" << std::endl;
  std::cout << "fault seed: " << fault_seed << " (repeat a run with --fault-seed " << fault_seed
            << ")" << std::endl;
  if (faults.any())
    std::cout << "faults on every link: " << faults.bit_error_rate << " bit errors/byte, "
              << faults.drop_rate << " lost/byte, " << faults.delay_ms << " ms delay" << std::endl;

  sim::RealTimeRunner runner(simulation, o.speed);
  if (robot_tcp.server || laser_tcp.server) {
    // One TCP client per endpoint at a time; when it goes, wait for the next.
    runner.setTickHook([&](sim::Simulation& s) {
      robot_tcp.service(wire, [&](dev::ByteStream* link) {
        s.attachRobotLink(link);
        if (!link) s.robot().stop();
      });
      laser_tcp.service(wire, [&](dev::ByteStream* link) { s.attachLaserLink(link); });
    });
  }
  runner.start();
  while (!g_stop) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (simulation.arcos() && simulation.arcos()->exitRequested()) break;
  }
  runner.stop();
  // The simulator's truth, for tests that must know whether the robot touched anything.
  std::cout << "waymark-sim: stopped after " << simulation.time()
            << " s simulated; contacts: " << simulation.robot().collisions() << std::endl;
  return 0;
}
