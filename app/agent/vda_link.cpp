#include "agent/vda_link.h"

#include <mosquitto.h>

#include <chrono>
#include <cmath>
#include <cstdio>

#include "common/parse.h"
#include "common/stats.h"

namespace waymark::agent {

namespace {

constexpr double kTickS = 0.1;  // the vehicle's loop, and visualization's period
/// An order or instant action past this is refused unread (an order of 1000 nodes is ~300 KB).
constexpr size_t kMaxPayload = 1u << 20;
constexpr size_t kInboxMessages = 256;  // messages waiting for the loop; past it they are dropped
constexpr const char* kTooLarge = "#too-large";

/// Splits mqtt://HOST[:PORT] / mqtts://…; "" when it is one.
std::string parseUrl(const std::string& url, std::string& host, uint16_t& port, bool& tls) {
  std::string rest;
  if (url.rfind("mqtt://", 0) == 0) {
    rest = url.substr(7);
    tls = false;
    port = 1883;
  } else if (url.rfind("mqtts://", 0) == 0) {
    rest = url.substr(8);
    tls = true;
    port = 8883;
  } else {
    return "takes mqtt://HOST[:PORT] or mqtts://HOST[:PORT], not " + url;
  }
  while (!rest.empty() && rest.back() == '/') rest.pop_back();
  if (rest.find(':') == std::string::npos) {
    host = rest;
    return host.empty() ? "names no host: " + url : "";
  }
  return parseHostPort(rest, host, port) ? "" : "takes mqtt://HOST[:PORT], not " + url;
}

struct MosquittoLib {
  MosquittoLib() { mosquitto_lib_init(); }
  ~MosquittoLib() { mosquitto_lib_cleanup(); }
};

}  // namespace

std::string VdaLink::check(const Options& o) {
  std::string host;
  uint16_t port = 0;
  bool tls = false;
  if (std::string why = parseUrl(o.url, host, port, tls); !why.empty()) return "--vda5050 " + why;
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
      }()) {
  static MosquittoLib lib;
  static_cast<void>(parseUrl(opt_.url, host_, port_, tls_));
}

VdaLink::~VdaLink() {
  stop();
}

int64_t VdaLink::nowMs() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

Status VdaLink::start() {
  const std::string client_id = opt_.id.manufacturer + "_" + opt_.id.serial_number;
  mq_ = mosquitto_new(client_id.c_str(), true, this);
  if (!mq_) return {StatusCode::kIoError, "VDA 5050: cannot make an MQTT client"};
  mosquitto_connect_callback_set(mq_, &VdaLink::onConnect);
  mosquitto_disconnect_callback_set(mq_, &VdaLink::onDisconnect);
  mosquitto_message_callback_set(mq_, &VdaLink::onMessage);
  mosquitto_reconnect_delay_set(mq_, 1, 5, false);
  if (tls_) {
    const int rc = mosquitto_tls_set(mq_, opt_.ca_file.empty() ? nullptr : opt_.ca_file.c_str(),
                                     opt_.ca_file.empty() ? "/etc/ssl/certs" : nullptr, nullptr,
                                     nullptr, nullptr);
    if (rc != MOSQ_ERR_SUCCESS)
      return {StatusCode::kInvalidArgument,
              std::string("VDA 5050: TLS: ") + mosquitto_strerror(rc)};
  }
  // The last will: CONNECTIONBROKEN, retained, QoS 1 (6.14); its header is the connect time's.
  const std::string will = vehicle_.connection("CONNECTIONBROKEN", nowMs());
  const std::string will_topic = opt_.id.topic("connection");
  mosquitto_will_set(mq_, will_topic.c_str(), static_cast<int>(will.size()), will.data(), 1, true);
  // Asynchronous: a broker that is down now is tried again by the loop thread.
  const int rc = mosquitto_connect_async(mq_, host_.c_str(), port_, opt_.keepalive_s);
  if (rc != MOSQ_ERR_SUCCESS && rc != MOSQ_ERR_ERRNO)
    return {StatusCode::kInvalidArgument, std::string("VDA 5050: ") + mosquitto_strerror(rc)};
  if (rc == MOSQ_ERR_ERRNO)
    c_.log(console::LogLine::kWarning,
           "VDA 5050: broker " + opt_.url + " not reachable yet; trying again every few seconds");
  mosquitto_loop_start(mq_);
  running_ = true;
  thread_ = std::thread([this] { loop(); });
  c_.log(console::LogLine::kInfo, "VDA 5050: vehicle " + opt_.id.topic("") + " on " + opt_.url);
  return Status::ok();
}

void VdaLink::stop() {
  if (!mq_) return;
  running_ = false;
  if (thread_.joinable()) thread_.join();
  if (connected_) {
    // A clean goodbye: OFFLINE, then DISCONNECT (the broker drops the last will).
    const std::string off = vehicle_.connection("OFFLINE", nowMs());
    int mid = 0;
    mosquitto_publish(mq_, &mid, opt_.id.topic("connection").c_str(), static_cast<int>(off.size()),
                      off.data(), 1, true);
    // Give the loop thread a moment to put it on the wire before the DISCONNECT.
    for (int i = 0; i < 20 && mosquitto_want_write(mq_); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  mosquitto_disconnect(mq_);
  mosquitto_loop_stop(mq_, false);
  mosquitto_destroy(mq_);
  mq_ = nullptr;
}

void VdaLink::onConnect(mosquitto* m, void* self, int rc) {
  auto* me = static_cast<VdaLink*>(self);
  if (rc != 0) {
    me->c_.log(console::LogLine::kWarning,
               std::string("VDA 5050: the broker refused the connection: ") +
                   mosquitto_connack_string(rc));
    return;
  }
  mosquitto_subscribe(m, nullptr, me->opt_.id.topic("order").c_str(), 0);
  mosquitto_subscribe(m, nullptr, me->opt_.id.topic("instantActions").c_str(), 0);
  me->connected_ = true;
  me->connected_event_ = true;
}

void VdaLink::onDisconnect(mosquitto*, void* self, int rc) {
  auto* me = static_cast<VdaLink*>(self);
  if (me->connected_.exchange(false) && rc != 0)
    me->c_.log(console::LogLine::kWarning,
               "VDA 5050: lost the broker; the vehicle goes on to the end of its released base, "
               "and connects again");
}

void VdaLink::onMessage(mosquitto*, void* self, const mosquitto_message* msg) {
  auto* me = static_cast<VdaLink*>(self);
  const std::string topic = msg->topic ? msg->topic : "";
  const std::string last = topic.substr(topic.rfind('/') + 1);
  std::lock_guard<std::mutex> lock(me->mu_);
  if (me->inbox_.size() >= kInboxMessages) return;  // a flood: the vehicle reads what it can
  if (static_cast<size_t>(msg->payloadlen) > kMaxPayload) {
    me->inbox_.emplace_back(last, std::string());  // refused, by size, in the loop
    me->inbox_.back().first += kTooLarge;
    return;
  }
  me->inbox_.emplace_back(last, std::string(static_cast<const char*>(msg->payload),
                                            static_cast<size_t>(msg->payloadlen)));
}

void VdaLink::publish(const std::string& topic, const std::string& payload, int qos, bool retain) {
  mosquitto_publish(mq_, nullptr, opt_.id.topic(topic).c_str(), static_cast<int>(payload.size()),
                    payload.data(), qos, retain);
}

void VdaLink::publishState(const fleet::VehicleSense& s) {
  publish("state", vehicle_.state(s, nowMs()), 0, false);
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
  publish("factsheet", vehicle_.factsheet(m, nowMs()), 0, true);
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
  for (const std::string& line : cmd.log) {
    c_.log(console::LogLine::kInfo, line);
    std::printf("waymark-agent: %s\n", line.c_str());  // the service's journal
  }
  if (!cmd.log.empty()) std::fflush(stdout);
  console::RobotDrive& d = c_.drive();
  if (cmd.end_pick) d.abortMission(cmd.end_pick_why);
  if (cmd.stop) d.cancelGoal(cmd.stop_why);
  if (cmd.pause_mission) d.setMissionPaused(*cmd.pause_mission);
  for (const servo::GripperRequest g : cmd.gripper) d.gripper(dev::arcos::gripperCommandFor(g));
  if (cmd.start_pick) d.startMission(servo::ControllerKind::kProportional);
  if (cmd.goal_x && cmd.goal_y) d.setGoal({*cmd.goal_x, *cmd.goal_y}, cmd.goal_yaw);
  if (!connected_) return;  // the vehicle goes on; the broker hears again once it is back
  if (cmd.factsheet_due) publishFactsheet();
  if (cmd.state_due || vehicle_.stateDue(s)) publishState(s);
}

void VdaLink::loop() {
  double next = steadySeconds();
  while (running_) {
    next += kTickS;
    fleet::VehicleSense s = sense();
    if (connected_event_.exchange(false)) {
      publish("connection", vehicle_.connection("ONLINE", nowMs()), 1, true);
      publishFactsheet();
      publishState(s);
    }
    std::deque<std::pair<std::string, std::string>> inbox;
    {
      std::lock_guard<std::mutex> lock(mu_);
      inbox.swap(inbox_);
    }
    fleet::VehicleCommands cmd;
    for (const auto& [topic, payload] : inbox) {
      if (const size_t at = topic.find(kTooLarge); at != std::string::npos)
        vehicle_.refuseMessage(
            topic.substr(0, at),
            "a message past " + std::to_string(kMaxPayload >> 10) + " KiB, not read", cmd);
      else if (topic == "order")
        vehicle_.onOrder(payload, s, cmd);
      else if (topic == "instantActions")
        vehicle_.onInstantActions(payload, s, cmd);
    }
    vehicle_.tick(s, cmd);
    carryOut(cmd, s);
    if (connected_) publish("visualization", vehicle_.visualization(s, nowMs()), 0, false);
    const double wait = next - steadySeconds();
    if (wait > 0)
      std::this_thread::sleep_for(std::chrono::duration<double>(wait));
    else
      next = steadySeconds();  // a busy machine: no burst to catch up
  }
}

}  // namespace waymark::agent
