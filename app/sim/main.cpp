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

#include "sim/sim_bench.h"
#include "sim/simulation.h"
#include "transport/faulty_link.h"
#include "transport/pty_pair.h"

namespace {

volatile std::sig_atomic_t g_stop = 0;
void onSignal(int) {
  g_stop = 1;
}

void usage(std::ostream& o) {
  o << "usage: waymark-sim [--world FILE] [--robot-pty LINK | --robot-tcp [HOST:]PORT]\n"
       "                   [--laser-pty LINK | --laser-tcp [HOST:]PORT]\n"
       "                   [--speed X] [--robot-model NAME] [--robot-params FILE]\n"
       "                   [--line-noise RATE] [--drop RATE] [--delay-ms MS] [--fault-seed N]\n"
       "       waymark-sim [--world FILE] --bench SECONDS\n\n"
       "Runs the simulated world: an ARCOS robot server and a SCIP 2.0 laser server. Each\n"
       "--*-pty creates a pseudo-terminal pair and links LINK to its slave side; --robot-tcp and\n"
       "--laser-tcp listen on HOST:PORT (HOST defaults to 127.0.0.1; 8101 is the Pioneer\n"
       "simulators' robot port) and serve one client at a time. Without a robot option a pty is\n"
       "created and its path printed. --bench runs SECONDS of simulated time headless (both\n"
       "cameras at 30 Hz, laser at 10 Hz) and prints the real-time factor.\n\n"
       "--robot-model NAME emulates that Pioneer model (SYNC2 subtype, SIP units, geometry,\n"
       "limits, accelerations, E-STOP deceleration, sonar ring; default p3dx-sh);\n"
       "--robot-params FILE reads a standard parameter file over it. Known models: "
    << waymark::dev::arcos::builtinRobotModelNames()
    << ".\n"
       "Faults on the robot and laser links, both directions: --line-noise RATE flips a bit in\n"
       "a byte with that probability (1e-3 is a bad cable), --drop RATE loses bytes, --delay-ms\n"
       "delays every byte. --fault-seed N seeds them (default: random, printed at start), so a\n"
       "run that failed can be repeated byte for byte.\n";
}

struct Options {
  std::string world_path, robot_pty, laser_pty, robot_model, robot_params;
  std::string robot_tcp, laser_tcp;  // [HOST:]PORT, "" = not asked
  double speed = 1.0, bench = -1;
  waymark::dev::LinkFaults faults;
  bool fault_seed_given = false;
  uint64_t fault_seed = 0;
};

// A number the whole text of which reads as one, else a clear refusal (exit 2).
double number(const std::string& opt, const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !std::isfinite(v)) {
    std::cerr << "waymark-sim: " << opt << " expects a number, got '" << text << "'\n";
    std::exit(2);
  }
  return v;
}

uint64_t unsignedNumber(const std::string& opt, const std::string& text) {
  if (text.empty() || text.size() > 19 ||
      text.find_first_not_of("0123456789") != std::string::npos) {
    std::cerr << "waymark-sim: " << opt << " expects a whole number 0 to 10^19, got '" << text
              << "'\n";
    std::exit(2);
  }
  return std::stoull(text);
}

Options parseArgs(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << "waymark-sim: " << a << " needs a value\n";
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--world")
      o.world_path = value();
    else if (a == "--robot-pty")
      o.robot_pty = value();
    else if (a == "--robot-tcp")
      o.robot_tcp = value();
    else if (a == "--laser-pty")
      o.laser_pty = value();
    else if (a == "--laser-tcp")
      o.laser_tcp = value();
    else if (a == "--speed")
      o.speed = number(a, value());
    else if (a == "--bench")
      o.bench = number(a, value());
    else if (a == "--robot-model")
      o.robot_model = value();
    else if (a == "--robot-params")
      o.robot_params = value();
    else if (a == "--line-noise")
      o.faults.bit_error_rate = number(a, value());
    else if (a == "--drop")
      o.faults.drop_rate = number(a, value());
    else if (a == "--delay-ms")
      o.faults.delay_ms = static_cast<int>(unsignedNumber(a, value()) % 100000);
    else if (a == "--fault-seed")
      o.fault_seed = unsignedNumber(a, value()), o.fault_seed_given = true;
    else if (a == "--help" || a == "-h") {
      usage(std::cout);
      std::exit(0);
    } else if (a == "--version") {
      std::cout << "waymark-sim " << WAYMARK_VERSION << "\n";
      std::exit(0);
    } else {
      std::cerr << "waymark-sim: unknown argument " << a << "\n";
      usage(std::cerr);
      std::exit(2);
    }
  }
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

// The options that exclude or bound each other; the exit status to stop with, or 0.
int refuseBadCombinations(const Options& o) {
  if (!o.robot_pty.empty() && !o.robot_tcp.empty()) {
    std::cerr << "waymark-sim: --robot-pty and --robot-tcp exclude each other\n";
    return 2;
  }
  if (!o.laser_pty.empty() && !o.laser_tcp.empty()) {
    std::cerr << "waymark-sim: --laser-pty and --laser-tcp exclude each other\n";
    return 2;
  }
  if (!(o.speed > 0)) {
    std::cerr << "waymark-sim: --speed must be positive\n";
    return 2;
  }
  const waymark::dev::LinkFaults& f = o.faults;
  if (!(f.bit_error_rate >= 0 && f.bit_error_rate <= 1) ||
      !(f.drop_rate >= 0 && f.drop_rate <= 1) || f.delay_ms < 0 || f.delay_ms > 10000) {
    std::cerr << "waymark-sim: --line-noise and --drop take a probability (0 to 1), --delay-ms 0 "
                 "to 10000\n";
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
