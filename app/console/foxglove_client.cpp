#include "console/foxglove_client.h"

#include <chrono>
#include <deque>

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>
#include <nlohmann/json.hpp>

#include "common/stats.h"
#include "console/foxglove_protocol.h"

namespace waymark::console {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;
using json = nlohmann::json;

using namespace foxglove;

bool parseWsUrl(const std::string& url, std::string& host, std::string& port, std::string& target) {
  const std::string scheme = "ws://";
  if (url.compare(0, scheme.size(), scheme) != 0) return false;
  const std::string rest = url.substr(scheme.size());
  const size_t slash = rest.find('/');
  const std::string authority = rest.substr(0, slash);
  target = slash == std::string::npos ? "/" : rest.substr(slash);
  const size_t colon = authority.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == authority.size()) return false;
  host = authority.substr(0, colon);
  port = authority.substr(colon + 1);
  if (!host.empty() && host.front() == '[' && host.back() == ']') host = host.substr(1, host.size() - 2);
  return port.find_first_not_of("0123456789") == std::string::npos;
}

struct FoxgloveClient::Impl {
  asio::io_context ioc;
  tcp::resolver resolver{ioc};
  websocket::stream<beast::tcp_stream> ws{ioc};
  asio::steady_timer ping{ioc};
  beast::flat_buffer rbuf;
  struct Out {
    bool binary;
    std::string text;
    std::vector<uint8_t> data;
  };
  std::deque<Out> queue;  // the io thread's
  bool writing = false, ended = false;
  Handlers h;
  double silence_s = 1, last_ping = 0;
  std::atomic<bool>* open = nullptr;

  mutable std::mutex mu;  // the fields below
  FoxgloveClientStats st;
  std::map<uint32_t, RemoteChannel> channels;
  std::map<std::string, RemoteService> services;
  uint32_t next_sub = 1, next_channel = 1, next_call = 1;

  void fail(const std::string& why) {
    if (ended) return;
    ended = true;
    *open = false;
    {
      std::lock_guard<std::mutex> lk(mu);
      st.open = false;
      st.error = why;
    }
    ping.cancel();
    beast::error_code ec;
    beast::get_lowest_layer(ws).socket().close(ec);
    if (h.closed) h.closed(why);
  }

  void heard() {
    std::lock_guard<std::mutex> lk(mu);
    st.last_heard_s = steadySeconds();
  }

  void send(Out o) {
    asio::post(ioc, [this, o = std::move(o)]() mutable {
      if (ended) return;
      queue.push_back(std::move(o));
      if (!writing) writeNext();
    });
  }

  void writeNext() {
    if (queue.empty() || ended || !*open) {
      writing = false;
      return;
    }
    writing = true;
    Out& o = queue.front();
    ws.binary(o.binary);
    auto done = [this](beast::error_code ec, size_t) {
      if (ec) return fail("send: " + ec.message());
      queue.pop_front();
      writeNext();
    };
    if (o.binary) ws.async_write(asio::buffer(o.data), done);
    else ws.async_write(asio::buffer(o.text), done);
  }

  void sendJson(const json& j) { send({false, j.dump(), {}}); }

  void schedulePing() {
    ping.expires_after(std::chrono::milliseconds(250));
    ping.async_wait([this](beast::error_code ec) {
      if (ec || ended) return;
      double silent;
      {
        std::lock_guard<std::mutex> lk(mu);
        silent = steadySeconds() - st.last_heard_s;
      }
      if (silent > silence_s) {
        char why[96];
        std::snprintf(why, sizeof why, "the server has been silent for %.1f s", silent);
        return fail(why);
      }
      // A ping a second: its payload is the time it was sent.
      if (steadySeconds() - last_ping >= 1.0) {
        last_ping = steadySeconds();
        const std::string payload = std::to_string(static_cast<long long>(last_ping * 1e9));
        ws.async_ping(websocket::ping_data(payload.c_str()), [](beast::error_code) {});
      }
      schedulePing();
    });
  }

  void read() {
    ws.async_read(rbuf, [this](beast::error_code ec, size_t n) {
      if (ec) return fail(ec == websocket::error::closed ? "the server closed the connection" : "read: " + ec.message());
      heard();
      {
        std::lock_guard<std::mutex> lk(mu);
        ++st.messages;
        st.bytes += n;
      }
      const auto* p = static_cast<const uint8_t*>(rbuf.data().data());
      if (ws.got_text()) onText(std::string(reinterpret_cast<const char*>(p), rbuf.size()));
      else onBinary(p, rbuf.size());
      rbuf.consume(rbuf.size());
      read();
    });
  }

  void onText(const std::string& text) {
    const json j = json::parse(text, nullptr, false);
    if (j.is_discarded() || !j.is_object() || !j.contains("op") || !j["op"].is_string()) return;
    const std::string op = j["op"];
    try {
      if (op == "serverInfo") {
        {
          std::lock_guard<std::mutex> lk(mu);
          st.server_name = j.value("name", std::string());
          st.capabilities.clear();
          const json caps = j.value("capabilities", json::array());
          for (const auto& c : caps) st.capabilities.push_back(c.get<std::string>());
          const json metadata = j.value("metadata", json::object());
          for (const auto& [k, v] : metadata.items())
            if (v.is_string()) st.metadata[k] = v.get<std::string>();
        }
        if (h.opened) h.opened();
      } else if (op == "advertise") {
        for (const auto& c : j.at("channels")) {
          RemoteChannel ch{c.at("id").get<uint32_t>(), c.at("topic").get<std::string>(),
                           c.at("encoding").get<std::string>(), c.value("schemaName", std::string()),
                           c.value("schema", std::string())};
          {
            std::lock_guard<std::mutex> lk(mu);
            channels[ch.id] = ch;
          }
          if (h.advertised) h.advertised(ch);
        }
      } else if (op == "unadvertise") {
        for (const auto& id : j.at("channelIds")) {
          {
            std::lock_guard<std::mutex> lk(mu);
            channels.erase(id.get<uint32_t>());
          }
          if (h.unadvertised) h.unadvertised(id.get<uint32_t>());
        }
      } else if (op == "advertiseServices") {
        std::lock_guard<std::mutex> lk(mu);
        for (const auto& s : j.at("services"))
          services[s.at("name").get<std::string>()] = {s.at("id").get<uint32_t>(), s.at("name").get<std::string>(),
                                                       s.value("type", std::string())};
      } else if (op == "unadvertiseServices") {
        std::lock_guard<std::mutex> lk(mu);
        for (const auto& id : j.at("serviceIds"))
          for (auto it = services.begin(); it != services.end();)
            it = it->second.id == id.get<uint32_t>() ? services.erase(it) : std::next(it);
      } else if (op == "status") {
        if (h.status) h.status(j.value("level", 0), j.value("message", std::string()));
      } else if (op == "parameterValues") {
        std::vector<std::pair<std::string, double>> values;
        for (const auto& p : j.at("parameters"))
          if (p.contains("value") && p["value"].is_number()) values.emplace_back(p.at("name"), p["value"].get<double>());
        const std::string id = j.contains("id") && j["id"].is_string() ? j["id"].get<std::string>() : "";
        if (h.parameters) h.parameters(values, id);
      }
    } catch (const json::exception&) {
      // A malformed message from the server is skipped; the connection goes on.
    }
  }

  void onBinary(const uint8_t* p, size_t n) {
    if (n < 1) return;
    if (p[0] == kMessageData && n >= 13) {
      uint64_t stamp = 0;
      for (int i = 0; i < 8; ++i) stamp |= static_cast<uint64_t>(p[5 + i]) << (8 * i);
      if (h.message) h.message(u32At(p + 1), stamp, p + 13, n - 13);
    } else if (p[0] == kServiceCallResponse && n >= 13) {
      const uint32_t call = u32At(p + 5), elen = u32At(p + 9);
      if (elen > n - 13) return;
      if (h.service_response) h.service_response(call, std::vector<uint8_t>(p + 13 + elen, p + n));
    } else if (p[0] == kTime) {
      // The server's clock (the time capability): not needed by a live console.
    }
  }
};

FoxgloveClient::FoxgloveClient() : impl_(std::make_shared<Impl>()) { impl_->open = &open_; }

FoxgloveClient::~FoxgloveClient() { stop(); }

Status FoxgloveClient::start(const std::string& url, const std::string& token, Handlers handlers, double silence_s) {
  std::string host, port, target;
  if (!parseWsUrl(url, host, port, target))
    return {StatusCode::kInvalidArgument, "not a ws://HOST:PORT URL: " + url};
  if (!token.empty()) target += (target.find('?') == std::string::npos ? "?token=" : "&token=") + token;
  Impl& m = *impl_;
  m.h = std::move(handlers);
  m.silence_s = silence_s;
  m.heard();
  m.ws.read_message_max(64u << 20);
  m.ws.control_callback([&m](websocket::frame_type kind, beast::string_view payload) {
    m.heard();
    if (kind != websocket::frame_type::pong) return;
    const double sent = std::strtod(std::string(payload).c_str(), nullptr) * 1e-9;
    std::lock_guard<std::mutex> lk(m.mu);
    m.st.rtt_ms = (steadySeconds() - sent) * 1000;
  });
  m.resolver.async_resolve(host, port, [&m, host, port, target](beast::error_code ec, tcp::resolver::results_type r) {
    if (ec) return m.fail("resolve " + host + ": " + ec.message());
    beast::get_lowest_layer(m.ws).expires_after(std::chrono::seconds(5));
    beast::get_lowest_layer(m.ws).async_connect(r, [&m, host, port, target](beast::error_code ec2, tcp::endpoint) {
      if (ec2) return m.fail("connect " + host + ":" + port + ": " + ec2.message());
      m.ws.set_option(websocket::stream_base::decorator([](websocket::request_type& req) {
        req.set(beast::http::field::sec_websocket_protocol, kSubprotocol);
        req.set(beast::http::field::user_agent, "waymark");
      }));
      auto res = std::make_shared<websocket::response_type>();
      m.ws.async_handshake(*res, host + ":" + port, target, [&m, res](beast::error_code ec3) {
        if (ec3) return m.fail("handshake: " + ec3.message());
        if ((*res)[beast::http::field::sec_websocket_protocol] != kSubprotocol)
          return m.fail(std::string("the server does not speak ") + kSubprotocol);
        beast::get_lowest_layer(m.ws).expires_never();
        m.ws.set_option(websocket::stream_base::timeout::suggested(beast::role_type::client));
        *m.open = true;
        {
          std::lock_guard<std::mutex> lk(m.mu);
          m.st.open = true;
        }
        m.heard();
        m.read();
        m.schedulePing();
        if (!m.queue.empty()) m.writeNext();
      });
    });
  });
  thread_ = std::thread([this] { impl_->ioc.run(); });
  return Status::ok();
}

void FoxgloveClient::stop() {
  if (!thread_.joinable()) return;
  Impl& m = *impl_;
  asio::post(m.ioc, [&m] {
    if (m.ended) return;
    m.ended = true;
    *m.open = false;
    m.ping.cancel();
    m.resolver.cancel();
    beast::error_code ec;
    beast::get_lowest_layer(m.ws).socket().shutdown(tcp::socket::shutdown_both, ec);
    beast::get_lowest_layer(m.ws).socket().close(ec);
  });
  thread_.join();
}

FoxgloveClientStats FoxgloveClient::stats() const {
  std::lock_guard<std::mutex> lk(impl_->mu);
  return impl_->st;
}

uint64_t FoxgloveClient::messages() const {
  std::lock_guard<std::mutex> lk(impl_->mu);
  return impl_->st.messages;
}

std::vector<RemoteChannel> FoxgloveClient::channels() const {
  std::lock_guard<std::mutex> lk(impl_->mu);
  std::vector<RemoteChannel> out;
  for (const auto& [id, c] : impl_->channels) out.push_back(c);
  return out;
}

uint32_t FoxgloveClient::serviceId(const std::string& name) const {
  std::lock_guard<std::mutex> lk(impl_->mu);
  const auto it = impl_->services.find(name);
  return it == impl_->services.end() ? 0 : it->second.id;
}

uint32_t FoxgloveClient::subscribe(uint32_t channel) {
  uint32_t id;
  {
    std::lock_guard<std::mutex> lk(impl_->mu);
    id = impl_->next_sub++;
  }
  impl_->sendJson({{"op", "subscribe"}, {"subscriptions", {{{"id", id}, {"channelId", channel}}}}});
  return id;
}

void FoxgloveClient::unsubscribe(uint32_t subscription) {
  impl_->sendJson({{"op", "unsubscribe"}, {"subscriptionIds", {subscription}}});
}

uint32_t FoxgloveClient::advertise(const std::string& topic, const std::string& encoding,
                                   const std::string& schema_name, const std::string& schema) {
  uint32_t id;
  {
    std::lock_guard<std::mutex> lk(impl_->mu);
    id = impl_->next_channel++;
  }
  json c = {{"id", id}, {"topic", topic}, {"encoding", encoding}, {"schemaName", schema_name}};
  if (!schema.empty()) {
    c["schema"] = schema;
    c["schemaEncoding"] = "ros2msg";
  }
  impl_->sendJson({{"op", "advertise"}, {"channels", {c}}});
  return id;
}

void FoxgloveClient::publish(uint32_t client_channel, const std::vector<uint8_t>& payload) {
  Impl::Out o{true, {}, {}};
  o.data.reserve(5 + payload.size());
  o.data.push_back(kClientMessageData);
  putU32(o.data, client_channel);
  o.data.insert(o.data.end(), payload.begin(), payload.end());
  impl_->send(std::move(o));
}

uint32_t FoxgloveClient::callService(const std::string& name, const std::vector<uint8_t>& request,
                                     const std::string& encoding) {
  const uint32_t service = serviceId(name);
  if (!service) return 0;
  uint32_t call;
  {
    std::lock_guard<std::mutex> lk(impl_->mu);
    call = impl_->next_call++;
  }
  Impl::Out o{true, {}, {}};
  o.data.push_back(kServiceCallRequest);
  putU32(o.data, service);
  putU32(o.data, call);
  putU32(o.data, static_cast<uint32_t>(encoding.size()));
  o.data.insert(o.data.end(), encoding.begin(), encoding.end());
  o.data.insert(o.data.end(), request.begin(), request.end());
  impl_->send(std::move(o));
  return call;
}

void FoxgloveClient::getParameters(const std::vector<std::string>& names, const std::string& id) {
  impl_->sendJson({{"op", "getParameters"}, {"parameterNames", names}, {"id", id}});
}

void FoxgloveClient::setParameter(const std::string& name, double value, const std::string& id) {
  impl_->sendJson({{"op", "setParameters"}, {"parameters", {{{"name", name}, {"value", value}}}}, {"id", id}});
}

}  // namespace waymark::console
