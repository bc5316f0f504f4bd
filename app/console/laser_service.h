// The laser service: the SCIP 2.0 client on a thread of its own, streaming scans; a laser that
// goes away is reported once, and connected again every second until it answers. Scans go to the
// console through a hook (called on the laser's thread, with no lock of the service held).
#pragma once

#include <atomic>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

#include "bus/bus.h"
#include "console/robot_link.h"
#include "scip/scip.h"

namespace waymark::console {

struct LaserSnapshot {
  bool connected = false;
  std::string port, model, error;
  double rate_hz = 0;
  uint64_t scans = 0, bad_lines = 0;
};

class LaserService {
 public:
  struct Hooks {
    std::function<void(LogLine::Level, const std::string&)> log;
    std::function<void(const dev::scip::LaserScan&)> scan;
    /// A laser that was streaming went away (why): navigation must stop.
    std::function<void(const std::string&)> lost;
  };
  explicit LaserService(bus::Bus& bus) : bus_(bus) {}
  ~LaserService() { stop(); }
  /// (Re)connects to `port` and streams until stopped.
  void start(const std::string& port, Hooks hooks);
  void stop();
  LaserSnapshot snapshot() const;

 private:
  void loop();
  /// The laser's view on the bus (kLaserViewTopic), after each change of it.
  void publishView();
  bus::Bus& bus_;
  Hooks hooks_;
  std::thread thread_;
  std::atomic<bool> running_{false};
  mutable std::mutex mu_;
  std::condition_variable stopped_;  // with mu_: running_ went false
  LaserSnapshot view_;
};

}  // namespace waymark::console
