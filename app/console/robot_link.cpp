#include "console/robot_link.h"
#include "console/view_topics.h"

#include <chrono>

#include "common/stats.h"
#include "transport/byte_stream.h"

namespace waymark::console {

using dev::arcos::LinkState;

// ---------------------------------------------------------------------------------------------
// WorkerLoop

void WorkerLoop::start(std::function<void()> tick, int period_ms) {
  if (running_.exchange(true)) return;
  thread_ = std::thread([this, tick = std::move(tick), period_ms] {
    auto runJobs = [this] {
      std::vector<std::function<void()>> jobs;
      {
        std::lock_guard<std::mutex> lk(mu_);
        jobs.swap(jobs_);
      }
      for (auto& j : jobs) j();
    };
    auto next = std::chrono::steady_clock::now();
    while (running_) {
      runJobs();
      if (tick) tick();
      next += std::chrono::milliseconds(period_ms);
      const auto now = std::chrono::steady_clock::now();
      if (next < now) next = now;  // overran: do not try to catch up in a burst
      // Until the next tick, unless a job comes first (it runs now) or stop() is called.
      std::unique_lock<std::mutex> lk(mu_);
      while (running_ && std::chrono::steady_clock::now() < next) {
        if (!jobs_.empty()) {
          lk.unlock();
          runJobs();
          lk.lock();
          continue;
        }
        wake_.wait_until(lk, next);
      }
    }
    runJobs();  // those posted before stop()
  });
}

void WorkerLoop::post(std::function<void()> job) {
  {
    std::lock_guard<std::mutex> lk(mu_);
    jobs_.push_back(std::move(job));
  }
  wake_.notify_one();
}

void WorkerLoop::stop() {
  {
    std::lock_guard<std::mutex> lk(mu_);
    running_ = false;
  }
  wake_.notify_one();
  if (thread_.joinable()) thread_.join();
}

// ---------------------------------------------------------------------------------------------
// RobotLink

RobotLink::RobotLink(bus::Bus& bus, std::string model, std::string params, int teleop_period_ms)
    : bus_(bus),
      model_name_(std::move(model)),
      model_params_(std::move(params)),
      teleop_period_ms_(std::max(20, teleop_period_ms)) {}

void RobotLink::start(Hooks hooks) {
  hooks_ = std::move(hooks);
  loop_.start(
      [this] {
        tick();
        // The link's view, for the panels that follow it on the bus.
        if (bus_.wanted(kRobotViewTopic, bus::Delivery::kState))
          bus_.publish(kRobotViewTopic, bus::wallNs(steadySeconds()), snapshot(),
                       bus::Delivery::kState);
      },
      20);
}

void RobotLink::stop() {
  if (loop_.running()) {
    // The loop's last job: it runs before the loop's thread ends.
    loop_.post([this] {
      std::lock_guard<std::mutex> lk(mu_);
      if (client_) client_->disconnect();
      publishBytes();
    });
  }
  loop_.stop();
  std::lock_guard<std::mutex> lk(mu_);
  drop();
}

void RobotLink::drop() {
  std::lock_guard<std::mutex> ek(estop_mu_);
  client_.reset();
  tap_.reset();
  link_.reset();
}

void publishCommand(bus::Bus& bus, bus::OperatorCommand c) {
  bus.publish(bus::kCommandsTopic, bus::wallNs(steadySeconds()), std::move(c),
              bus::Delivery::kReliable);
}

void RobotLink::connect(const std::string& port, int baud) {
  if (connecting_.exchange(true)) return;
  loop_.post([this, port, baud] {
    std::unique_ptr<dev::ByteStream> link;
    // An E-STOP latched before stays latched on the new connection, and across attempts that
    // fail before it is latched again.
    bool relatch = false;
    {
      std::lock_guard<std::mutex> lk(mu_);
      relatch = relatch_ = relatch_ || (client_ && client_->estopLatched());  // (atomic)
      if (client_) client_->disconnect();
      drop();
      port_ = port;
      baud_ = baud;
      error_.clear();
    }
    log(LogLine::kInfo, "robot: connecting to " + port + " @ " + std::to_string(baud));
    auto fail = [this](const std::string& why) {
      std::lock_guard<std::mutex> lk(mu_);
      error_ = why;
      connecting_ = false;
      log(LogLine::kError, "robot: " + why);
    };
    // A first connection that fails on the line is tried again as a lost one is (tick()): a
    // robot still booting, or a noisy line that lost the handshake, is no reason to give up.
    auto retryLater = [this] {
      auto_reconnect_ = true;
      lost_since_ = last_reconnect_ = steadySeconds();
    };
    dev::SerialSettings ss;
    ss.baud = baud;
    Status st = dev::openTransport(port, ss, link);
    if (!st) {
      retryLater();
      return fail(st.text());
    }
    auto tap = std::make_unique<LinkTap>(*link, /*keep_bytes=*/true);
    dev::arcos::RobotClientParams rp;
    rp.baud_rates.insert(rp.baud_rates.begin(), baud);
    if (!model_name_.empty() || !model_params_.empty()) {
      dev::arcos::RobotModel m;
      st = dev::arcos::resolveRobotModel(model_name_, model_params_, m);
      // Converting with the wrong units is silent and dangerous: refuse to connect.
      if (!st) return fail("model: " + st.text());
      rp.model = m;
    }
    auto client = std::make_unique<dev::arcos::RobotClient>(*tap, rp);
    std::string identity;
    st = client->connect(&identity);
    dev::arcos::RobotModel model;
    {
      std::lock_guard<std::mutex> lk(mu_);
      {
        std::lock_guard<std::mutex> ek(estop_mu_);
        link_ = std::move(link);
        tap_ = std::move(tap);
        client_ = std::move(client);
      }
      connecting_ = false;
      if (!st) {
        error_ = st.text();
        log(LogLine::kError, "robot: " + st.text() + " — trying again in " +
                                 std::to_string(static_cast<int>(kReconnectS)) + " s");
        retryLater();
        return;
      }
      log(LogLine::kInfo, "robot: connected to " + identity);
      model = client_->model();
      log(LogLine::kInfo, "robot: model " + dev::arcos::describeRobotModel(model));
      if (!client_->modelWarning().empty())
        log(LogLine::kWarning, "robot: " + client_->modelWarning());
      if (!client_->baudNote().empty()) log(LogLine::kInfo, "robot: " + client_->baudNote());
    }
    if (hooks_.connected) hooks_.connected(model);
    std::lock_guard<std::mutex> lk(mu_);
    Status sent;
    {
      // Under the E-STOP's lock: one pressed during the handshake (with no client yet, or on this
      // one) wins over motors on.
      std::lock_guard<std::mutex> ek(estop_mu_);
      relatch = relatch || relatch_ || client_->estopLatched();
      sent = relatch ? client_->estop() : client_->enableMotors(true);
    }
    if (sent) {
      relatch_ = false;  // latched on this connection: its client holds it now
      return;
    }
    log(LogLine::kError,
        std::string("robot: ") +
            (relatch ? "the E-STOP could not be latched again" : "motors on failed") +
            " on the new connection (" + sent.text() + ") — reconnecting");
    drop();
    retryLater();
  });
}

void RobotLink::disconnect() {
  auto_reconnect_ = false;
  loop_.post([this] {
    std::lock_guard<std::mutex> lk(mu_);
    if (client_) client_->disconnect();
    log(LogLine::kInfo, "robot: disconnected");
  });
}

RobotSnapshot RobotLink::snapshot() const {
  RobotSnapshot s;
  std::lock_guard<std::mutex> lk(mu_);
  s.port = port_;
  s.error = error_;
  s.connecting = connecting_;
  if (client_) {
    s.link = client_->linkState();
    s.state = client_->state();
    s.stats = client_->stats();
    s.identity = client_->identity();
    s.model = client_->model();
    s.model_warning = client_->modelWarning();
    s.baud_note = client_->baudNote();
    s.config = client_->config();
    s.estop_latched = client_->estopLatched();
  }
  if (tap_) s.commands_sent = tap_->commandsSent();
  std::lock_guard<std::mutex> hk(hold_mu_);
  s.teleop_held = held_;
  return s;
}

dev::arcos::RobotModel RobotLink::model() const {
  std::lock_guard<std::mutex> lk(mu_);
  return client_ ? client_->model() : dev::arcos::RobotModel{};
}

std::vector<SentCommand> RobotLink::sentSince(double since) const {
  std::lock_guard<std::mutex> lk(mu_);
  return tap_ ? tap_->sentSince(since) : std::vector<SentCommand>{};
}

bool RobotLink::connected() const {
  std::lock_guard<std::mutex> lk(mu_);
  return client_ && client_->linkState() == LinkState::kConnected;
}

void RobotLink::publishBytes() {
  // The bytes each way, on the bus for the recorder and the raw log: here on the loop's thread,
  // not in the client's write, which holds the lock an E-STOP takes.
  if (!tap_) return;
  const bool wanted = bus_.wanted(bus::kRobotLinkTopic);
  for (LinkTap::Bytes& b : tap_->takeBytes())
    if (wanted)
      bus_.publish(bus::kRobotLinkTopic, bus::wallNs(b.t),
                   bus::LinkBytes{b.to_device, std::move(b.data)}, bus::Delivery::kReliable);
}

void RobotLink::tick() {
  const double now = steadySeconds();
  // client_ is replaced only on this thread (the connect jobs run here; stop() after the loop
  // ends), so this thread reads it without mu_. Holding that lock through the link's read and a
  // navigation step made every other thread's snapshot wait for them (the window's among them).
  if (client_) client_->spinOnce(5);
  publishBytes();
  // No client at all: a reconnect whose port could not be opened (a USB adapter unplugged).
  const LinkState ls = client_ ? client_->linkState() : LinkState::kDisconnected;
  if (client_ && ls != last_state_) {
    if (ls == LinkState::kConnected) auto_reconnect_ = false;
    if (ls == LinkState::kLost) {
      auto_reconnect_ = true;
      lost_since_ = now;
      log(LogLine::kError, "robot: LINK LOST (no SIP for " +
                               std::to_string(dev::arcos::RobotClientParams{}.link_lost_ms) +
                               " ms) — motion stopped, teleop refused until reconnected");
      {
        std::lock_guard<std::mutex> hk(hold_mu_);
        held_ = false;
      }
      if (hooks_.lost) hooks_.lost();
    }
    last_state_ = ls;
  }
  // A link lost for 3 s is connected again every 3 s until the robot answers (a robot that
  // restarted waits for a new handshake; one whose cable is back may still be open), unless the
  // operator disconnected it.
  if (auto_reconnect_ && ls != LinkState::kConnected && !connecting_ &&
      now - lost_since_ >= kReconnectS && now - last_reconnect_ >= kReconnectS) {
    last_reconnect_ = now;
    log(LogLine::kWarning,
        "robot: no answer for " + std::to_string(static_cast<int>(now - lost_since_)) +
            " s — connecting again (a robot that restarted needs a new handshake)");
    connect(port_, baud_);
    return;
  }
  if (!client_) return;
  const dev::arcos::RobotState rs = client_->state();
  Status hold_refused;
  {
    // Teleop hold: re-send at the configured period; a refused re-send ends the hold (said below).
    std::lock_guard<std::mutex> hk(hold_mu_);
    if (held_ && now - last_hold_send_ >= teleop_period_ms_ / 1000.0 - 0.002) {
      hold_refused = client_->setVelocity(held_v_, held_w_);
      if (!hold_refused) held_ = false;
      last_hold_send_ = now;
    }
    if (grasp_pending_ &&
        ((rs.gripstate & dev::arcos::kGripClosedBit) || now - grasp_started_ > 2.0)) {
      grasp_pending_ = false;
      const Status st = client_->gripper(dev::arcos::kLiftUp);
      if (!st) log(LogLine::kWarning, "lift refused: " + st.text());
    }
  }
  if (!hold_refused)
    log(LogLine::kWarning, "robot: teleop hold ended (" + hold_refused.text() + ")");
  if (hooks_.tick) hooks_.tick(now, rs);
}

Status RobotLink::hold(double v, double w) {
  {
    std::lock_guard<std::mutex> lk(mu_);
    if (!client_ || client_->linkState() != LinkState::kConnected)
      return {StatusCode::kIoError, "the robot link is not connected"};
    if (Status st = client_->setVelocity(v, w); !st) return st;
    std::lock_guard<std::mutex> hk(hold_mu_);
    held_ = true;
    held_v_ = v;
    held_w_ = w;
    last_hold_send_ = steadySeconds();
  }
  publish({bus::CommandKind::kTeleop, v, w});  // (not under the client's write lock)
  return Status::ok();
}

bool RobotLink::release() {
  {
    std::lock_guard<std::mutex> hk(hold_mu_);
    if (!held_) return false;
    held_ = false;
  }
  publish({bus::CommandKind::kStop, 0, 0, 0, 0, "teleop released"});
  std::lock_guard<std::mutex> lk(mu_);
  sendStop();
  return true;
}

void RobotLink::stopRobot(const std::string& reason) {
  {
    std::lock_guard<std::mutex> hk(hold_mu_);
    held_ = false;
  }
  publish({bus::CommandKind::kStop, 0, 0, 0, 0, reason});
  std::lock_guard<std::mutex> lk(mu_);
  sendStop();
}

void RobotLink::sendStop() {
  if (!client_) return;
  if (const Status st = client_->stop(); !st)
    log(LogLine::kError,
        "robot: STOP not sent (" + st.text() + "); a robot cut off stops on its own watchdog");
}

Status RobotLink::estop(bool& had_robot) {
  Status st{StatusCode::kIoError, "no robot link"};
  {
    std::lock_guard<std::mutex> ek(estop_mu_);
    had_robot = client_ != nullptr;
    if (had_robot)
      st = client_->estop();
    else
      relatch_ = true;  // pressed between connections: the next one starts latched
  }
  publish({bus::CommandKind::kEstop});
  std::lock_guard<std::mutex> hk(hold_mu_);
  held_ = false;
  grasp_pending_ = false;
  return st;
}

void RobotLink::drive(double v, double w) {
  Status st;
  {
    std::lock_guard<std::mutex> lk(mu_);
    st = client_ ? client_->setVelocity(v, w) : Status(StatusCode::kIoError, "no robot link");
  }
  if (st)
    bus_.publish(bus::kCmdVelTopic, bus::wallNs(steadySeconds()), bus::VelocityCommand{v, w},
                 bus::Delivery::kReliable);
  if (!st && !drive_refused_.exchange(true))
    log(LogLine::kWarning, "robot: motion refused (" + st.text() + "); the robot stays stopped");
  if (st) drive_refused_ = false;
}

Status RobotLink::enableMotors(bool on) {
  publish({on ? bus::CommandKind::kMotorsOn : bus::CommandKind::kMotorsOff});
  std::lock_guard<std::mutex> lk(mu_);
  return client_ ? client_->enableMotors(on) : Status(StatusCode::kIoError, "no robot link");
}

Status RobotLink::gripper(dev::arcos::GripperCmd cmd) {
  publish({bus::CommandKind::kGripper, 0, 0, 0, 0, std::to_string(static_cast<int>(cmd))});
  std::lock_guard<std::mutex> lk(mu_);
  return client_ ? client_->gripper(cmd) : Status(StatusCode::kIoError, "no robot link");
}

Status RobotLink::grasp() {
  publish({bus::CommandKind::kGrasp});
  std::lock_guard<std::mutex> lk(mu_);
  if (!client_) return {StatusCode::kIoError, "no robot link"};
  const Status st = client_->gripper(dev::arcos::kGripClose);
  if (!st) return st;
  std::lock_guard<std::mutex> hk(hold_mu_);
  grasp_pending_ = true;
  grasp_started_ = steadySeconds();
  return st;
}

Status RobotLink::simSetPose(double x, double y, double th) {
  std::lock_guard<std::mutex> lk(mu_);
  return client_ ? client_->simSetPose(x, y, th) : Status(StatusCode::kIoError, "no robot link");
}

}  // namespace waymark::console
