#include "console/laser_service.h"

#include <chrono>
#include <deque>

#include "bus/topics.h"
#include "common/stats.h"
#include "console/view_topics.h"
#include "transport/byte_stream.h"

namespace waymark::console {

void LaserService::start(const std::string& port, Hooks hooks) {
  stop();
  hooks_ = std::move(hooks);
  {
    std::lock_guard<std::mutex> lk(mu_);
    view_ = {};
    view_.port = port;
  }
  publishView();
  running_ = true;
  thread_ = std::thread([this] { loop(); });
}

void LaserService::stop() {
  {
    std::lock_guard<std::mutex> lk(mu_);
    running_ = false;
  }
  stopped_.notify_all();
  if (thread_.joinable()) thread_.join();
}

LaserSnapshot LaserService::snapshot() const {
  std::lock_guard<std::mutex> lk(mu_);
  return view_;
}

void LaserService::publishView() {
  bus_.publish(kLaserViewTopic, bus::wallNs(steadySeconds()), snapshot(), bus::Delivery::kState);
}

void LaserService::loop() {
  std::string port;
  {
    std::lock_guard<std::mutex> lk(mu_);
    port = view_.port;
  }
  // A laser that goes away (unplugged, a silent link, a device error) is reported once, stops
  // navigation (the map would go stale under the robot), and is reconnected every second until
  // it answers again.
  std::string last_error;
  bool was_up = false;
  auto down = [&](const Status& st) {
    {
      std::lock_guard<std::mutex> lk(mu_);
      view_.connected = false;
      view_.error = st.text();
    }
    publishView();
    if (st.text() != last_error)
      hooks_.log(LogLine::kError, "laser: " + st.text() + (was_up ? " (reconnecting)" : ""));
    last_error = st.text();
    if (was_up && hooks_.lost) hooks_.lost(st.text());
  };
  auto pause = [&](double s) {  // ended at once by stop()
    std::unique_lock<std::mutex> lk(mu_);
    stopped_.wait_for(lk, std::chrono::duration<double>(s), [&] { return !running_; });
  };
  while (running_) {
    std::unique_ptr<dev::ByteStream> link;
    dev::SerialSettings ss;
    ss.baud = 115200;
    Status st = dev::openTransport(port, ss, link);
    std::unique_ptr<dev::scip::ScipClient> client;
    if (st) {
      client = std::make_unique<dev::scip::ScipClient>(*link);
      st = client->connect();
      if (st) st = client->laserOn();
      if (st) st = client->startContinuous();
    }
    if (!st) {
      down(st);
      pause(1.0);
      continue;
    }
    {
      std::lock_guard<std::mutex> lk(mu_);
      view_.connected = true;
      view_.error.clear();
      view_.model = client->params().model;
    }
    publishView();
    hooks_.log(LogLine::kInfo,
               "laser: " + client->params().model + " on " + port + (was_up ? " (back)" : ""));
    was_up = true;
    last_error.clear();
    std::deque<double> times;
    int misses = 0;
    while (running_) {
      dev::scip::LaserScan scan;
      st = client->nextScan(scan, 200);
      if (st.code() == StatusCode::kNotFound) {
        if (++misses < 10) continue;
        st = {StatusCode::kIoError, "no scan for 2 s"};
      }
      if (!st && st.code() != StatusCode::kCorrupt) {
        down(st);
        break;  // reconnect
      }
      {
        std::lock_guard<std::mutex> lk(mu_);
        view_.bad_lines = client->badLines();
        if (st) {
          misses = 0;
          ++view_.scans;
          view_.rate_hz = fpsOver(times, steadySeconds());
        }
      }
      publishView();
      if (st && hooks_.scan) hooks_.scan(scan);
    }
    // Best effort: a laser that misses it keeps measuring until its port closes, harmlessly.
    if (!running_) static_cast<void>(client->laserOff());
  }
}

}  // namespace waymark::console
