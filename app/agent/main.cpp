// waymark-agent: the console's services on the robot's own computer, headless, served to remote
// consoles over the Foxglove WebSocket protocol (agent_bridge.h).
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <string>
#include <thread>

#include "agent/agent_bridge.h"
#include "agent/foxglove_server.h"
#include "console/console_controller.h"

using namespace waymark;

namespace {

volatile std::sig_atomic_t g_stop = 0;
void onSignal(int) { g_stop = 1; }

constexpr const char* kUsage =
    "usage: waymark-agent [--listen HOST:PORT] [--token T] [--world FILE] [--speed X]\n"
    "                     [--robot PORT] [--baud N] [--laser PORT] [--robot-model M] [--robot-params FILE]\n"
    "                     [--record-dir DIR] [--fps N] [--ceiling-size WxH]\n"
    "Runs the console's services (the simulator unless --robot names a port) and serves them over the\n"
    "Foxglove WebSocket protocol (foxglove.websocket.v1) on HOST:PORT (default 127.0.0.1:8765).\n"
    "A console publishes /cmd_vel (geometry_msgs/msg/Twist) to drive, with the token (ws://HOST:PORT/?token=T;\n"
    "a random one is printed when none is given), and /estop from any connection. --fps: the cameras' rate (30).\n"
    "--ceiling-size: the simulated ceiling camera's size (1280x960, 1920x1080), behind the world's lens.\n";

std::string randomToken() {
  std::ifstream r("/dev/urandom", std::ios::binary);
  unsigned char b[12] = {};
  r.read(reinterpret_cast<char*>(b), sizeof b);
  std::string t;
  char hex[3];
  for (unsigned char c : b) {
    std::snprintf(hex, sizeof hex, "%02x", c);
    t += hex;
  }
  return t;
}

}  // namespace

int main(int argc, char** argv) {
  console::ConsoleOptions opt;
  agent::FoxgloveServer::Options so;
  std::string listen = "127.0.0.1:8765";
  bool token_given = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << "waymark-agent: " << a << " needs a value\n" << kUsage;
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--listen") listen = value();
    else if (a == "--token") {
      so.token = value();
      token_given = true;
    } else if (a == "--world") opt.world_path = value();
    else if (a == "--speed") opt.sim_speed = std::atof(value().c_str());
    else if (a == "--robot") {
      opt.robot_port = value();
      opt.simulate = false;
    } else if (a == "--baud") opt.baud = std::atoi(value().c_str());
    else if (a == "--laser") opt.laser_port = value();
    else if (a == "--robot-model") opt.robot_model = value();
    else if (a == "--robot-params") opt.robot_params = value();
    else if (a == "--record-dir") opt.record_dir = value();
    else if (a == "--ceiling-size") opt.sim_ceiling_size = value();
    else if (a == "--fps") opt.camera_fps = std::max(1, std::atoi(value().c_str()));
    else if (a == "--help" || a == "-h") {
      std::cout << kUsage;
      return 0;
    } else {
      std::cerr << "waymark-agent: unknown option " << a << "\n" << kUsage;
      return 2;
    }
  }
  const size_t colon = listen.rfind(':');
  const long port = colon == std::string::npos ? -1 : std::strtol(listen.c_str() + colon + 1, nullptr, 10);
  if (colon == std::string::npos || port < 0 || port > 65535) {
    std::cerr << "waymark-agent: --listen takes HOST:PORT, not " << listen << "\n";
    return 2;
  }
  so.host = listen.substr(0, colon);
  so.port = static_cast<uint16_t>(port);
  if (!token_given) so.token = randomToken();

  console::ConsoleController controller(opt);
  if (Status st = controller.start(); !st) {
    std::cerr << "waymark-agent: " << st.text() << "\n";
    return 1;
  }
  agent::FoxgloveServer server;
  agent::AgentBridge bridge(controller, server);
  if (Status st = server.start(so, bridge.handlers()); !st) {
    std::cerr << "waymark-agent: " << st.text() << "\n";
    controller.shutdown();
    return 1;
  }
  bridge.start();
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  std::printf("waymark-agent: serving ws://%s:%u (foxglove.websocket.v1)%s%s\n", so.host.c_str(), server.port(),
              so.token.empty() ? "" : "; control token: ", so.token.c_str());
  std::fflush(stdout);
  while (!g_stop) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  bridge.stop();
  // The robot stops before the consoles go: nobody is left to drive it.
  controller.releaseMotion();
  server.stop();
  controller.shutdown();
  const agent::ServerStats s = server.stats();
  std::printf("waymark-agent: stopped; %llu messages sent (%llu MB), %llu dropped, %llu refused, %llu received\n",
              static_cast<unsigned long long>(s.sent_messages), static_cast<unsigned long long>(s.sent_bytes >> 20),
              static_cast<unsigned long long>(s.dropped), static_cast<unsigned long long>(s.refused),
              static_cast<unsigned long long>(s.client_messages));
  return 0;
}
