#include "agent/foxglove_server.h"

#include <array>
#include <chrono>
#include <cstring>
#include <deque>
#include <set>

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <nlohmann/json.hpp>

#include "console/foxglove_protocol.h"

namespace waymark::agent {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;
using json = nlohmann::json;

using namespace foxglove;

namespace {

json advertisement(const ServerChannel& c) {
  return {{"id", c.id},
          {"topic", c.topic},
          {"encoding", c.encoding},
          {"schemaName", c.schema_name},
          {"schema", c.schema},
          {"schemaEncoding", c.schema_encoding}};
}

/// The value of `key` in the query of a request target ("/?token=abc&x=1").
std::string queryValue(const std::string& target, const std::string& key) {
  const size_t q = target.find('?');
  if (q == std::string::npos) return {};
  size_t i = q + 1;
  while (i < target.size()) {
    size_t amp = target.find('&', i);
    if (amp == std::string::npos) amp = target.size();
    const std::string kv = target.substr(i, amp - i);
    const size_t eq = kv.find('=');
    if (eq != std::string::npos && kv.substr(0, eq) == key) return kv.substr(eq + 1);
    i = amp + 1;
  }
  return {};
}

/// Compares in time independent of where the strings differ (a token is a secret).
bool sameSecret(const std::string& a, const std::string& b) {
  if (a.size() != b.size()) return false;
  unsigned char d = 0;
  for (size_t i = 0; i < a.size(); ++i) d |= static_cast<unsigned char>(a[i] ^ b[i]);
  return d == 0;
}

}  // namespace

struct FoxgloveServer::Impl {
  asio::io_context ioc;
  std::unique_ptr<tcp::acceptor> acceptor;
  Options opt;
  Handlers handlers;
  std::atomic<size_t>* clients = nullptr;
  uint64_t session_id = 0;

  mutable std::mutex mu;  // the channels, the sessions and the subscriber counts
  std::map<std::string, ServerChannel> channels;  // by topic
  std::map<uint32_t, std::string> topics;         // by id
  std::map<uint32_t, int> subscribers;
  std::set<std::shared_ptr<Session>> sessions;
  uint32_t next_channel = 1;
  uint64_t next_client = 1;

  std::atomic<uint64_t> sent_messages{0}, sent_bytes{0}, dropped{0}, refused{0}, client_messages{0};

  void accept();
  std::vector<std::shared_ptr<Session>> all() const {
    std::lock_guard<std::mutex> lk(mu);
    return {sessions.begin(), sessions.end()};
  }
};

class FoxgloveServer::Session : public std::enable_shared_from_this<Session> {
 public:
  Session(Impl& impl, tcp::socket socket) : impl_(impl), ws_(std::move(socket)) {}

  void start() {
    beast::get_lowest_layer(ws_).expires_after(std::chrono::seconds(10));  // the upgrade request
    http::async_read(ws_.next_layer(), rbuf_, req_,
                     [self = shared_from_this()](beast::error_code ec, size_t) { self->onRequest(ec); });
  }

  uint64_t id() const { return id_; }
  bool authorized() const { return authorized_; }

  /// On the server's thread: a message on a channel, if this client subscribes to it.
  void send(uint32_t channel, uint64_t stamp_ns, const std::shared_ptr<const std::vector<uint8_t>>& payload,
            bool droppable) {
    const auto it = sub_of_channel_.find(channel);
    if (it == sub_of_channel_.end()) return;
    Out o;
    o.binary = true;
    o.head[0] = kMessageData;
    const uint32_t sub = it->second;
    for (int i = 0; i < 4; ++i) o.head[1 + i] = static_cast<uint8_t>(sub >> (8 * i));
    for (int i = 0; i < 8; ++i) o.head[5 + i] = static_cast<uint8_t>(stamp_ns >> (8 * i));
    o.payload = payload;
    o.channel = channel;
    o.droppable = droppable;
    o.bytes = 13 + payload->size();
    enqueue(std::move(o));
  }

  /// A binary message whole (no channel): a service's response, the server's time.
  void sendRaw(std::shared_ptr<const std::vector<uint8_t>> bytes) {
    Out o;
    o.binary = true;
    o.bytes = bytes->size();
    o.payload = std::move(bytes);
    o.head_size = 0;
    enqueue(std::move(o));
  }

  void sendText(const json& j) {
    Out o;
    o.text = j.dump();
    o.bytes = o.text.size();
    enqueue(std::move(o));
  }

  void status(int level, const std::string& message) { sendText({{"op", "status"}, {"level", level}, {"message", message}}); }

  void close() {
    if (closed_) return;
    closed_ = true;
    beast::error_code ec;
    beast::get_lowest_layer(ws_).socket().close(ec);
    if (!open_) return;
    {
      std::lock_guard<std::mutex> lk(impl_.mu);
      for (const auto& [sub, ch] : channel_of_sub_) --impl_.subscribers[ch];
      impl_.sessions.erase(shared_from_this());
    }
    --*impl_.clients;
    if (impl_.handlers.disconnected) impl_.handlers.disconnected(id_, authorized_);
  }

 private:
  struct Out {
    bool binary = false;
    std::string text;
    std::array<uint8_t, 13> head{};
    size_t head_size = 13;  // 0: the payload is the whole message
    std::shared_ptr<const std::vector<uint8_t>> payload;
    uint32_t channel = 0;
    bool droppable = false;
    size_t bytes = 0;
  };

  void onRequest(beast::error_code ec) {
    if (ec) return;
    if (!websocket::is_upgrade(req_)) return reject(http::status::upgrade_required, "a WebSocket upgrade is expected");
    // The subprotocol the client offers must be ours (a list, comma-separated).
    const std::string offered(req_[http::field::sec_websocket_protocol]);
    bool ours = false;
    size_t i = 0;
    while (i <= offered.size()) {
      size_t comma = offered.find(',', i);
      if (comma == std::string::npos) comma = offered.size();
      std::string p = offered.substr(i, comma - i);
      p.erase(0, p.find_first_not_of(" \t"));
      p.erase(p.find_last_not_of(" \t") + 1);
      ours = ours || p == kSubprotocol;
      i = comma + 1;
    }
    if (!ours) return reject(http::status::bad_request, std::string("the subprotocol must be ") + kSubprotocol);
    const std::string token = queryValue(std::string(req_.target()), "token");
    authorized_ = impl_.opt.token.empty() || sameSecret(token, impl_.opt.token);
    beast::get_lowest_layer(ws_).expires_never();
    ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
    const std::string name = impl_.opt.name;
    ws_.set_option(websocket::stream_base::decorator([name](websocket::response_type& res) {
      res.set(http::field::sec_websocket_protocol, kSubprotocol);
      res.set(http::field::server, name);
    }));
    ws_.read_message_max(impl_.opt.max_client_message);
    ws_.async_accept(req_, [self = shared_from_this()](beast::error_code e) {
      if (!e) self->onOpen();
    });
  }

  void reject(http::status status, const std::string& why) {
    ++impl_.refused;
    auto res = std::make_shared<http::response<http::string_body>>(status, req_.version());
    res->set(http::field::server, impl_.opt.name);
    res->set(http::field::content_type, "text/plain");
    res->body() = why + "\n";
    res->prepare_payload();
    http::async_write(ws_.next_layer(), *res, [self = shared_from_this(), res](beast::error_code, size_t) { self->close(); });
  }

  void onOpen() {
    std::vector<ServerChannel> channels;
    {
      std::lock_guard<std::mutex> lk(impl_.mu);
      id_ = impl_.next_client++;
      impl_.sessions.insert(shared_from_this());
      for (const auto& [t, c] : impl_.channels) channels.push_back(c);
    }
    open_ = true;
    ++*impl_.clients;
    json caps = {"clientPublish", "time"};
    if (impl_.handlers.get_parameters && impl_.handlers.set_parameter) caps.push_back("parameters");
    const bool services = impl_.handlers.call && !impl_.handlers.services.empty();
    if (services) caps.push_back("services");
    sendText({{"op", "serverInfo"},
              {"name", impl_.opt.name},
              {"capabilities", caps},
              {"supportedEncodings", {"cdr"}},
              {"metadata", {{"authorized", authorized_ ? "true" : "false"}, {"clientId", std::to_string(id_)}}},
              {"sessionId", std::to_string(impl_.session_id)}});
    json list = json::array();
    for (const auto& c : channels) list.push_back(advertisement(c));
    sendText({{"op", "advertise"}, {"channels", list}});
    if (services) {
      json svc = json::array();
      for (size_t k = 0; k < impl_.handlers.services.size(); ++k) {
        const ServiceSpec& s = impl_.handlers.services[k];
        svc.push_back({{"id", k + 1}, {"name", s.name}, {"type", s.type}, {"requestSchema", s.request_schema},
                       {"responseSchema", s.response_schema}});
      }
      sendText({{"op", "advertiseServices"}, {"services", svc}});
    }
    read();
  }

  void read() {
    ws_.async_read(rbuf_, [self = shared_from_this()](beast::error_code ec, size_t) {
      if (ec) {
        if (ec == websocket::error::message_too_big) ++self->impl_.refused;
        return self->close();
      }
      const auto data = rbuf_data(self->rbuf_);
      if (self->ws_.got_text()) self->onText(std::string(data.begin(), data.end()));
      else self->onBinary(data);
      self->rbuf_.consume(self->rbuf_.size());
      self->read();
    });
  }

  static std::vector<uint8_t> rbuf_data(const beast::flat_buffer& b) {
    const auto* p = static_cast<const uint8_t*>(b.data().data());
    return {p, p + b.size()};
  }

  void refuse(const std::string& why) {
    ++impl_.refused;
    status(2, why);
  }

  void onText(const std::string& text) {
    const json j = json::parse(text, nullptr, false);
    if (j.is_discarded() || !j.is_object() || !j.contains("op") || !j["op"].is_string())
      return refuse("malformed message: a JSON object with an \"op\" is expected");
    const std::string op = j["op"];
    try {
      if (op == "subscribe") return subscribe(j.at("subscriptions"));
      if (op == "unsubscribe") {
        for (const auto& s : j.at("subscriptionIds")) unsubscribe(s.get<uint32_t>());
        return;
      }
      if (op == "advertise") {
        for (const auto& c : j.at("channels"))
          client_channels_[c.at("id").get<uint32_t>()] = {c.at("id").get<uint32_t>(), c.at("topic").get<std::string>(),
                                                          c.at("encoding").get<std::string>(),
                                                          c.value("schemaName", std::string()), "", ""};
        return;
      }
      if (op == "unadvertise") {
        for (const auto& c : j.at("channelIds")) client_channels_.erase(c.get<uint32_t>());
        return;
      }
      if ((op == "getParameters" || op == "setParameters") && impl_.handlers.get_parameters &&
          impl_.handlers.set_parameter)
        return parameters(op, j);
    } catch (const json::exception& e) {
      return refuse("malformed " + op + ": " + e.what());
    }
    refuse("unsupported op \"" + op + "\"");
  }

  /// getParameters answers with the values; setParameters sets each (a refusal is a status
  /// message) and, when the request has an id, answers with the values now.
  void parameters(const std::string& op, const json& j) {
    std::vector<std::string> names;
    if (op == "getParameters") {
      for (const auto& n : j.value("parameterNames", json::array())) names.push_back(n.get<std::string>());
    } else {
      for (const auto& p : j.at("parameters")) {
        const std::string name = p.at("name").get<std::string>();
        names.push_back(name);
        if (!p.contains("value") || !p["value"].is_number()) {
          refuse(name + ": a number is expected");
          continue;
        }
        const std::string why = impl_.handlers.set_parameter(id_, authorized_, name, p["value"].get<double>());
        if (!why.empty()) refuse(why);
      }
      if (!j.contains("id")) return;
    }
    json values = json::array();
    for (const auto& [name, v] : impl_.handlers.get_parameters(names))
      values.push_back({{"name", name}, {"value", v}, {"type", "float64"}});
    json out = {{"op", "parameterValues"}, {"parameters", values}};
    if (j.contains("id")) out["id"] = j["id"];
    sendText(out);
  }

  void subscribe(const json& subs) {
    for (const auto& s : subs) {
      const uint32_t sub = s.at("id").get<uint32_t>(), ch = s.at("channelId").get<uint32_t>();
      bool known;
      {
        std::lock_guard<std::mutex> lk(impl_.mu);
        known = impl_.topics.count(ch) > 0;
        if (known && !channel_of_sub_.count(sub) && !sub_of_channel_.count(ch)) ++impl_.subscribers[ch];
      }
      if (!known) {
        refuse("subscribe: no channel " + std::to_string(ch));
        continue;
      }
      if (channel_of_sub_.count(sub) || sub_of_channel_.count(ch)) {
        refuse("subscribe: subscription " + std::to_string(sub) + " or channel " + std::to_string(ch) + " is in use");
        continue;
      }
      channel_of_sub_[sub] = ch;
      sub_of_channel_[ch] = sub;
    }
  }

  void unsubscribe(uint32_t sub) {
    const auto it = channel_of_sub_.find(sub);
    if (it == channel_of_sub_.end()) return refuse("unsubscribe: no subscription " + std::to_string(sub));
    {
      std::lock_guard<std::mutex> lk(impl_.mu);
      --impl_.subscribers[it->second];
    }
    sub_of_channel_.erase(it->second);
    channel_of_sub_.erase(it);
  }

  static uint32_t u32At(const std::vector<uint8_t>& d, size_t at) { return foxglove::u32At(d.data() + at); }

  /// A service call: service id, call id, encoding, request; answered with the same ids.
  void onServiceCall(const std::vector<uint8_t>& d) {
    if (d.size() < 13) return refuse("service call: too short");
    const uint32_t service = u32At(d, 1), call = u32At(d, 5), elen = u32At(d, 9);
    if (elen > d.size() - 13) return refuse("service call: its encoding runs past the message");
    const std::string encoding(d.begin() + 13, d.begin() + 13 + elen);
    const auto& services = impl_.handlers.services;
    if (!impl_.handlers.call || service == 0 || service > services.size())
      return refuse("service call: no service " + std::to_string(service));
    if (encoding != "cdr") return refuse("service call: the agent takes cdr, not " + encoding);
    const std::vector<uint8_t> request(d.begin() + 13 + elen, d.end());
    auto response = std::make_shared<std::vector<uint8_t>>();
    const std::vector<uint8_t> payload = impl_.handlers.call(id_, authorized_, services[service - 1].name, request);
    response->push_back(kServiceCallResponse);
    for (uint32_t v : {service, call, static_cast<uint32_t>(encoding.size())}) putU32(*response, v);
    response->insert(response->end(), encoding.begin(), encoding.end());
    response->insert(response->end(), payload.begin(), payload.end());
    sendRaw(std::move(response));
  }

  void onBinary(const std::vector<uint8_t>& d) {
    if (!d.empty() && d[0] == kServiceCallRequest) return onServiceCall(d);
    if (d.size() < 5 || d[0] != kClientMessageData) return refuse("unsupported binary message");
    uint32_t ch = 0;
    for (int i = 0; i < 4; ++i) ch |= static_cast<uint32_t>(d[1 + i]) << (8 * i);
    const auto it = client_channels_.find(ch);
    if (it == client_channels_.end()) return refuse("message on a channel not advertised: " + std::to_string(ch));
    ++impl_.client_messages;
    if (!impl_.handlers.message) return;
    ClientMessage m;
    m.client = id_;
    m.authorized = authorized_;
    m.topic = it->second.topic;
    m.encoding = it->second.encoding;
    m.schema_name = it->second.schema_name;
    m.data.assign(d.begin() + 5, d.end());
    impl_.handlers.message(m);
  }

  void enqueue(Out o) {
    if (closed_ || !open_) return;
    const size_t first = writing_ ? 1 : 0;  // the front is being written
    if (o.droppable) {
      // A frame still waiting is stale once a newer one of its channel comes.
      for (size_t i = first; i < queue_.size(); ++i)
        if (queue_[i].droppable && queue_[i].channel == o.channel) {
          bytes_ += o.bytes - queue_[i].bytes;
          queue_[i] = std::move(o);
          ++impl_.dropped;
          return;
        }
      if (bytes_ + o.bytes > impl_.opt.queue_bytes) {
        ++impl_.dropped;
        return;
      }
      bytes_ += o.bytes;
      queue_.push_back(std::move(o));
    } else {
      // Commands, events and the protocol's own messages go ahead of the frames.
      size_t i = first;
      while (i < queue_.size() && !queue_[i].droppable) ++i;
      bytes_ += o.bytes;
      queue_.insert(queue_.begin() + static_cast<long>(i), std::move(o));
    }
    if (!writing_) writeNext();
  }

  void writeNext() {
    if (queue_.empty() || closed_) {
      writing_ = false;
      return;
    }
    writing_ = true;
    Out& o = queue_.front();
    ws_.binary(o.binary);
    auto done = [self = shared_from_this()](beast::error_code ec, size_t n) {
      if (ec) return self->close();
      ++self->impl_.sent_messages;
      self->impl_.sent_bytes += n;
      self->bytes_ -= self->queue_.front().bytes;
      self->queue_.pop_front();
      self->writeNext();
    };
    if (o.binary) {
      const std::array<asio::const_buffer, 2> b{asio::buffer(o.head.data(), o.head_size), asio::buffer(*o.payload)};
      ws_.async_write(b, done);
    } else {
      ws_.async_write(asio::buffer(o.text), done);
    }
  }

  Impl& impl_;
  websocket::stream<beast::tcp_stream> ws_;
  beast::flat_buffer rbuf_;
  http::request<http::string_body> req_;
  uint64_t id_ = 0;
  bool authorized_ = false, open_ = false, closed_ = false, writing_ = false;
  std::map<uint32_t, uint32_t> channel_of_sub_, sub_of_channel_;
  std::map<uint32_t, ServerChannel> client_channels_;
  std::deque<Out> queue_;
  size_t bytes_ = 0;
};

void FoxgloveServer::Impl::accept() {
  acceptor->async_accept(asio::make_strand(ioc), [this](beast::error_code ec, tcp::socket socket) {
    if (ec) {
      if (ec == asio::error::operation_aborted) return;
    } else {
      std::make_shared<Session>(*this, std::move(socket))->start();
    }
    accept();
  });
}

FoxgloveServer::FoxgloveServer() : impl_(std::make_unique<Impl>()) {}
FoxgloveServer::~FoxgloveServer() { stop(); }

Status FoxgloveServer::start(const Options& options, Handlers handlers) {
  impl_->opt = options;
  impl_->handlers = std::move(handlers);
  impl_->clients = &clients_;
  impl_->session_id = static_cast<uint64_t>(std::chrono::system_clock::now().time_since_epoch().count());
  beast::error_code ec;
  const auto address = asio::ip::make_address(options.host, ec);
  if (ec) return {StatusCode::kInvalidArgument, "--listen: " + options.host + " is not an address"};
  auto acceptor = std::make_unique<tcp::acceptor>(impl_->ioc);
  const tcp::endpoint ep(address, options.port);
  acceptor->open(ep.protocol(), ec);
  if (!ec) acceptor->set_option(asio::socket_base::reuse_address(true), ec);
  if (!ec) acceptor->bind(ep, ec);
  if (!ec) acceptor->listen(asio::socket_base::max_listen_connections, ec);
  if (ec)
    return {StatusCode::kIoError, "cannot listen on " + options.host + ":" + std::to_string(options.port) + ": " + ec.message()};
  port_ = acceptor->local_endpoint().port();
  impl_->acceptor = std::move(acceptor);
  impl_->accept();
  thread_ = std::thread([this] { impl_->ioc.run(); });
  return Status::ok();
}

void FoxgloveServer::stop() {
  if (!thread_.joinable()) return;
  asio::post(impl_->ioc, [this] {
    beast::error_code ec;
    impl_->acceptor->close(ec);
    for (const auto& s : impl_->all()) s->close();
  });
  // Let the closes run, then end the loop.
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  impl_->ioc.stop();
  thread_.join();
}

uint32_t FoxgloveServer::channel(const std::string& topic, const std::string& encoding, const std::string& schema_name,
                                 const std::string& schema, const std::string& schema_encoding) {
  ServerChannel c;
  std::vector<std::shared_ptr<Session>> to;
  {
    std::lock_guard<std::mutex> lk(impl_->mu);
    const auto it = impl_->channels.find(topic);
    if (it != impl_->channels.end()) return it->second.id;
    c = {impl_->next_channel++, topic, encoding, schema_name, schema, schema_encoding};
    impl_->channels[topic] = c;
    impl_->topics[c.id] = topic;
    to.assign(impl_->sessions.begin(), impl_->sessions.end());
  }
  const json adv = {{"op", "advertise"}, {"channels", {advertisement(c)}}};
  for (const auto& s : to) asio::post(impl_->ioc, [s, adv] { s->sendText(adv); });
  return c.id;
}

uint32_t FoxgloveServer::find(const std::string& topic) const {
  std::lock_guard<std::mutex> lk(impl_->mu);
  const auto it = impl_->channels.find(topic);
  return it == impl_->channels.end() ? 0 : it->second.id;
}

bool FoxgloveServer::subscribed(uint32_t channel) const {
  std::lock_guard<std::mutex> lk(impl_->mu);
  const auto it = impl_->subscribers.find(channel);
  return it != impl_->subscribers.end() && it->second > 0;
}

void FoxgloveServer::publish(uint32_t channel, uint64_t stamp_ns, std::shared_ptr<const std::vector<uint8_t>> payload,
                             bool droppable) {
  for (const auto& s : impl_->all())
    asio::post(impl_->ioc, [s, channel, stamp_ns, payload, droppable] { s->send(channel, stamp_ns, payload, droppable); });
}

void FoxgloveServer::broadcastTime(uint64_t stamp_ns) {
  auto bytes = std::make_shared<std::vector<uint8_t>>(9, kTime);
  for (int i = 0; i < 8; ++i) (*bytes)[1 + i] = static_cast<uint8_t>(stamp_ns >> (8 * i));
  for (const auto& s : impl_->all()) asio::post(impl_->ioc, [s, bytes] { s->sendRaw(bytes); });
}

void FoxgloveServer::status(uint64_t client, int level, const std::string& message) {
  for (const auto& s : impl_->all())
    asio::post(impl_->ioc, [s, client, level, message] {
      if (client == 0 || s->id() == client) s->status(level, message);
    });
}

ServerStats FoxgloveServer::stats() const {
  ServerStats s;
  s.clients = clients_;
  s.sent_messages = impl_->sent_messages;
  s.sent_bytes = impl_->sent_bytes;
  s.dropped = impl_->dropped;
  s.refused = impl_->refused;
  s.client_messages = impl_->client_messages;
  return s;
}

}  // namespace waymark::agent
