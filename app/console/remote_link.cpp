#include "console/remote_link.h"

#include <algorithm>
#include <cmath>

#include "bus/topics.h"
#include "common/stats.h"
#include "console/view_topics.h"
#include "record/ros_msgs.h"

namespace waymark::console {

Status parseRemoteTopics(const std::string& spec, RemoteTopics& t) {
  size_t i = 0;
  while (i < spec.size()) {
    size_t comma = spec.find(',', i);
    if (comma == std::string::npos) comma = spec.size();
    const std::string kv = spec.substr(i, comma - i);
    i = comma + 1;
    if (kv.empty()) continue;
    const size_t eq = kv.find('=');
    const std::string key = kv.substr(0, eq),
                      topic = eq == std::string::npos ? "" : kv.substr(eq + 1);
    if (topic.empty() || topic[0] != '/')
      return {StatusCode::kInvalidArgument, "--agent-topics: '" + kv + "' is not NAME=/topic"};
    if (key == "odom")
      t.odom = topic;
    else if (key == "scan")
      t.scan = topic;
    else if (key == "cmd_vel")
      t.cmd_vel = topic;
    else if (key == "estop")
      t.estop = topic;
    else if (key == "truth")
      t.truth = topic;
    else if (key == "ceiling" || key == "front") {
      const std::string camera = key + "_camera";
      for (auto& c : t.cameras)
        if (c.first == camera) c.second = topic;
    } else {
      return {StatusCode::kInvalidArgument,
              "--agent-topics: unknown name '" + key +
                  "' (odom, scan, cmd_vel, estop, truth, ceiling, front)"};
    }
  }
  return Status::ok();
}

std::string cameraInfoTopicFor(const std::string& image_topic) {
  std::string base = image_topic;
  for (const char* suffix :
       {"/compressed", bus::kImage.name, "/image_rect", "/image_color", "/image_mono", "/image"}) {
    const std::string s = suffix;
    if (base.size() > s.size() && base.compare(base.size() - s.size(), s.size(), s) == 0)
      base.resize(base.size() - s.size());
  }
  return base + bus::kCameraInfo.name;
}

RemoteLink::RemoteLink(bus::Bus& bus, std::string url, std::string token, RemoteTopics topics,
                       int teleop_period_ms, TlsTrust tls)
    : bus_(bus),
      url_(std::move(url)),
      token_(std::move(token)),
      tls_(std::move(tls)),
      topics_(std::move(topics)),
      teleop_period_ms_(std::max(20, teleop_period_ms)) {}

void RemoteLink::start(Hooks hooks) {
  hooks_ = std::move(hooks);
  connect();
  loop_.start([this] { tick(); }, 20);
}

void RemoteLink::stop() {
  loop_.stop();
  std::shared_ptr<FoxgloveClient> c;
  {
    std::lock_guard<std::mutex> lk(mu_);
    c = std::move(client_);
  }
  if (c) {
    // The robot stops before the console goes.
    if (held_) c->publish(cmd_channel_, rec::encodeTwist(0, 0));
    c->stop();
  }
}

std::shared_ptr<FoxgloveClient> RemoteLink::client() const {
  std::lock_guard<std::mutex> lk(mu_);
  return client_ && client_->open() ? client_ : nullptr;
}

void RemoteLink::connect() {
  auto c = std::make_shared<FoxgloveClient>();
  FoxgloveClient::Handlers h;
  h.advertised = [this](const RemoteChannel& ch) { onAdvertised(ch); };
  // The cameras' calibrations of this connection: its handlers run on its own thread alone.
  auto infos = std::make_shared<std::map<std::string, loc::CameraInfo>>();
  h.message = [this, infos](uint32_t sub, uint64_t, const uint8_t* p, size_t n) {
    onMessage(sub, p, n, *infos);
  };
  h.closed = [this](const std::string& why) { onClosed(why); };
  h.opened = [this, raw = c.get()] {
    const FoxgloveClientStats s = raw->stats();
    std::lock_guard<std::mutex> lk(mu_);
    const auto id = s.metadata.find("clientId");
    client_id_ = id == s.metadata.end() ? "" : id->second;
    waymark_agent_ = s.server_name == "waymark-agent";
    // The console's channels: teleop, E-STOP and goals.
    cmd_channel_ =
        raw->advertise(topics_.cmd_vel, "cdr", rec::rosTwist().name, rec::rosTwist().definition);
    estop_channel_ = raw->advertise(topics_.estop, "cdr", "std_msgs/msg/Empty", "");
    goal_channel_ = raw->advertise(bus::kGoalPose.name, "cdr", rec::rosPoseStamped().name,
                                   rec::rosPoseStamped().definition);
    gripper_channel_ = raw->advertise(bus::kGripper.name, "cdr", rec::rosString().name,
                                      rec::rosString().definition);
    was_open_ = true;
    lost_ = lost_told_ = false;
    error_.clear();
    if (std::find(s.capabilities.begin(), s.capabilities.end(), "parameters") !=
        s.capabilities.end())
      raw->getParameters({}, "initial");
  };
  h.parameters = [this](const std::vector<std::pair<std::string, double>>& values,
                        const std::string& id) {
    if (id == "initial" && hooks_.parameters) hooks_.parameters(values);
  };
  h.status = [this](int level, const std::string& m) {
    log(level >= 2   ? LogLine::kError
        : level == 1 ? LogLine::kWarning
                     : LogLine::kInfo,
        "robot server: " + m);
  };
  h.service_response = [this](uint32_t call, const std::vector<uint8_t>& r) {
    std::string service;
    {
      std::lock_guard<std::mutex> lk(mu_);
      const auto it = calls_.find(call);
      if (it == calls_.end()) return;
      service = it->second;
      calls_.erase(it);
    }
    bool ok = false;
    std::string message;
    if (!rec::decodeTriggerResponse(r.data(), r.size(), ok, message))
      message = "an answer that is not a Trigger response";
    if (ok && service == bus::kMotorsEnable) estop_latched_ = false;
    log(ok ? LogLine::kInfo : LogLine::kWarning,
        "robot " + service + ": " + (ok ? "" : "refused: ") + message);
  };
  std::string url, token;
  {
    std::lock_guard<std::mutex> lk(mu_);
    client_ = c;
    subs_.clear();
    control_sub_ = log_sub_ = mission_sub_ = 0;
    waymark_agent_ = false;
    control_holder_.clear();
    url = url_;
    token = token_;
  }
  if (Status st = c->start(url, token, std::move(h), kSilenceS, tls_); !st) onClosed(st.message());
}

void RemoteLink::retarget(const std::string& url, const std::string& token, bool latched) {
  release();
  loop_.post([this, url, token, latched] {
    std::shared_ptr<FoxgloveClient> old;
    {
      std::lock_guard<std::mutex> lk(mu_);
      old = std::move(client_);
      url_ = url;
      token_ = token;
      was_open_ = lost_ = lost_told_ = false;
      error_.clear();
      state_ = {};
      frames_ = frames_dropped_ = commands_sent_ = scans_ = 0;
      scan_times_.clear();
      rate_.clear();
      held_ = false;
    }
    estop_latched_ = latched;
    if (old) old->stop();
    connect();
  });
}

std::string RemoteLink::url() const {
  std::lock_guard<std::mutex> lk(mu_);
  return url_;
}

void RemoteLink::onAdvertised(const RemoteChannel& ch) {
  Sub s;
  s.topic = ch.topic;
  const bool compressed = ch.schema_name == "sensor_msgs/msg/CompressedImage";
  for (const auto& [camera, topic] : topics_.cameras) {
    if (ch.topic == topic && (compressed || ch.schema_name == "sensor_msgs/msg/Image")) {
      s.kind = compressed ? rec::StreamKind::kCompressedImage : rec::StreamKind::kImage;
      s.camera = camera;
    } else if (ch.topic == cameraInfoTopicFor(topic) &&
               ch.schema_name == "sensor_msgs/msg/CameraInfo") {
      s.kind = rec::StreamKind::kCameraInfo;
      s.camera = camera;
    }
  }
  if (ch.topic == topics_.odom && ch.schema_name == "nav_msgs/msg/Odometry")
    s.kind = rec::StreamKind::kOdometry;
  if (ch.topic == topics_.scan && ch.schema_name == "sensor_msgs/msg/LaserScan")
    s.kind = rec::StreamKind::kScan;
  if (ch.topic == topics_.truth && ch.schema_name == "geometry_msgs/msg/PoseStamped")
    s.kind = rec::StreamKind::kTruth;
  const bool control =
      ch.topic == bus::kAgentControl.name && ch.schema_name == "std_msgs/msg/String";
  const bool agent_log = ch.topic == bus::kLogTopic && ch.schema_name == "rcl_interfaces/msg/Log";
  const bool mission =
      ch.topic == bus::kMissionEventsTopic && ch.schema_name == rec::rosMissionEvent().name;
  if (ch.encoding != "cdr" ||
      (s.kind == rec::StreamKind::kNone && !control && !agent_log && !mission))
    return;
  std::shared_ptr<FoxgloveClient> c;
  {
    std::lock_guard<std::mutex> lk(mu_);
    c = client_;
  }
  if (!c) return;
  const uint32_t sub = c->subscribe(ch.id);
  std::lock_guard<std::mutex> lk(mu_);
  if (control)
    control_sub_ = sub;
  else if (agent_log)
    log_sub_ = sub;
  else if (mission)
    mission_sub_ = sub;
  else
    subs_[sub] = s;
}

void RemoteLink::onMessage(uint32_t sub, const uint8_t* p, size_t n,
                           std::map<std::string, loc::CameraInfo>& infos) {
  // The console's own clock: the streams meet the cameras' frames and each other on it.
  const double now = steadySeconds();
  const uint64_t stamp = static_cast<uint64_t>(now * 1e9);
  rec::StreamKind kind = rec::StreamKind::kNone;
  std::string camera;
  {
    std::lock_guard<std::mutex> lk(mu_);
    if (sub == control_sub_) {
      std::string holder;
      if (rec::decodeString(p, n, holder)) control_holder_ = holder;
      return;
    }
    if (sub != log_sub_ && sub != mission_sub_) {
      const auto it = subs_.find(sub);
      if (it == subs_.end()) return;
      Sub& e = it->second;
      if (e.kind == rec::StreamKind::kImage || e.kind == rec::StreamKind::kCompressedImage) {
        ++frames_;
        // Frames missing from the stream: a gap of k periods is k − 1 frames (the period is the
        // median of the last intervals).
        if (e.last_s > 0) {
          const double dt = now - e.last_s;
          if (e.intervals.size() >= 10) {
            std::vector<double> iv(e.intervals.begin(), e.intervals.end());
            const double period = median(iv);
            if (period > 0 && dt > 1.5 * period)
              frames_dropped_ += static_cast<uint64_t>(std::lround(dt / period) - 1);
          }
          e.intervals.push_back(dt);
          if (e.intervals.size() > 30) e.intervals.pop_front();
        }
        e.last_s = now;
      } else if (e.kind == rec::StreamKind::kScan) {
        ++scans_;
        scan_times_.push_back(now);
        while (scan_times_.front() < now - 2.0) scan_times_.pop_front();
      }
      kind = e.kind;
      camera = e.camera;
    }
  }
  if (sub == mission_sub_) {
    rec::Header h;
    bus::MissionEvent e;
    if (rec::decodeMissionEvent(p, n, h, e) && hooks_.mission) hooks_.mission(e);
    return;
  }
  if (sub == log_sub_) {
    bus::LogLine l;
    if (!rec::decodeLog(p, n, l)) return;
    log(l.level >= bus::LogLine::kError  ? LogLine::kError
        : l.level >= bus::LogLine::kWarn ? LogLine::kWarning
                                         : LogLine::kInfo,
        "[robot] " + l.text);
    return;
  }
  if (!hooks_.sink) return;
  if (kind != rec::StreamKind::kOdometry) {
    rec::deliverStream(kind, camera, stamp, p, n, infos, *hooks_.sink);
    return;
  }
  // The odometry is the robot panel's state too.
  rec::Header h;
  rec::Pose2D pose;
  double v = 0, w = 0;
  if (!rec::decodeOdometry(p, n, h, pose, v, w)) return;
  {
    std::lock_guard<std::mutex> lk(mu_);
    state_.stamp_s = now;
    state_.x_m = pose.x;
    state_.y_m = pose.y;
    state_.theta_rad = pose.yaw;
    state_.v_mps = v;
    state_.w_radps = w;
    state_.moving = std::abs(v) > 1e-3 || std::abs(w) > 1e-3;
    ++state_.sip_count;
  }
  hooks_.sink->odometry(stamp, pose, v, w);
}

void RemoteLink::onClosed(const std::string& why) {
  bool tell;
  {
    std::lock_guard<std::mutex> lk(mu_);
    error_ = why;
    closed_at_ = steadySeconds();
    tell = was_open_ && !lost_told_;
    if (was_open_) lost_ = true;
    lost_told_ = lost_told_ || tell;
    held_ = false;
  }
  if (tell) {
    log(LogLine::kError, "LINK LOST to the robot at " + url() + ": " + why +
                             " — its deadman stops it; trying again every second");
    if (hooks_.lost) hooks_.lost();
  }
}

void RemoteLink::tick() {
  const double now = steadySeconds();
  std::shared_ptr<FoxgloveClient> c;
  bool retry = false;
  {
    std::lock_guard<std::mutex> lk(mu_);
    c = client_;
    retry = (!c || (!c->open() && !error_.empty())) && now - closed_at_ > kRetryS;
  }
  if (retry) {
    if (c) c->stop();  // on this thread, not the client's own
    connect();
    return;
  }
  if (c && c->open()) {
    std::unique_lock<std::mutex> lk(mu_);
    if (held_ && now - last_hold_send_ >= teleop_period_ms_ * 1e-3) {
      last_hold_send_ = now;
      const double v = held_v_, w = held_w_;
      lk.unlock();
      // A Twist that cannot go is the link's loss, which the silence tells; the agent's deadman
      // stops the robot.
      static_cast<void>(sendTwist(v, w));
      lk.lock();
    }
    rate_.emplace_back(now, c->messages());
    while (rate_.size() > 2 && rate_.front().first < now - 2.0) rate_.pop_front();
  }
  if (bus_.wanted(kRobotViewTopic, bus::Delivery::kState))
    bus_.publish(kRobotViewTopic, bus::wallNs(now), snapshot(), bus::Delivery::kState);
}

Status RemoteLink::sendTwist(double v, double w) {
  const auto c = client();
  if (!c) return {StatusCode::kIoError, "the robot at " + url() + " is not connected"};
  uint32_t ch;
  {
    std::lock_guard<std::mutex> lk(mu_);
    ch = cmd_channel_;
    ++commands_sent_;
  }
  c->publish(ch, rec::encodeTwist(v, w));
  return Status::ok();
}

Status RemoteLink::hold(double v, double w) {
  if (!client()) return {StatusCode::kIoError, "the robot at " + url() + " is not connected"};
  {
    std::lock_guard<std::mutex> lk(mu_);
    held_ = true;
    held_v_ = v;
    held_w_ = w;
    last_hold_send_ = steadySeconds();
  }
  return sendTwist(v, w);
}

bool RemoteLink::release() {
  {
    std::lock_guard<std::mutex> lk(mu_);
    if (!held_) return false;
    held_ = false;
  }
  static_cast<void>(sendTwist(0, 0));  // as above: a dead link's robot stops on its deadman
  return true;
}

Status RemoteLink::setVelocity(double v, double w) {
  {
    std::lock_guard<std::mutex> lk(mu_);
    held_ = false;
  }
  return sendTwist(v, w);
}

Status RemoteLink::estop() {
  estop_latched_ = true;
  const auto c = client();
  uint32_t ch;
  bool waymark;
  {
    std::lock_guard<std::mutex> lk(mu_);
    held_ = false;
    ch = estop_channel_;
    waymark = waymark_agent_;
  }
  if (!c)
    return {StatusCode::kIoError,
            "the robot at " + url() + " is not connected (its deadman stops it)"};
  c->publish(ch, rec::encodeEmpty());
  // A robot that is not Waymark's may not know /estop: a zero Twist stops it too.
  if (!waymark) c->publish(cmd_channel_, rec::encodeTwist(0, 0));
  return Status::ok();
}

Status RemoteLink::enableMotors(bool on) {
  if (!on) estop_latched_ = true;
  return call(on ? bus::kMotorsEnable : bus::kMotorsDisable);
}

Status RemoteLink::call(const std::string& service) {
  const auto c = client();
  if (!c) return {StatusCode::kIoError, "the robot at " + url() + " is not connected"};
  // The call is known before it leaves: on loopback the answer can come before callService returns.
  const uint32_t id = c->callService(service, rec::encodeEmpty(), [&](uint32_t call) {
    std::lock_guard<std::mutex> lk(mu_);
    calls_[call] = service;
  });
  if (!id) return {StatusCode::kNotFound, "the robot does not offer " + service};
  return Status::ok();
}

Status RemoteLink::goal(double x, double y) {
  const auto c = client();
  if (!c) return {StatusCode::kIoError, "the robot at " + url() + " is not connected"};
  rec::Header h;
  h.stamp_ns = bus::wallNs(steadySeconds());
  h.frame_id = "map";
  c->publish(goal_channel_, rec::encodePoseStamped(h, {x, y, 0}));
  return Status::ok();
}

Status RemoteLink::gripper(const std::string& what) {
  const auto c = client();
  if (!c) return {StatusCode::kIoError, "the robot at " + url() + " is not connected"};
  c->publish(gripper_channel_, rec::encodeString(what));
  return Status::ok();
}

void RemoteLink::setParameter(const std::string& name, double value) {
  if (const auto c = client()) c->setParameter(name, value, "set " + name);
}

RemoteStatus RemoteLink::status() const {
  RemoteStatus r;
  std::shared_ptr<FoxgloveClient> c;
  {
    std::lock_guard<std::mutex> lk(mu_);
    r.url = url_;
    r.waymark_agent = waymark_agent_;
    c = client_;
    r.lost = lost_;
    r.error = error_;
    r.frames = frames_;
    r.frames_dropped = frames_dropped_;
    r.scans = scans_;
    const double now = steadySeconds();
    if (scan_times_.size() >= 2 && scan_times_.back() > now - 1.0)
      r.scan_rate = (scan_times_.size() - 1) / (scan_times_.back() - scan_times_.front());
    if (rate_.size() >= 2 && rate_.back().first > rate_.front().first)
      r.message_rate =
          (rate_.back().second - rate_.front().second) / (rate_.back().first - rate_.front().first);
    if (control_sub_) {
      r.control = control_holder_.empty()         ? "nobody"
                  : control_holder_ == client_id_ ? "this console"
                                                  : "console " + control_holder_;
    }
  }
  if (c) {
    const FoxgloveClientStats s = c->stats();
    r.open = s.open;
    r.server = s.server_name;
    r.rtt_ms = s.open ? s.rtt_ms : -1;
  }
  return r;
}

RobotSnapshot RemoteLink::snapshot() const {
  RobotSnapshot s;
  const RemoteStatus r = status();
  std::lock_guard<std::mutex> lk(mu_);
  s.port = r.url;
  s.identity = r.server.empty() ? "remote robot" : r.server + " (remote)";
  s.link = r.open  ? dev::arcos::LinkState::kConnected
           : lost_ ? dev::arcos::LinkState::kLost
                   : dev::arcos::LinkState::kDisconnected;
  s.connecting = !r.open && !lost_;
  s.error = r.open ? "" : error_;
  s.state = state_;
  s.state.motors_enabled = r.open && !estop_latched_;
  s.estop_latched = estop_latched_;
  s.teleop_held = held_;
  s.commands_sent = commands_sent_;
  return s;
}

}  // namespace waymark::console
