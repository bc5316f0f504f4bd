// waymark-agent: the console's services on the robot's own computer, headless, served to remote
// consoles over the Foxglove WebSocket protocol (agent_bridge.h).
#include <pthread.h>
#include <sys/stat.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

#include "agent/agent_bridge.h"
#include "agent/foxglove_server.h"
#include "common/parse.h"
#include "console/console_controller.h"
#include "console/token_file.h"
#include "record/ros_msgs.h"

using namespace waymark;

namespace {

constexpr const char* kUsage =
    "usage: waymark-agent [--listen HOST:PORT] [--token-file FILE] [--tls-cert PEM --tls-key PEM]\n"
    "                     [--world FILE] [--speed X] [--robot PORT] [--baud N] [--laser PORT]\n"
    "                     [--robot-model M] [--robot-params FILE] [--record-dir DIR] [--fps N]\n"
    "                     [--record-images raw|png|jpeg[:Q]] [--record-min-free MB]\n"
    "                     [--ceiling-size WxH] [--queue-bytes N] [--reply-bytes N] "
    "[--over-budget-s S]\n"
    "                     [--max-client-channels N] [--max-subscriptions N] [--max-parameter-names "
    "N]\n"
    "                     [--version] [--help]\n"
    "Runs the console's services (the simulator unless --robot names a port) and serves them over "
    "the\n"
    "Foxglove WebSocket protocol (foxglove.websocket.v1) on HOST:PORT (default 127.0.0.1:8765), "
    "as\n"
    "wss:// (TLS) with --tls-cert and --tls-key.\n"
    "Control: a console publishes /cmd_vel (geometry_msgs/msg/Twist) to drive, with the token\n"
    "(ws://HOST:PORT/?token=T), and /estop from any connection. The token is read from "
    "--token-file (a\n"
    "file only its owner may read), or from systemd's credential 'token' "
    "(LoadCredential=token:FILE);\n"
    "with neither, a random one is written to $STATE_DIRECTORY/token or ~/.local/state/waymark/\n"
    "agent-token (mode 0600) and its path is printed. The token itself is never printed.\n"
    "Recordings go to --record-dir (created if missing; default $STATE_DIRECTORY/recordings for "
    "the\n"
    "service, else the working folder), their frames as --record-images says (png, lossless, by "
    "default),\n"
    "stopping whole when the disk's free space falls under --record-min-free (256 MB). --fps: the "
    "cameras' rate (30). --ceiling-size: the simulated\n"
    "ceiling camera's size (1280x960, 1920x1080), behind the world's lens.\n"
    "What one client can make the agent hold: --queue-bytes (everything queued to it, 16M),\n"
    "--reply-bytes (replies to its requests, 1M; past it requests are refused), --over-budget-s "
    "(a\n"
    "client over budget this long is disconnected, 5), --max-client-channels (64),\n"
    "--max-subscriptions (256), --max-parameter-names (1024, in one request).\n";

struct AgentArgs {
  console::ConsoleOptions console;
  agent::FoxgloveServer::Options server;
  std::string listen = "127.0.0.1:8765", token_file, bare_token;
  bool record_dir_given = false;
};

/// Reads the command line; exits 0 for --help/--version, 2 for anything it cannot read.
AgentArgs parseArgs(int argc, char** argv) {
  AgentArgs r;
  auto fail = [](const std::string& why) {
    std::cerr << "waymark-agent: " << why << "\n" << kUsage;
    std::exit(2);
  };
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) fail(a + " needs a value");
      return argv[++i];
    };
    auto count = [&](size_t& out, uint64_t lo, uint64_t hi) {
      uint64_t v = 0;
      const std::string s = value();
      if (!parseBytes(s, lo, hi, v))
        fail(a + " takes a whole number from " + std::to_string(lo) + " to " + std::to_string(hi) +
             " (K, M, G allowed), not " + s);
      out = static_cast<size_t>(v);
    };
    if (a == "--listen")
      r.listen = value();
    else if (a == "--token-file")
      r.token_file = value();
    else if (a == "--token")
      r.bare_token = value();
    else if (a == "--tls-cert")
      r.server.tls_cert = value();
    else if (a == "--tls-key")
      r.server.tls_key = value();
    else if (a == "--world")
      r.console.world_path = value();
    else if (a == "--speed") {
      if (!parseDouble(value(), 0.01, 100, r.console.sim_speed)) fail("--speed takes 0.01 to 100");
    } else if (a == "--robot") {
      r.console.robot_port = value();
      r.console.simulate = false;
    } else if (a == "--baud") {
      if (!parseInt(value(), 300, 4000000, r.console.baud)) fail("--baud takes a rate in bits/s");
    } else if (a == "--laser")
      r.console.laser_port = value();
    else if (a == "--robot-model")
      r.console.robot_model = value();
    else if (a == "--robot-params")
      r.console.robot_params = value();
    else if (a == "--record-images") {
      r.console.record_images = value();
      if (rec::ImageRecording ir; !rec::parseImageRecording(r.console.record_images, ir))
        fail("--record-images takes raw, png, jpeg or jpeg:Q (Q 1-100), not " +
             r.console.record_images);
    } else if (a == "--record-min-free") {
      if (!parseDouble(value(), 0, 1e7, r.console.record_min_free_mb))
        fail("--record-min-free takes MB, 0 to 10^7");
    } else if (a == "--record-dir") {
      r.console.record_dir = value();
      r.record_dir_given = true;
    } else if (a == "--ceiling-size")
      r.console.sim_ceiling_size = value();
    else if (a == "--fps") {
      if (!parseInt(value(), 1, 240, r.console.camera_fps)) fail("--fps takes 1 to 240");
    } else if (a == "--queue-bytes")
      count(r.server.queue_bytes, 64u << 10, 4ull << 30);
    else if (a == "--reply-bytes")
      count(r.server.reply_bytes, 16u << 10, 1ull << 30);
    else if (a == "--max-client-channels")
      count(r.server.max_client_channels, 1, 1u << 16);
    else if (a == "--max-subscriptions")
      count(r.server.max_subscriptions, 1, 1u << 16);
    else if (a == "--max-parameter-names")
      count(r.server.max_parameter_names, 1, 1u << 20);
    else if (a == "--over-budget-s") {
      if (!parseDouble(value(), 0.1, 3600, r.server.over_budget_s))
        fail("--over-budget-s takes 0.1 to 3600");
    } else if (a == "--version") {
      std::cout << "waymark-agent " << WAYMARK_VERSION << "\n";
      std::exit(0);
    } else if (a == "--help" || a == "-h") {
      std::cout << kUsage;
      std::exit(0);
    } else {
      fail("unknown option " + a);
    }
  }
  if (!parseHostPort(r.listen, r.server.host, r.server.port))
    fail("--listen takes HOST:PORT, not " + r.listen);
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
  if (!console::makeTokenFile(console::defaultTokenPath(), token, why)) {
    std::cerr << "waymark-agent: " << why << "\n";
    std::exit(2);
  }
  std::printf("waymark-agent: a new control token was written to %s (mode 0600)\n",
              console::defaultTokenPath().c_str());
  return token;
}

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
  std::printf("waymark-agent: serving %s://%s:%u (foxglove.websocket.v1); recordings in %s\n",
              server.tls() ? "wss" : "ws", args.server.host.c_str(), server.port(),
              args.console.record_dir.c_str());
  std::fflush(stdout);
  int signal = 0;
  sigwait(&stop_signals, &signal);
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
