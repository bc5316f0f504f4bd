#include "agent/agent_bridge.h"

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstdio>
#include <set>

#include "bus/topics.h"
#include "common/stats.h"
#include "record/cdr.h"
#include "record/ros_msgs.h"
#include "record/session_writer.h"

namespace waymark::agent {

namespace {

/// The session's ROS messages to the server's clients: a channel per topic, advertised the first
/// time, and a message only where some client subscribes.
class ServerSink : public rec::RosSink {
 public:
  explicit ServerSink(FoxgloveServer& s) : server_(s) {}
  bool droppable = true;
  Status put(const std::string& topic, const rec::RosType& type, uint64_t stamp_ns,
             std::vector<uint8_t> data, const std::map<std::string, std::string>&) override {
    const uint32_t ch = server_.channel(topic, "cdr", type.name, type.definition, "ros2msg");
    if (server_.subscribed(ch))
      server_.publish(ch, stamp_ns, std::make_shared<const std::vector<uint8_t>>(std::move(data)),
                      droppable);
    return Status::ok();
  }

 private:
  FoxgloveServer& server_;
};

}  // namespace

FoxgloveServer::Handlers AgentBridge::handlers() {
  FoxgloveServer::Handlers h;
  h.message = [this](const ClientMessage& m) { onMessage(m); };
  h.disconnected = [this](uint64_t client, bool) { onDisconnected(client); };
  const std::string trigger = "bool success\nstring message\n";
  for (const char* s : bus::kServices) h.services.push_back({s, bus::kServiceType, "", trigger});
  h.call = [this](uint64_t client, bool authorized, const std::string& service,
                  const std::vector<uint8_t>&) {
    const auto [ok, message] = call(client, authorized, service);
    return rec::encodeTriggerResponse(ok, message);
  };
  h.get_parameters = [this](const std::vector<std::string>& names) { return params_.get(names); };
  h.set_parameter = [this](uint64_t client, bool authorized, const std::string& name,
                           double v) -> std::string {
    if (!authorized)
      return "setting " + name + " refused: it needs the agent's token (this console only watches)";
    const std::string why = params_.set(name, v);
    if (why.empty())
      c_.log(console::LogLine::kInfo, "agent: console " + std::to_string(client) + " set " + name +
                                          " = " + std::to_string(v));
    return why;
  };
  return h;
}

void AgentBridge::start() {
  if (running_.exchange(true)) return;
  thread_ = std::thread([this] { loop(); });
  deadman_thread_ = std::thread([this] { deadmanLoop(); });
}

void AgentBridge::stop() {
  {
    std::lock_guard<std::mutex> lk(mu_);
    running_ = false;
  }
  deadman_cv_.notify_all();
  if (thread_.joinable()) thread_.join();
  if (deadman_thread_.joinable()) deadman_thread_.join();
}

void AgentBridge::deadmanLoop() {
  // A timer set at each Twist: the thread sleeps until the last one's deadline, or until woken
  // by the next Twist (which moves the deadline) or by stop().
  const auto deadman = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(kDeadmanS));
  std::unique_lock<std::mutex> lk(mu_);
  while (running_) {
    if (!holding_) {
      deadman_cv_.wait(lk);
      continue;
    }
    const auto deadline = last_teleop_ + deadman;
    if (std::chrono::steady_clock::now() < deadline) {
      deadman_cv_.wait_until(lk, deadline);
      continue;  // woken early, or the deadline came: look again
    }
    holding_ = false;
    c_.drive().releaseMotion();
    c_.log(console::LogLine::kWarning, "agent: no teleop from console " +
                                           std::to_string(controller_) + " for " +
                                           std::to_string(static_cast<int>(kDeadmanS * 1000)) +
                                           " ms — robot stopped (deadman)");
  }
}

std::string AgentBridge::readTwist(const std::vector<uint8_t>& data, double& v, double& w) const {
  // geometry_msgs/msg/Twist in plain CDR: the 4-byte encapsulation, then six float64.
  constexpr size_t kTwistBytes = 4 + 6 * 8;
  double x[6] = {};
  rec::CdrReader r(data.data(), data.size());
  for (double& e : x) e = r.f64();
  const std::string topic = bus::kCmdVel.name;
  if (!r.ok()) return topic + " is not a " + bus::kCmdVel.ros_type + " in CDR";
  if (data.size() != kTwistBytes)
    return topic + " has " + std::to_string(data.size() - kTwistBytes) + " bytes after its Twist";
  for (double e : x)
    if (!std::isfinite(e)) return topic + " holds a value that is not a finite number";
  const dev::arcos::RobotModel m = c_.drive().robotModel();
  const double vmax = m.max_vel_mmps / 1000, wmax = m.max_rvel_dps * M_PI / 180;
  if (std::abs(x[0]) > kTwistBoundFactor * vmax || std::abs(x[5]) > kTwistBoundFactor * wmax) {
    char why[160];
    std::snprintf(
        why, sizeof why,
        "%s (%.3g m/s, %.3g rad/s) is past %g times the robot's limits (%.2f m/s, %.2f rad/s)",
        bus::kCmdVel.name, x[0], x[5], kTwistBoundFactor, vmax, wmax);
    return why;
  }
  v = x[0];
  w = x[5];
  return {};
}

void AgentBridge::loop() {
  bus::Bus& bus = c_.messageBus();
  auto sub = bus.subscribe({"/"}, 64, false);  // the streams, not the panels' views
  ServerSink sink(server_);
  rec::SessionWriter session(sink);
  // The cameras' channels are offered from the start, so that a client can ask for a camera
  // that runs only when somebody takes its frames (a forward camera).
  // Each camera also has a preview for a slow network: half the size, at most 10 frames a
  // second (/NAME/preview/image_raw and its camera_info).
  struct CameraChannels {
    std::string name;
    uint32_t image, info, preview, preview_info;
    double last_preview = 0;
  };
  std::vector<CameraChannels> cameras;
  const rec::RosType& image = rec::rosImage();
  const rec::RosType& info = rec::rosCameraInfo();
  auto channel = [&](const std::string& topic, const rec::RosType& t) {
    return server_.channel(topic, "cdr", t.name, t.definition, "ros2msg");
  };
  for (const std::string& name : c_.cameras().cameraBusNames())
    cameras.push_back({name, channel(bus::kImage.on(name), image),
                       channel(bus::kCameraInfo.on(name), info), channel(previewTopic(name), image),
                       channel(bus::kPreviewCameraInfo.on(name), info)});
  auto streamed = [&](const CameraChannels& c) {
    return server_.subscribed(c.image) || server_.subscribed(c.info) ||
           server_.subscribed(c.preview) || server_.subscribed(c.preview_info);
  };
  // Who holds control, for every console: on each change and once a second.
  const rec::RosType& text = rec::rosString();
  const uint32_t control_ch =
      server_.channel(kControlTopic, "cdr", text.name, text.definition, "ros2msg");
  double last_streams = 0, last_control = 0;
  uint64_t told_controller = UINT64_MAX;
  std::set<std::string> untold;  // topics whose messages could not be encoded, told once
  bus::Message m;
  while (running_) {
    if (steadySeconds() - last_streams > 0.2) {
      last_streams = steadySeconds();
      for (const auto& c : cameras) c_.cameras().setCameraStreamed(c.name, streamed(c));
      server_.broadcastTime(bus::wallNs(last_streams));  // the time capability: ten times a second
    }
    {
      uint64_t holder;
      {
        std::lock_guard<std::mutex> lk(mu_);
        holder = controller_;
      }
      if ((holder != told_controller || steadySeconds() - last_control > 1.0) &&
          server_.subscribed(control_ch)) {
        told_controller = holder;
        last_control = steadySeconds();
        server_.publish(control_ch, bus::wallNs(last_control),
                        std::make_shared<const std::vector<uint8_t>>(
                            rec::encodeString(holder ? std::to_string(holder) : "")),
                        false);
      }
    }
    if (sub->wait(m, 0.02) && server_.hasClients()) {
      if (const auto* f = m.as<bus::CameraFrame>())
        for (auto& c : cameras)
          if (c.name == f->camera &&
              (server_.subscribed(c.preview) || server_.subscribed(c.preview_info)) &&
              steadySeconds() - c.last_preview >= 0.1) {
            c.last_preview = steadySeconds();
            publishPreview(*f, m.stamp_ns, c.preview, c.preview_info);
          }
      // A frame is encoded only for a client that takes it (its channel exists from the first).
      const uint32_t ch = m.as<bus::CameraFrame>() ? server_.find(m.topic) : 0;
      if (!ch || server_.subscribed(ch)) {
        sink.droppable = m.delivery == bus::Delivery::kLatest;
        // A message the bridge cannot encode is told once for its topic; the stream goes on.
        if (const Status st = writeBusMessage(session, m); !st && untold.insert(m.topic).second)
          c_.log(console::LogLine::kError, "agent: " + m.topic + " not streamed: " + st.text());
      }
    }
  }
  bus.unsubscribe(sub);
}

std::string AgentBridge::previewTopic(const std::string& camera) {
  return bus::kPreviewImage.on(camera);
}

void AgentBridge::publishPreview(const bus::CameraFrame& f, uint64_t stamp_ns, uint32_t image_ch,
                                 uint32_t info_ch) {
  if (f.image.empty()) return;
  cv::Mat half;
  cv::resize(f.image, half, cv::Size(f.image.cols / 2, f.image.rows / 2), 0, 0, cv::INTER_AREA);
  // The calibration of the half-size image: focal lengths halve, and the principal point too,
  // about pixel centres (a pixel's centre u maps to (u + 0.5) / 2 − 0.5).
  loc::CameraInfo info = f.info;
  info.width = half.cols;
  info.height = half.rows;
  info.fx /= 2;
  info.fy /= 2;
  info.cx = (info.cx + 0.5) / 2 - 0.5;
  info.cy = (info.cy + 0.5) / 2 - 0.5;
  const rec::Header h{stamp_ns, f.camera + "_optical_frame"};
  server_.publish(info_ch, stamp_ns,
                  std::make_shared<const std::vector<uint8_t>>(rec::encodeCameraInfo(h, info)),
                  true);
  server_.publish(image_ch, stamp_ns,
                  std::make_shared<const std::vector<uint8_t>>(rec::encodeImage(h, half)), true);
}

void AgentBridge::onMessage(const ClientMessage& m) {
  if (m.topic == bus::kEstop.name) {  // from any console, at any time
    c_.drive().estop();
    server_.status(m.client, 1, "E-STOP sent");
    return;
  }
  const bool teleop = m.topic == bus::kCmdVel.name, goal = m.topic == bus::kGoalPose.name,
             gripper = m.topic == bus::kGripper.name;
  if (!teleop && !goal && !gripper) {
    auto taken = [](const auto& t) { return std::string(t.name) + " (" + t.ros_type + ")"; };
    server_.status(m.client, 2,
                   "the agent takes " + taken(bus::kCmdVel) + ", " + taken(bus::kGoalPose) + ", " +
                       taken(bus::kGripper) + " and " + bus::kEstop.name + ", not " + m.topic);
    return;
  }
  const char* what = teleop ? "teleop" : goal ? "goal" : "gripper";
  if (!m.authorized) {
    server_.status(m.client, 2,
                   std::string(what) +
                       " refused: control needs the agent's token (this console only watches)");
    return;
  }
  double v = 0, w = 0;
  rec::Header h;
  rec::Pose2D target;
  std::string grip;
  dev::arcos::GripperCmd grip_cmd = dev::arcos::kGripStop;
  if (teleop) {
    if (const std::string why = readTwist(m.data, v, w); !why.empty()) {
      server_.status(m.client, 2, "teleop refused: " + why);
      return;
    }
  }
  const bool decoded =
      teleop ? true
      : goal ? rec::decodePose(m.data.data(), m.data.size(), false, h, target)
             : rec::decodeString(m.data.data(), m.data.size(), grip) &&
                   (grip == "grasp" || dev::arcos::gripperCommandFromName(grip, grip_cmd));
  if (!decoded) {
    server_.status(m.client, 2,
                   std::string(what) + " refused: " + m.topic + " is not a " +
                       (teleop ? std::string(bus::kCmdVel.ros_type)
                        : goal ? std::string(bus::kGoalPose.ros_type)
                               : std::string(bus::kGripper.ros_type) +
                                     " of grasp, open, close, stop, lift_up, lift_down, lift_stop, "
                                     "store or deploy") +
                       " in CDR");
    return;
  }
  std::lock_guard<std::mutex> lk(mu_);
  if (controller_ != 0 && controller_ != m.client) {
    server_.status(
        m.client, 2,
        std::string(what) + " refused: console " + std::to_string(controller_) + " has control");
    return;
  }
  if (controller_ != m.client) {
    controller_ = m.client;
    c_.log(console::LogLine::kInfo, "agent: console " + std::to_string(m.client) + " has control");
  }
  if (gripper) {
    if (grip == "grasp")
      c_.drive().grasp();
    else
      c_.drive().gripper(grip_cmd);
    return;
  }
  if (goal) {
    if (holding_) c_.drive().releaseMotion();
    holding_ = false;
    c_.drive().setGoal({target.x, target.y});
    return;
  }
  last_teleop_ = std::chrono::steady_clock::now();
  holding_ = c_.drive().holdMotion(v, w);
  deadman_cv_.notify_one();  // the deadline moved
}

void AgentBridge::onDisconnected(uint64_t client) {
  releaseControl(client, "went away");
}

std::pair<bool, std::string> AgentBridge::call(uint64_t client, bool authorized,
                                               const std::string& service) {
  if (!authorized)
    return {false, service + " refused: it needs the agent's token (this console only watches)"};
  const std::string who = "console " + std::to_string(client);
  if (service == bus::kTakeControl) {
    // Taken over (the console asked its operator first): the holder's teleop ends, the robot
    // stops, and the holder is told.
    std::lock_guard<std::mutex> lk(mu_);
    const uint64_t had = controller_;
    if (had == client) return {true, who + " has control already"};
    if (holding_) c_.drive().releaseMotion();
    holding_ = false;
    controller_ = client;
    if (had) server_.status(had, 1, "control taken over by " + who);
    c_.log(console::LogLine::kWarning,
           "agent: " + who + " took control" + (had ? " from console " + std::to_string(had) : ""));
    return {true,
            had ? "control taken over from console " + std::to_string(had) : who + " has control"};
  }
  if (service == bus::kReleaseControl) {
    {
      std::lock_guard<std::mutex> lk(mu_);
      if (controller_ != client) return {false, who + " does not have control"};
    }
    releaseControl(client, "released it");
    return {true, "control released"};
  }
  if (service == bus::kMissionStart) {
    if (!c_.drive().startMission(servo::ControllerKind::kProportional))
      return {false, "the mission did not start (the agent's log says why)"};
    return {true, "mission started by " + who};
  }
  if (service == bus::kMissionAbort) {
    if (!c_.missionActive()) return {false, "no mission is running"};
    c_.drive().abortMission("aborted by " + who);
    return {true, "mission aborted"};
  }
  if (service == bus::kMotorsEnable || service == bus::kMotorsDisable) {
    const bool on = service == bus::kMotorsEnable;
    c_.drive().enableMotors(on);
    return {true, std::string("motors ") +
                      (on ? "enabled (the E-STOP latch is cleared)" : "disabled") + " by " + who};
  }
  if (service == bus::kGoalCancel) {
    c_.drive().cancelGoal("cancelled by " + who);
    return {true, "goal cancelled"};
  }
  if (service == bus::kRecordStart) {
    if (c_.recorder().recording().active)
      return {false, "already recording to " + c_.recorder().recording().path};
    if (!c_.recorder().startRecording())
      return {false, "the recording did not start: " + c_.recorder().recording().error};
    return {true, c_.recorder().recording().path};
  }
  if (service == bus::kRecordStop) {
    const rec::RecorderStats before = c_.recorder().recording();
    if (!before.active) return {false, "not recording"};
    c_.recorder().stopRecording();
    const rec::RecorderStats s = c_.recorder().recording();
    return {s.error.empty(), s.path + ": " + std::to_string(s.messages) + " messages, " +
                                 std::to_string(s.bytes) + " bytes, " +
                                 std::to_string(before.dropped) + " dropped" +
                                 (s.error.empty() ? "" : " — " + s.error)};
  }
  return {false, "no service " + service};
}

void AgentBridge::releaseControl(uint64_t client, const std::string& why) {
  std::lock_guard<std::mutex> lk(mu_);
  if (client != controller_) return;
  controller_ = 0;
  if (holding_) c_.drive().releaseMotion();
  holding_ = false;
  c_.log(console::LogLine::kWarning, "agent: console " + std::to_string(client) + " in control " +
                                         why + " — robot stopped, control free");
}

}  // namespace waymark::agent
