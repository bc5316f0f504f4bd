// One client's session of the Foxglove WebSocket protocol (foxglove_session.h), whatever stream it
// runs on.
#include "agent/foxglove_session.h"

#include <malloc.h>

#include <openssl/crypto.h>
#include <openssl/sha.h>
#include <boost/beast/websocket.hpp>

#include "console/foxglove_protocol.h"

namespace waymark::agent {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
using json = nlohmann::json;
using Session = FoxgloveServer::Session;

using namespace foxglove;

namespace {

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

/// True when `offered` (Sec-WebSocket-Protocol: a comma-separated list) names ours.
bool offersOurSubprotocol(const std::string& offered) {
  size_t i = 0;
  while (i <= offered.size()) {
    size_t comma = offered.find(',', i);
    if (comma == std::string::npos) comma = offered.size();
    std::string p = offered.substr(i, comma - i);
    p.erase(0, p.find_first_not_of(" \t"));
    p.erase(p.find_last_not_of(" \t") + 1);
    if (p == kSubprotocol) return true;
    i = comma + 1;
  }
  return false;
}

std::vector<uint8_t> bufferBytes(const beast::flat_buffer& b) {
  const auto* p = static_cast<const uint8_t*>(b.data().data());
  return {p, p + b.size()};
}

constexpr size_t kTrimAfterBytes =
    1u << 20;  // a session that held this much trims the heap when it goes

}  // namespace

json foxgloveAdvertisement(const ServerChannel& c) {
  return {{"id", c.id},
          {"topic", c.topic},
          {"encoding", c.encoding},
          {"schemaName", c.schema_name},
          {"schema", c.schema},
          {"schemaEncoding", c.schema_encoding}};
}

bool sameSecret(const std::string& a, const std::string& b) {
  // Digests first, so that neither the place of the first difference nor the length shows in
  // the time taken.
  unsigned char da[SHA256_DIGEST_LENGTH], db[SHA256_DIGEST_LENGTH];
  SHA256(reinterpret_cast<const unsigned char*>(a.data()), a.size(), da);
  SHA256(reinterpret_cast<const unsigned char*>(b.data()), b.size(), db);
  return CRYPTO_memcmp(da, db, sizeof da) == 0;
}

Session::Session(Impl& impl) : impl_(impl) {}

void Session::send(uint32_t channel, uint64_t stamp_ns,
                   const std::shared_ptr<const std::vector<uint8_t>>& payload, bool droppable) {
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
  o.kind = droppable ? Kind::kFrame : Kind::kEvent;
  o.bytes = 13 + payload->size();
  enqueue(std::move(o));
}

void Session::sendRaw(std::shared_ptr<const std::vector<uint8_t>> bytes, Kind kind) {
  Out o;
  o.binary = true;
  o.bytes = bytes->size();
  o.payload = std::move(bytes);
  o.head_size = 0;
  o.kind = kind;
  enqueue(std::move(o));
}

void Session::sendText(const json& j, Kind kind) {
  Out o;
  o.text = j.dump();
  o.bytes = o.text.size();
  o.kind = kind;
  enqueue(std::move(o));
}

void Session::close() {
  if (closed_) return;
  closed_ = true;
  if (over_timer_) over_timer_->cancel();
  closeStream();
  // Everything the client made us hold goes with it (the message being written stays until its
  // write has failed).
  while (queue_.size() > (writing_ ? 1u : 0u)) queue_.pop_back();
  client_channels_.clear();
  if (peak_bytes_ >= kTrimAfterBytes) malloc_trim(0);
  if (!open_) return;
  {
    std::lock_guard<std::mutex> lk(impl_.mu);
    for (const auto& [sub, ch] : channel_of_sub_) --impl_.subscribers[ch];
    impl_.sessions.erase(shared_from_this());
  }
  --*impl_.clients;
  if (impl_.handlers.disconnected) impl_.handlers.disconnected(id_, authorized_);
}

// --- Opening: the upgrade request, the token, the server's first messages ---

void Session::onRequest(beast::error_code ec) {
  if (ec) return close();
  if (!beast::websocket::is_upgrade(req_))
    return reject(http::status::upgrade_required, "a WebSocket upgrade is expected");
  if (!offersOurSubprotocol(std::string(req_[http::field::sec_websocket_protocol])))
    return reject(http::status::bad_request,
                  std::string("the subprotocol must be ") + kSubprotocol);
  authorized_ = impl_.opt.token.empty() ||
                sameSecret(queryValue(std::string(req_.target()), "token"), impl_.opt.token);
  setTimeout({});
  acceptUpgrade([self = shared_from_this()](beast::error_code e) {
    if (e) return self->close();
    self->onOpen();
  });
}

void Session::reject(http::status status, const std::string& why) {
  ++impl_.refused;
  auto res = std::make_shared<http::response<http::string_body>>(status, req_.version());
  res->set(http::field::server, impl_.opt.name);
  res->set(http::field::content_type, "text/plain");
  res->body() = why + "\n";
  res->prepare_payload();
  writeResponse(res,
                [self = shared_from_this(), res](beast::error_code, size_t) { self->close(); });
}

void Session::onOpen() {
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
            {"metadata",
             {{"authorized", authorized_ ? "true" : "false"}, {"clientId", std::to_string(id_)}}},
            {"sessionId", std::to_string(impl_.session_id)}},
           Kind::kEvent);
  json list = json::array();
  for (const auto& c : channels) list.push_back(foxgloveAdvertisement(c));
  sendText({{"op", "advertise"}, {"channels", list}}, Kind::kEvent);
  if (services) {
    json svc = json::array();
    for (size_t k = 0; k < impl_.handlers.services.size(); ++k) {
      const ServiceSpec& s = impl_.handlers.services[k];
      svc.push_back({{"id", k + 1},
                     {"name", s.name},
                     {"type", s.type},
                     {"requestSchema", s.request_schema},
                     {"responseSchema", s.response_schema}});
    }
    sendText({{"op", "advertiseServices"}, {"services", svc}}, Kind::kEvent);
  }
  read();
}

// --- What the client sends ---

void Session::read() {
  readMessage([self = shared_from_this()](beast::error_code ec, size_t) {
    if (ec) {
      if (ec == beast::websocket::error::message_too_big) ++self->impl_.refused;
      return self->close();
    }
    const auto data = bufferBytes(self->rbuf_);
    if (self->gotText())
      self->onText(std::string(data.begin(), data.end()));
    else
      self->onBinary(data);
    self->rbuf_.consume(self->rbuf_.size());
    if (self->rbuf_.capacity() > (64u << 10))
      self->rbuf_.shrink_to_fit();  // one large message holds no memory
    if (!self->closed_) self->read();
  });
}

void Session::refuse(const std::string& why) {
  ++impl_.refused;
  status(2, why);
}

void Session::onText(const std::string& text) {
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
    if (op == "advertise") return advertise(j.at("channels"));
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

void Session::advertise(const json& channels) {
  for (const auto& c : channels) {
    const uint32_t id = c.at("id").get<uint32_t>();
    if (!client_channels_.count(id) && client_channels_.size() >= impl_.opt.max_client_channels) {
      refuse("advertise: at most " + std::to_string(impl_.opt.max_client_channels) +
             " channels per client (--max-client-channels)");
      return;
    }
    client_channels_[id] = {id,
                            c.at("topic").get<std::string>(),
                            c.at("encoding").get<std::string>(),
                            c.value("schemaName", std::string()),
                            "",
                            ""};
  }
}

/// getParameters answers with the values; setParameters sets each (a refusal is a status
/// message) and, when the request has an id, answers with the values now.
void Session::parameters(const std::string& op, const json& j) {
  if (!replyRoom(1)) return;  // its answer could not be queued: it is not worked out
  const json& list =
      op == "getParameters" ? j.value("parameterNames", json::array()) : j.at("parameters");
  if (!list.is_array()) return refuse(op + ": a list is expected");
  if (list.size() > impl_.opt.max_parameter_names)
    return refuse(op + ": at most " + std::to_string(impl_.opt.max_parameter_names) +
                  " parameters in one request (--max-parameter-names)");
  std::vector<std::string> names;
  if (op == "getParameters") {
    for (const auto& n : list) names.push_back(n.get<std::string>());
  } else {
    for (const auto& p : list) {
      const std::string name = p.at("name").get<std::string>();
      names.push_back(name);
      if (!p.contains("value") || !p["value"].is_number()) {
        refuse(name + ": a number is expected");
        continue;
      }
      const std::string why =
          impl_.handlers.set_parameter(id_, authorized_, name, p["value"].get<double>());
      if (!why.empty()) refuse(why);
    }
    if (!j.contains("id")) return;
  }
  json values = json::array();
  for (const auto& [name, v] : impl_.handlers.get_parameters(names))
    values.push_back({{"name", name}, {"value", v}, {"type", "float64"}});
  json out = {{"op", "parameterValues"}, {"parameters", values}};
  if (j.contains("id")) out["id"] = j["id"];
  sendText(out, Kind::kReply);
}

void Session::subscribe(const json& subs) {
  for (const auto& s : subs) {
    const uint32_t sub = s.at("id").get<uint32_t>(), ch = s.at("channelId").get<uint32_t>();
    if (channel_of_sub_.size() >= impl_.opt.max_subscriptions) {
      refuse("subscribe: at most " + std::to_string(impl_.opt.max_subscriptions) +
             " subscriptions per client (--max-subscriptions)");
      return;
    }
    bool known;
    {
      std::lock_guard<std::mutex> lk(impl_.mu);
      known = impl_.topics.count(ch) > 0;
      if (known && !channel_of_sub_.count(sub) && !sub_of_channel_.count(ch))
        ++impl_.subscribers[ch];
    }
    if (!known) {
      refuse("subscribe: no channel " + std::to_string(ch));
      continue;
    }
    if (channel_of_sub_.count(sub) || sub_of_channel_.count(ch)) {
      refuse("subscribe: subscription " + std::to_string(sub) + " or channel " +
             std::to_string(ch) + " is in use");
      continue;
    }
    channel_of_sub_[sub] = ch;
    sub_of_channel_[ch] = sub;
  }
}

void Session::unsubscribe(uint32_t sub) {
  const auto it = channel_of_sub_.find(sub);
  if (it == channel_of_sub_.end())
    return refuse("unsubscribe: no subscription " + std::to_string(sub));
  {
    std::lock_guard<std::mutex> lk(impl_.mu);
    --impl_.subscribers[it->second];
  }
  sub_of_channel_.erase(it->second);
  channel_of_sub_.erase(it);
}

/// A service call: service id, call id, encoding, request; answered with the same ids.
void Session::onServiceCall(const std::vector<uint8_t>& d) {
  if (d.size() < 13) return refuse("service call: too short");
  const uint32_t service = u32At(d.data() + 1), call = u32At(d.data() + 5),
                 elen = u32At(d.data() + 9);
  if (elen > d.size() - 13) return refuse("service call: its encoding runs past the message");
  const std::string encoding(d.begin() + 13, d.begin() + 13 + elen);
  const auto& services = impl_.handlers.services;
  if (!impl_.handlers.call || service == 0 || service > services.size())
    return refuse("service call: no service " + std::to_string(service));
  if (encoding != "cdr") return refuse("service call: the agent takes cdr, not " + encoding);
  if (!replyRoom(1)) return;  // its response could not be queued: the service is not called
  const std::vector<uint8_t> request(d.begin() + 13 + elen, d.end());
  auto response = std::make_shared<std::vector<uint8_t>>();
  const std::vector<uint8_t> payload =
      impl_.handlers.call(id_, authorized_, services[service - 1].name, request);
  response->push_back(kServiceCallResponse);
  for (uint32_t v : {service, call, static_cast<uint32_t>(encoding.size())}) putU32(*response, v);
  response->insert(response->end(), encoding.begin(), encoding.end());
  response->insert(response->end(), payload.begin(), payload.end());
  sendRaw(std::move(response), Kind::kReply);
}

void Session::onBinary(const std::vector<uint8_t>& d) {
  if (!d.empty() && d[0] == kServiceCallRequest) return onServiceCall(d);
  if (d.size() < 5 || d[0] != kClientMessageData) return refuse("unsupported binary message");
  const uint32_t ch = u32At(d.data() + 1);
  const auto it = client_channels_.find(ch);
  if (it == client_channels_.end())
    return refuse("message on a channel not advertised: " + std::to_string(ch));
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

// --- What goes to the client: one queue, bounded ---

bool Session::replyRoom(size_t bytes) {
  if (reply_bytes_ + bytes <= impl_.opt.reply_bytes) return true;
  ++impl_.refused;
  overBudget();
  return false;
}

void Session::overBudget() {
  if (told_over_ || closed_) return;
  told_over_ = true;
  ++impl_.over_budget;
  // One status says so, whatever the budget (it is small), ahead of the replies waiting: a
  // client that reads again learns why first.
  Out o;
  o.text =
      json{{"op", "status"},
           {"level", 2},
           {"message",
            "over budget: the replies to this client's requests are not being read; requests are "
            "refused until they are, and the client is disconnected if it stays over"}}
          .dump();
  o.bytes = o.text.size();
  o.kind = Kind::kEvent;
  bytes_ += o.bytes;
  queue_.insert(queue_.begin() + (writing_ ? 1 : 0), std::move(o));
  if (!writing_) writeNext();
  // Still holding more than half of a budget when the clock runs out: the client is not reading.
  over_timer_ = std::make_unique<asio::steady_timer>(
      impl_.ioc, std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                     std::chrono::duration<double>(impl_.opt.over_budget_s)));
  over_timer_->async_wait([self = shared_from_this()](beast::error_code ec) {
    if (ec || self->closed_) return;
    if (self->reply_bytes_ * 2 > self->impl_.opt.reply_bytes ||
        self->bytes_ * 2 > self->impl_.opt.queue_bytes) {
      ++self->impl_.disconnected_over_budget;
      return self->close();
    }
    self->told_over_ = false;
  });
}

void Session::enqueue(Out o) {
  if (closed_ || !open_) return;
  const size_t first = writing_ ? 1 : 0;  // the front is being written
  if (o.kind == Kind::kFrame) {
    // A frame still waiting is stale once a newer one of its channel comes.
    for (size_t i = first; i < queue_.size(); ++i)
      if (queue_[i].kind == Kind::kFrame && queue_[i].channel == o.channel) {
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
    if (o.kind == Kind::kReply && !replyRoom(o.bytes)) return;
    // Frames waiting make room for what must be delivered; a client that cannot take it even
    // then is past helping, and goes.
    for (size_t i = queue_.size(); bytes_ + o.bytes > impl_.opt.queue_bytes && i-- > first;)
      if (queue_[i].kind == Kind::kFrame) {
        bytes_ -= queue_[i].bytes;
        queue_.erase(queue_.begin() + static_cast<long>(i));
        ++impl_.dropped;
      }
    if (bytes_ + o.bytes > impl_.opt.queue_bytes) {
      ++impl_.disconnected_over_budget;
      return close();
    }
    // Commands, events, replies and the protocol's own messages go ahead of the frames.
    size_t i = first;
    while (i < queue_.size() && queue_[i].kind != Kind::kFrame) ++i;
    bytes_ += o.bytes;
    if (o.kind == Kind::kReply) reply_bytes_ += o.bytes;
    queue_.insert(queue_.begin() + static_cast<long>(i), std::move(o));
  }
  peak_bytes_ = std::max(peak_bytes_, bytes_);
  if (!writing_) writeNext();
}

void Session::writeNext() {
  if (queue_.empty() || closed_) {
    writing_ = false;
    return;
  }
  writing_ = true;
  const Out& o = queue_.front();
  auto done = [self = shared_from_this()](beast::error_code ec, size_t n) {
    self->writing_ = false;
    const Out& front = self->queue_.front();
    self->bytes_ -= front.bytes;
    if (front.kind == Kind::kReply) self->reply_bytes_ -= front.bytes;
    self->queue_.pop_front();
    if (ec) return self->close();
    ++self->impl_.sent_messages;
    self->impl_.sent_bytes += n;
    self->writeNext();
  };
  if (o.binary)
    writeMessage(true, {asio::buffer(o.head.data(), o.head_size), asio::buffer(*o.payload)}, done);
  else
    writeMessage(false, {asio::buffer(o.text), asio::const_buffer()}, done);
}

}  // namespace waymark::agent
