// waymark-agent: the console's services on the robot's own computer, headless, served to remote
// consoles over the Foxglove WebSocket protocol (agent_bridge.h).
#include <pthread.h>
#include <sys/stat.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <thread>

#include "agent/agent_bridge.h"
#include "agent/foxglove_server.h"
#include "agent/vda_link.h"
#include "bus/bus.h"
#include "bus/topics.h"
#include "common/cli_table.h"
#include "common/parse.h"
#include "console/console_controller.h"
#include "console/token_file.h"
#include "record/ros_msgs.h"

using namespace waymark;

namespace {

constexpr const char* kUsage =
    "usage: waymark-agent [OPTIONS]\n"
    "Runs the console's services (the simulator unless --robot names a port) and serves them over "
    "the\n"
    "Foxglove WebSocket protocol (foxglove.websocket.v1) on --listen (127.0.0.1:8765), as wss:// "
    "(TLS)\n"
    "with --tls-cert and --tls-key. A console drives with the token (ws://HOST:PORT/?token=T); "
    "/estop\n"
    "works from any connection.\n";

struct AgentArgs {
  console::ConsoleOptions console;
  agent::FoxgloveServer::Options server;
  std::string listen = "127.0.0.1:8765", token_file, bare_token;
  bool record_dir_given = false;
  agent::VdaLink::Options vda;
};

/// The network side: where it listens, the token, TLS, what one client may hold.
void serverOptions(CliTable& t, AgentArgs& r) {
  t.add("listen", "HOST:PORT", "Where to serve (default 127.0.0.1:8765).",
        [&r](const std::string& v) {
          r.listen = v;
          return parseHostPort(v, r.server.host, r.server.port) ? "" : "takes HOST:PORT, not " + v;
        });
  t.add("token-file", "FILE",
        "The control token, from a file only its owner may read. Without it (and without "
        "systemd's credential 'token', LoadCredential=token:FILE) a random one is written to "
        "$STATE_DIRECTORY/token or ~/.local/state/waymark/agent-token (mode 0600) and its path "
        "is printed; the token itself never is.",
        readText(r.token_file));
  t.add("token", "T",
        "The control token itself (kept for old scripts: it shows in ps to every "
        "local user; --token-file does not).",
        readText(r.bare_token));
  t.add("tls-cert", "PEM", "With --tls-key: serve wss:// (TLS) only, with this certificate.",
        readText(r.server.tls_cert));
  t.add("tls-key", "PEM", "The certificate's private key.", readText(r.server.tls_key));
  t.add("queue-bytes", "N", "What may be queued to one client, everything included (default 16M).",
        readBytes(r.server.queue_bytes, 64u << 10, 4ull << 30));
  t.add("reply-bytes", "N",
        "Replies to one client's requests it has not read (default 1M); past it its requests "
        "are refused with one status.",
        readBytes(r.server.reply_bytes, 16u << 10, 1ull << 30));
  t.add("over-budget-s", "S", "A client over a budget this long is disconnected (default 5).",
        readNumber(r.server.over_budget_s, 0.1, 3600, "0.1 to 3600"));
  t.add("max-client-channels", "N", "Channels one client may advertise (default 64).",
        readBytes(r.server.max_client_channels, 1, 1u << 16));
  t.add("max-subscriptions", "N", "Subscriptions one client may hold (default 256).",
        readBytes(r.server.max_subscriptions, 1, 1u << 16));
  t.add("max-parameter-names", "N", "Parameter names in one request (default 1024).",
        readBytes(r.server.max_parameter_names, 1, 1u << 20));
}

/// The robot side: the simulator or the hardware, cameras and recordings.
void robotOptions(CliTable& t, AgentArgs& r) {
  console::ConsoleOptions& c = r.console;
  t.add("world", "FILE", "Simulator: the world file (default: the built-in world).",
        readText(c.world_path));
  t.add("speed", "X", "Simulator: speed against real time (default 1).",
        readNumber(c.sim_speed, 0.01, 100, "0.01 to 100"));
  t.add("robot", "PORT",
        "The robot's serial port (ARCOS), a pty or tcp:HOST:PORT: the hardware, "
        "not the simulator.",
        [&c](const std::string& v) {
          c.robot_port = v;
          c.simulate = false;
          return std::string();
        });
  t.add("baud", "N", "The robot's baud rate (default 9600; the handshake tries others).",
        readInt(c.baud, 300, 4000000, "a rate in bits/s, 300 to 4000000"));
  t.add("laser", "PORT", "The laser's serial port (SCIP 2.0).", readText(c.laser_port));
  t.add("robot-model", "M",
        "The robot model to convert with (default: the subtype the robot "
        "reports).",
        readText(c.robot_model));
  t.add("robot-params", "FILE", "A robot parameter file (.p) over the model.",
        readText(c.robot_params));
  t.add("record-dir", "DIR",
        "Where /record/start writes (created if missing; default $STATE_DIRECTORY/recordings "
        "for the service, else the working folder).",
        [&r](const std::string& v) {
          r.console.record_dir = v;
          r.record_dir_given = true;
          return std::string();
        });
  t.add("record-images", "raw|png|jpeg[:Q]", "How recordings keep frames (default png, lossless).",
        [&c](const std::string& v) {
          c.record_images = v;
          rec::ImageRecording ir;
          return rec::parseImageRecording(v, ir)
                     ? ""
                     : "takes raw, png, jpeg or jpeg:Q (Q 1-100), not " + v;
        });
  t.add("record-min-free", "MB",
        "Free disk below which a recording does not start, or stops whole (default 256).",
        readNumber(c.record_min_free_mb, 0, 1e7, "MB, 0 to 10^7"));
  t.add("fps", "N", "The cameras' frame rate (default 30).", readInt(c.camera_fps, 1, 240));
  t.add("ceiling-size", "WxH",
        "Simulator: the ceiling camera's size (1280x960, 1920x1080), "
        "behind the world's lens.",
        readText(c.sim_ceiling_size));
}

/// The fleet side: a VDA 5050 vehicle on an MQTT broker (vda_link.h).
void fleetOptions(CliTable& t, AgentArgs& r) {
  agent::VdaLink::Options& o = r.vda;
  t.add("vda5050", "mqtt://HOST[:PORT]",
        "Also be a VDA 5050 (2.1) vehicle on this MQTT broker (mqtts:// for TLS): orders, "
        "instant actions, state, visualization, connection, factsheet.",
        readText(o.url));
  t.add("manufacturer", "M", "VDA 5050: the manufacturer topic level (default waymark).",
        readText(o.id.manufacturer));
  t.add("serial-number", "S", "VDA 5050: the vehicle's serial number (default wm-0001).",
        readText(o.id.serial_number));
  t.add("vda-interface", "NAME", "VDA 5050: the interface topic level (default uagv).",
        readText(o.id.interface_name));
  t.add("vda-ca", "PEM", "VDA 5050 over mqtts://: the CA of the broker's certificate.",
        readText(o.ca_file));
  t.add("map-id", "ID",
        "VDA 5050: the landmark map's mapId in orders and state (default: the world file's "
        "name, or 'default').",
        readText(o.map_id));
}

/// Reads the command line; exits 0 for --help/--version, 2 for anything it cannot read.
AgentArgs parseArgs(int argc, char** argv) {
  AgentArgs r;
  CliTable t("waymark-agent", WAYMARK_VERSION, kUsage);
  serverOptions(t, r);
  robotOptions(t, r);
  fleetOptions(t, r);
  r.vda.map_id.clear();
  if (const int rc = t.parse(argc, argv, std::cout, std::cerr); rc >= 0) std::exit(rc);
  if (r.vda.map_id.empty())
    r.vda.map_id = r.console.world_path.empty()
                       ? "default"
                       : std::filesystem::path(r.console.world_path).stem().string();
  if (!r.vda.url.empty()) {
    if (const std::string why = agent::VdaLink::check(r.vda); !why.empty()) {
      std::cerr << "waymark-agent: " << why << "\n";
      std::exit(2);
    }
  }
  static_cast<void>(parseHostPort(r.listen, r.server.host, r.server.port));  // the default's
  return r;
}

/// The token, from wherever it was given (or made); exits 2 when it cannot be had.
std::string controlToken(const AgentArgs& args) {
  std::string token, why;
  if (!args.bare_token.empty()) {
    // Kept for old scripts: it shows in `ps` to every local user.
    std::cerr << "waymark-agent: --token is visible to every local user (ps); use --token-file\n";
    return args.bare_token;
  }
  const char* creds = std::getenv("CREDENTIALS_DIRECTORY");
  const std::string file = !args.token_file.empty() ? args.token_file
                           : creds && std::filesystem::exists(std::string(creds) + "/token")
                               ? std::string(creds) + "/token"
                               : std::string();
  if (!file.empty()) {
    if (!console::readTokenFile(file, token, why)) {
      std::cerr << "waymark-agent: " << why << "\n";
      std::exit(2);
    }
    std::printf("waymark-agent: control token read from %s\n", file.c_str());
    return token;
  }
  const std::string path = console::defaultTokenPath();
  const bool kept = std::filesystem::exists(path);  // made by an earlier run: read, not new
  if (!console::makeTokenFile(path, token, why)) {
    std::cerr << "waymark-agent: " << why << "\n";
    std::exit(2);
  }
  if (kept)
    std::printf("waymark-agent: control token read from %s (made by an earlier run)\n",
                path.c_str());
  else
    std::printf("waymark-agent: a new control token was written to %s (mode 0600)\n", path.c_str());
  return token;
}

/// The console's log on stdout, the service's journal: every /rosout line with its level, on a
/// thread of its own, so that a slow journal never holds a service up.
class LogPrinter {
 public:
  explicit LogPrinter(bus::Bus& bus) : bus_(bus), sub_(bus.subscribe({bus::kLogTopic}, 1024)) {
    thread_ = std::thread([this] {
      bus::Message m;
      while (running_)
        if (sub_->wait(m, 0.2))
          if (const auto* l = m.as<bus::LogLine>()) {
            const char* level = l->level >= bus::LogLine::kError  ? "error: "
                                : l->level >= bus::LogLine::kWarn ? "warning: "
                                                                  : "";
            std::printf("waymark-agent: %s%s\n", level, l->text.c_str());
            std::fflush(stdout);
          }
    });
  }
  ~LogPrinter() {
    running_ = false;
    thread_.join();
    bus_.unsubscribe(sub_);
  }

 private:
  bus::Bus& bus_;
  std::shared_ptr<bus::Subscription> sub_;
  std::atomic<bool> running_{true};
  std::thread thread_;
};

}  // namespace

int main(int argc, char** argv) {
  // SIGINT and SIGTERM are taken by sigwait() below, not by a handler: blocked here, before any
  // thread starts, so that every thread inherits the mask and main wakes the moment one comes.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);
  AgentArgs args = parseArgs(argc, argv);
  args.server.token = controlToken(args);
  if (!args.record_dir_given) {
    const char* state = std::getenv("STATE_DIRECTORY");  // systemd's StateDirectory=
    if (state && *state) args.console.record_dir = std::string(state) + "/recordings";
  }
  std::error_code ec;
  std::filesystem::create_directories(args.console.record_dir, ec);
  if (ec || !std::filesystem::is_directory(args.console.record_dir)) {
    std::cerr << "waymark-agent: cannot create the record folder " << args.console.record_dir
              << ": " << (ec ? ec.message() : "not a folder") << "\n";
    return 2;
  }

  console::ConsoleController controller(args.console);
  LogPrinter journal(controller.messageBus());  // from the first line start() logs
  if (Status st = controller.start(); !st) {
    std::cerr << "waymark-agent: " << st.text() << "\n";
    return 1;
  }
  agent::FoxgloveServer server;
  agent::AgentBridge bridge(controller, server);
  if (Status st = server.start(args.server, bridge.handlers()); !st) {
    std::cerr << "waymark-agent: " << st.text() << "\n";
    controller.shutdown();
    return 1;
  }
  bridge.start();
  std::unique_ptr<agent::VdaLink> vda;
  if (!args.vda.url.empty()) {
    vda = std::make_unique<agent::VdaLink>(controller, args.vda);
    if (Status st = vda->start(); !st) {
      std::cerr << "waymark-agent: " << st.text() << "\n";
      bridge.stop();
      server.stop();
      controller.shutdown();
      return 1;
    }
    std::printf("waymark-agent: VDA 5050 vehicle %s on %s (map %s)\n",
                args.vda.id.topic("").c_str(), args.vda.url.c_str(), args.vda.map_id.c_str());
  }
  std::printf("waymark-agent: serving %s://%s:%u (foxglove.websocket.v1); recordings in %s\n",
              server.tls() ? "wss" : "ws", args.server.host.c_str(), server.port(),
              args.console.record_dir.c_str());
  std::fflush(stdout);
  int signal = 0;
  sigwait(&stop_signals, &signal);
  if (vda) vda->stop();  // OFFLINE, before the robot stops
  bridge.stop();
  // The robot stops before the consoles go: nobody is left to drive it.
  controller.drive().releaseMotion();
  server.stop();
  controller.shutdown();
  const agent::ServerStats s = server.stats();
  std::printf(
      "waymark-agent: stopped; %llu messages sent (%llu MB), %llu dropped, %llu refused, %llu "
      "received, "
      "%llu clients disconnected over budget\n",
      static_cast<unsigned long long>(s.sent_messages),
      static_cast<unsigned long long>(s.sent_bytes >> 20),
      static_cast<unsigned long long>(s.dropped), static_cast<unsigned long long>(s.refused),
      static_cast<unsigned long long>(s.client_messages),
      static_cast<unsigned long long>(s.disconnected_over_budget));
  return 0;
}
