#include "agent/vda_link.h"

#include <chrono>
#include <cmath>
#include <cstdio>

#include "common/stats.h"

namespace waymark::agent {

namespace {

constexpr double kTickS = 0.1;          // the vehicle's loop, and visualization's period
constexpr size_t kInboxMessages = 256;  // messages waiting for the loop; past it they are dropped
constexpr const char* kTooLarge = "#too-large";

}  // namespace

std::string VdaLink::check(const Options& o) {
  std::string host;
  uint16_t port = 0;
  bool tls = false;
  if (std::string why = dev::parseMqttUrl(o.url, host, port, tls); !why.empty())
    return "--vda5050 " + why;
  for (const auto& [what, v] :
       {std::pair<const char*, const std::string&>{"--vda-interface", o.id.interface_name},
        {"--manufacturer", o.id.manufacturer},
        {"--serial-number", o.id.serial_number}})
    if (std::string why = fleet::checkTopicLevel(what, v); !why.empty()) return why;
  return "";
}

VdaLink::VdaLink(console::ConsoleController& c, Options o)
    : c_(c), opt_(std::move(o)), vehicle_([&] {
        fleet::VdaVehicle::Config cfg;
        cfg.id = opt_.id;
        cfg.map_id = opt_.map_id;
        return cfg;
      }()) {}

VdaLink::~VdaLink() {
  stop();
}

Status VdaLink::start() {
  dev::MqttClient::Options o;
  o.url = opt_.url;
  o.ca_file = opt_.ca_file;
  o.client_id = opt_.id.manufacturer + "_" + opt_.id.serial_number;
  o.keepalive_s = opt_.keepalive_s;
  o.subscriptions = {opt_.id.topic("order"), opt_.id.topic("instantActions")};
  // The last will: CONNECTIONBROKEN, retained, QoS 1 (6.14); its header is the connect time's.
  o.will_topic = opt_.id.topic("connection");
  o.will_payload = vehicle_.connection("CONNECTIONBROKEN", unixMs());
  dev::MqttClient::Hooks h;
  h.connected = [this] { connected_event_ = true; };
  h.disconnected = [this](bool expected) {
    if (!expected)
      c_.log(console::LogLine::kWarning,
             "VDA 5050: lost the broker; the vehicle goes on to the end of its released base, "
             "and connects again");
  };
  h.warn = [this](const std::string& w) { c_.log(console::LogLine::kWarning, "VDA 5050: " + w); };
  auto inbox = [this](std::string level, std::string payload) {
    std::lock_guard<std::mutex> lock(mu_);
    if (inbox_.size() < kInboxMessages) inbox_.emplace_back(std::move(level), std::move(payload));
  };
  h.message = [inbox](const std::string& topic, const std::string& payload, bool) {
    inbox(topic.substr(topic.rfind('/') + 1), payload);
  };
  h.too_large = [inbox](const std::string& topic, size_t) {
    inbox(topic.substr(topic.rfind('/') + 1) + kTooLarge, "");
  };
  if (Status st = mqtt_.start(o, h); !st) return {st.code(), "VDA 5050: " + st.message()};
  running_ = true;
  thread_ = std::thread([this] { loop(); });
  c_.log(console::LogLine::kInfo, "VDA 5050: vehicle " + opt_.id.topic("") + " on " + opt_.url);
  return Status::ok();
}

void VdaLink::stop() {
  if (!running_.exchange(false)) return;
  if (thread_.joinable()) thread_.join();
  // A clean goodbye: OFFLINE, then DISCONNECT (the broker drops the last will).
  if (mqtt_.connected()) {
    publish("connection", vehicle_.connection("OFFLINE", unixMs()), 1, true);
    mqtt_.flush(0.2);
  }
  mqtt_.stop();
}

void VdaLink::publish(const std::string& topic, const std::string& payload, int qos, bool retain) {
  mqtt_.publish(opt_.id.topic(topic), payload, qos, retain);
}

void VdaLink::publishFactsheet() {
  const dev::arcos::RobotModel rm = c_.drive().robotModel();
  fleet::VehicleModel m;
  m.series = rm.subtype;
  m.speed_max_mps = rm.max_vel_mmps / 1000;
  m.accel_mps2 = rm.trans_accel_mmps2 / 1000;
  m.decel_mps2 = rm.trans_decel_mmps2 / 1000;
  m.width_m = rm.width_mm / 1000;
  m.length_m = rm.length_mm / 1000;
  m.length_front_m = rm.length_front_mm / 1000;
  m.gripper = c_.robot().state.has_gripper;
  publish("factsheet", vehicle_.factsheet(m, unixMs()), 0, true);
}

fleet::VehicleSense VdaLink::sense() const {
  fleet::VehicleSense s;
  s.t = steadySeconds();
  const console::RobotSnapshot r = c_.robot();
  s.link_ok = r.link == dev::arcos::LinkState::kConnected;
  s.estop_latched = r.estop_latched;
  s.teleop_held = r.teleop_held;
  s.v = r.state.v_mps;
  s.w = r.state.w_radps;
  s.battery_v = r.state.battery_v;
  const dev::arcos::GripperStatus g = dev::arcos::gripperStatus(r.state);
  s.gripper_present = g.present;
  s.paddles_open = g.open;
  s.lift_down = g.lift_down;
  const console::MapSnapshot m = c_.map();
  s.pose_valid = m.pose_valid;
  s.x = m.pose.x;
  s.y = m.pose.y;
  s.theta = m.pose.yaw;
  s.sigma_m = std::sqrt(std::max(m.covariance(0, 0), m.covariance(1, 1)));
  s.nav = m.nav_state;
  const console::MissionSnapshot ms = c_.mission();
  s.mission_active = ms.active;
  s.mission_state = ms.state;
  s.mission_reason = ms.reason;
  return s;
}

void VdaLink::carryOut(const fleet::VehicleCommands& cmd, const fleet::VehicleSense& s) {
  for (const std::string& line : cmd.log) c_.log(console::LogLine::kInfo, line);
  console::RobotDrive& d = c_.drive();
  if (cmd.end_pick) d.abortMission(cmd.end_pick_why);
  if (cmd.stop) d.cancelGoal(cmd.stop_why);
  if (cmd.pause_mission) d.setMissionPaused(*cmd.pause_mission);
  for (const servo::GripperRequest g : cmd.gripper) d.gripper(dev::arcos::gripperCommandFor(g));
  if (cmd.start_pick) d.startMission(servo::ControllerKind::kProportional);
  if (cmd.goal_x && cmd.goal_y) d.setGoal({*cmd.goal_x, *cmd.goal_y}, cmd.goal_yaw);
  if (!mqtt_.connected()) return;  // the vehicle goes on; the broker hears again once back
  if (cmd.factsheet_due) publishFactsheet();
  if (cmd.state_due || vehicle_.stateDue(s))
    publish("state", vehicle_.state(s, unixMs()), 0, false);
}

void VdaLink::loop() {
  double next = steadySeconds();
  while (running_) {
    next += kTickS;
    fleet::VehicleSense s = sense();
    if (connected_event_.exchange(false)) {
      publish("connection", vehicle_.connection("ONLINE", unixMs()), 1, true);
      publishFactsheet();
      publish("state", vehicle_.state(s, unixMs()), 0, false);
    }
    std::deque<std::pair<std::string, std::string>> inbox;
    {
      std::lock_guard<std::mutex> lock(mu_);
      inbox.swap(inbox_);
    }
    fleet::VehicleCommands cmd;
    for (const auto& [topic, payload] : inbox) {
      if (const size_t at = topic.find(kTooLarge); at != std::string::npos)
        vehicle_.refuseMessage(topic.substr(0, at),
                               "a message past " +
                                   std::to_string(dev::MqttClient::kMaxPayload >> 10) +
                                   " KiB, not read",
                               cmd);
      else if (topic == "order")
        vehicle_.onOrder(payload, s, cmd);
      else if (topic == "instantActions")
        vehicle_.onInstantActions(payload, s, cmd);
    }
    vehicle_.tick(s, cmd);
    carryOut(cmd, s);
    if (mqtt_.connected()) publish("visualization", vehicle_.visualization(s, unixMs()), 0, false);
    const double wait = next - steadySeconds();
    if (wait > 0)
      std::this_thread::sleep_for(std::chrono::duration<double>(wait));
    else
      next = steadySeconds();  // a busy machine: no burst to catch up
  }
}

}  // namespace waymark::agent
