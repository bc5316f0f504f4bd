#include "transport/mqtt_client.h"

#include <mosquitto.h>

#include <chrono>
#include <thread>

#include "common/parse.h"

namespace waymark::dev {

namespace {
struct MosquittoLib {
  MosquittoLib() { mosquitto_lib_init(); }
  ~MosquittoLib() { mosquitto_lib_cleanup(); }
};
}  // namespace

std::string parseMqttUrl(const std::string& url, std::string& host, uint16_t& port, bool& tls) {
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

MqttClient::~MqttClient() {
  stop();
}

Status MqttClient::start(Options o, Hooks h) {
  static MosquittoLib lib;
  opt_ = std::move(o);
  hooks_ = std::move(h);
  std::string host;
  uint16_t port = 0;
  bool tls = false;
  if (std::string why = parseMqttUrl(opt_.url, host, port, tls); !why.empty())
    return {StatusCode::kInvalidArgument, why};
  mq_ = mosquitto_new(opt_.client_id.empty() ? nullptr : opt_.client_id.c_str(), true, this);
  if (!mq_) return {StatusCode::kIoError, "cannot make an MQTT client"};
  mosquitto_connect_callback_set(mq_, &MqttClient::onConnect);
  mosquitto_disconnect_callback_set(mq_, &MqttClient::onDisconnect);
  mosquitto_message_callback_set(mq_, &MqttClient::onMessage);
  mosquitto_reconnect_delay_set(mq_, 1, 5, false);
  if (tls) {
    const int rc = mosquitto_tls_set(mq_, opt_.ca_file.empty() ? nullptr : opt_.ca_file.c_str(),
                                     opt_.ca_file.empty() ? "/etc/ssl/certs" : nullptr, nullptr,
                                     nullptr, nullptr);
    if (rc != MOSQ_ERR_SUCCESS)
      return {StatusCode::kInvalidArgument, std::string("TLS: ") + mosquitto_strerror(rc)};
  }
  if (!opt_.will_topic.empty())
    mosquitto_will_set(mq_, opt_.will_topic.c_str(), static_cast<int>(opt_.will_payload.size()),
                       opt_.will_payload.data(), 1, true);
  // Asynchronous: a broker that is down now is tried again by the loop thread.
  const int rc = mosquitto_connect_async(mq_, host.c_str(), port, opt_.keepalive_s);
  if (rc != MOSQ_ERR_SUCCESS && rc != MOSQ_ERR_ERRNO)
    return {StatusCode::kInvalidArgument, std::string("MQTT: ") + mosquitto_strerror(rc)};
  if (rc == MOSQ_ERR_ERRNO && hooks_.warn)
    hooks_.warn("the broker " + opt_.url + " is not reachable yet; trying again every few seconds");
  mosquitto_loop_start(mq_);
  return Status::ok();
}

bool MqttClient::publish(const std::string& topic, const std::string& payload, int qos,
                         bool retain) {
  if (!mq_ || !connected_) return false;
  return mosquitto_publish(mq_, nullptr, topic.c_str(), static_cast<int>(payload.size()),
                           payload.data(), qos, retain) == MOSQ_ERR_SUCCESS;
}

void MqttClient::flush(double timeout_s) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (mq_ && mosquitto_want_write(mq_) && std::chrono::steady_clock::now() < end)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
}

void MqttClient::stop() {
  if (!mq_) return;
  stopping_ = true;
  mosquitto_disconnect(mq_);
  mosquitto_loop_stop(mq_, false);
  mosquitto_destroy(mq_);
  mq_ = nullptr;
  connected_ = false;
}

void MqttClient::onConnect(mosquitto* m, void* self, int rc) {
  auto* me = static_cast<MqttClient*>(self);
  if (rc != 0) {
    if (me->hooks_.warn)
      me->hooks_.warn(std::string("the broker refused the connection: ") +
                      mosquitto_connack_string(rc));
    return;
  }
  for (const std::string& s : me->opt_.subscriptions) mosquitto_subscribe(m, nullptr, s.c_str(), 0);
  me->connected_ = true;
  if (me->hooks_.connected) me->hooks_.connected();
}

void MqttClient::onDisconnect(mosquitto*, void* self, int) {
  auto* me = static_cast<MqttClient*>(self);
  if (me->connected_.exchange(false) && me->hooks_.disconnected)
    me->hooks_.disconnected(me->stopping_);
}

void MqttClient::onMessage(mosquitto*, void* self, const mosquitto_message* msg) {
  auto* me = static_cast<MqttClient*>(self);
  if (static_cast<size_t>(msg->payloadlen) > kMaxPayload) {
    ++me->too_large_;
    if (me->hooks_.too_large)
      me->hooks_.too_large(msg->topic ? msg->topic : "", static_cast<size_t>(msg->payloadlen));
    return;
  }
  if (me->hooks_.message)
    me->hooks_.message(
        msg->topic ? msg->topic : "",
        std::string(static_cast<const char*>(msg->payload), static_cast<size_t>(msg->payloadlen)),
        msg->retain);
}

}  // namespace waymark::dev
