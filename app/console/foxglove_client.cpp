#include "console/foxglove_client.h"

#include <cctype>
#include <chrono>
#include <deque>
#include <type_traits>

#include <openssl/evp.h>
#include <openssl/x509.h>
#include <openssl/x509v3.h>
#include <boost/asio.hpp>
#include <boost/asio/ssl.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/ssl.hpp>
#include <boost/beast/websocket.hpp>
#include <boost/beast/websocket/ssl.hpp>
#include <nlohmann/json.hpp>

#include "common/stats.h"
#include "console/foxglove_protocol.h"

namespace waymark::console {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace websocket = beast::websocket;
namespace ssl = asio::ssl;
using tcp = asio::ip::tcp;
using json = nlohmann::json;

using namespace foxglove;

bool parseWsUrl(const std::string& url, std::string& host, std::string& port, std::string& target,
                bool* secure) {
  const bool tls = url.compare(0, 6, "wss://") == 0;
  if (!tls && url.compare(0, 5, "ws://") != 0) return false;
  if (secure) *secure = tls;
  const std::string rest = url.substr(tls ? 6 : 5);
  const size_t slash = rest.find('/');
  const std::string authority = rest.substr(0, slash);
  target = slash == std::string::npos ? "/" : rest.substr(slash);
  const size_t colon = authority.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == authority.size()) return false;
  host = authority.substr(0, colon);
  port = authority.substr(colon + 1);
  if (!host.empty() && host.front() == '[' && host.back() == ']')
    host = host.substr(1, host.size() - 2);
  return port.find_first_not_of("0123456789") == std::string::npos;
}

namespace {

/// "AB:cd:01…" or "abcd01…" → lower-case hex without separators; empty when it is not 32 bytes.
std::string normalFingerprint(const std::string& s) {
  std::string hex;
  for (char c : s) {
    if (c == ':') continue;
    if (!std::isxdigit(static_cast<unsigned char>(c))) return {};
    hex += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  return hex.size() == 64 ? hex : std::string();
}

std::string certificateFingerprint(X509* cert) {
  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned int n = 0;
  if (!cert || X509_digest(cert, EVP_sha256(), md, &n) != 1) return {};
  static const char* hex = "0123456789abcdef";
  std::string out;
  for (unsigned int i = 0; i < n; ++i) {
    out += hex[md[i] >> 4];
    out += hex[md[i] & 15];
  }
  return out;
}

}  // namespace

struct FoxgloveClient::Impl {
  using Plain = websocket::stream<beast::tcp_stream>;
  using Secure = websocket::stream<beast::ssl_stream<beast::tcp_stream>>;
  asio::io_context ioc;
  tcp::resolver resolver{ioc};
  ssl::context tls_ctx{ssl::context::tls_client};
  std::unique_ptr<Plain> plain;    // ws://
  std::unique_ptr<Secure> secure;  // wss://
  std::string pinned;              // a pinned certificate's fingerprint (wss://)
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

  /// `f(ws)` on whichever stream this connection has.
  template <class F>
  void withWs(F&& f) {
    if (secure)
      f(*secure);
    else
      f(*plain);
  }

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
    withWs([&](auto& ws) { beast::get_lowest_layer(ws).socket().close(ec); });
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
    auto done = [this](beast::error_code ec, size_t) {
      if (ec) return fail("send: " + ec.message());
      queue.pop_front();
      writeNext();
    };
    withWs([&](auto& ws) {
      ws.binary(o.binary);
      if (o.binary)
        ws.async_write(asio::buffer(o.data), done);
      else
        ws.async_write(asio::buffer(o.text), done);
    });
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
        withWs([&](auto& ws) {
          ws.async_ping(websocket::ping_data(payload.c_str()), [](beast::error_code) {});
        });
      }
      schedulePing();
    });
  }

  void read() {
    withWs([this](auto& ws) { readFrom(ws); });
  }

  template <class Ws>
  void readFrom(Ws& ws) {
    ws.async_read(rbuf, [this, &ws](beast::error_code ec, size_t n) {
      if (ec)
        return fail(ec == websocket::error::closed ? "the server closed the connection"
                                                   : "read: " + ec.message());
      heard();
      {
        std::lock_guard<std::mutex> lk(mu);
        ++st.messages;
        st.bytes += n;
      }
      const auto* p = static_cast<const uint8_t*>(rbuf.data().data());
      if (ws.got_text())
        onText(std::string(reinterpret_cast<const char*>(p), rbuf.size()));
      else
        onBinary(p, rbuf.size());
      rbuf.consume(rbuf.size());
      read();
    });
  }

  /// The TLS stream for wss://, trusting what `tls` says.
  Status trust(const TlsTrust& tls, const std::string& host) {
    beast::error_code ec;
    if (!tls.fingerprint.empty()) {
      pinned = normalFingerprint(tls.fingerprint);
      if (pinned.empty())
        return {StatusCode::kInvalidArgument,
                "a certificate fingerprint is a SHA-256: 64 hex digits, not " + tls.fingerprint};
    } else if (!tls.ca_file.empty()) {
      tls_ctx.load_verify_file(tls.ca_file, ec);
      if (ec)
        return {StatusCode::kInvalidArgument, "the CA file " + tls.ca_file + ": " + ec.message()};
    } else {
      tls_ctx.set_default_verify_paths(ec);
    }
    tls_ctx.set_verify_mode(ssl::verify_peer);
    secure = std::make_unique<Secure>(ioc, tls_ctx);
    SSL* s = secure->next_layer().native_handle();
    beast::error_code not_address;
    asio::ip::make_address(host, not_address);
    const bool is_address = !not_address;
    if (!is_address) SSL_set_tlsext_host_name(s, host.c_str());  // SNI
    if (!pinned.empty()) {
      // Only the server's own certificate decides, and it must be the pinned one.
      secure->next_layer().set_verify_callback([this](bool, ssl::verify_context& ctx) {
        X509_STORE_CTX* store = ctx.native_handle();
        if (X509_STORE_CTX_get_error_depth(store) > 0) return true;
        return certificateFingerprint(X509_STORE_CTX_get_current_cert(store)) == pinned;
      });
    } else if (is_address) {
      X509_VERIFY_PARAM_set1_ip_asc(SSL_get0_param(s), host.c_str());
    } else {
      SSL_set1_host(s, host.c_str());
    }
    return Status::ok();
  }

  /// Resolves, connects, shakes hands (TLS first on wss://), then reads.
  template <class Ws>
  void connect(Ws& ws, const std::string& host, const std::string& port,
               const std::string& target) {
    ws.read_message_max(64u << 20);
    ws.control_callback([this](websocket::frame_type kind, beast::string_view payload) {
      heard();
      if (kind != websocket::frame_type::pong) return;
      const double sent = std::strtod(std::string(payload).c_str(), nullptr) * 1e-9;
      std::lock_guard<std::mutex> lk(mu);
      st.rtt_ms = (steadySeconds() - sent) * 1000;
    });
    resolver.async_resolve(
        host, port,
        [this, &ws, host, port, target](beast::error_code ec, tcp::resolver::results_type r) {
          if (ec) return fail("resolve " + host + ": " + ec.message());
          beast::get_lowest_layer(ws).expires_after(std::chrono::seconds(5));
          beast::get_lowest_layer(ws).async_connect(r, [this, &ws, host, port, target](
                                                           beast::error_code ec2, tcp::endpoint) {
            if (ec2) return fail("connect " + host + ":" + port + ": " + ec2.message());
            if constexpr (std::is_same_v<Ws, Secure>) {
              ws.next_layer().async_handshake(
                  ssl::stream_base::client, [this, &ws, host, port, target](beast::error_code ec3) {
                    if (ec3)
                      return fail("TLS with " + host + ":" + port + ": " + ec3.message() +
                                  " (its certificate is not trusted)");
                    upgrade(ws, host, port, target);
                  });
            } else {
              upgrade(ws, host, port, target);
            }
          });
        });
  }

  template <class Ws>
  void upgrade(Ws& ws, const std::string& host, const std::string& port,
               const std::string& target) {
    ws.set_option(websocket::stream_base::decorator([](websocket::request_type& req) {
      req.set(beast::http::field::sec_websocket_protocol, kSubprotocol);
      req.set(beast::http::field::user_agent, "waymark");
    }));
    auto res = std::make_shared<websocket::response_type>();
    ws.async_handshake(*res, host + ":" + port, target, [this, &ws, res](beast::error_code ec) {
      if (ec) return fail("handshake: " + ec.message());
      if ((*res)[beast::http::field::sec_websocket_protocol] != kSubprotocol)
        return fail(std::string("the server does not speak ") + kSubprotocol);
      beast::get_lowest_layer(ws).expires_never();
      ws.set_option(websocket::stream_base::timeout::suggested(beast::role_type::client));
      *open = true;
      {
        std::lock_guard<std::mutex> lk(mu);
        st.open = true;
      }
      heard();
      read();
      schedulePing();
      if (!queue.empty()) writeNext();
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
                           c.at("encoding").get<std::string>(),
                           c.value("schemaName", std::string()), c.value("schema", std::string())};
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
          services[s.at("name").get<std::string>()] = {s.at("id").get<uint32_t>(),
                                                       s.at("name").get<std::string>(),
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
          if (p.contains("value") && p["value"].is_number())
            values.emplace_back(p.at("name"), p["value"].get<double>());
        const std::string id =
            j.contains("id") && j["id"].is_string() ? j["id"].get<std::string>() : "";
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

FoxgloveClient::FoxgloveClient() : impl_(std::make_shared<Impl>()) {
  impl_->open = &open_;
}

FoxgloveClient::~FoxgloveClient() {
  stop();
}

Status FoxgloveClient::start(const std::string& url, const std::string& token, Handlers handlers,
                             double silence_s, const TlsTrust& tls) {
  std::string host, port, target;
  bool secure = false;
  if (!parseWsUrl(url, host, port, target, &secure))
    return {StatusCode::kInvalidArgument, "not a ws://HOST:PORT or wss://HOST:PORT URL: " + url};
  if (!secure && (!tls.ca_file.empty() || !tls.fingerprint.empty()))
    return {StatusCode::kInvalidArgument,
            "a CA file or a pinned fingerprint is for a wss:// URL, not " + url};
  if (!token.empty())
    target += (target.find('?') == std::string::npos ? "?token=" : "&token=") + token;
  Impl& m = *impl_;
  if (secure) {
    if (Status st = m.trust(tls, host); !st) return st;
  } else {
    m.plain = std::make_unique<Impl::Plain>(m.ioc);
  }
  m.h = std::move(handlers);
  m.silence_s = silence_s;
  m.heard();
  m.withWs([&](auto& ws) { m.connect(ws, host, port, target); });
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
    m.withWs([&](auto& ws) {
      beast::get_lowest_layer(ws).socket().shutdown(tcp::socket::shutdown_both, ec);
      beast::get_lowest_layer(ws).socket().close(ec);
    });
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
                                     const std::function<void(uint32_t call)>& before_send,
                                     const std::string& encoding) {
  const uint32_t service = serviceId(name);
  if (!service) return 0;
  uint32_t call;
  {
    std::lock_guard<std::mutex> lk(impl_->mu);
    call = impl_->next_call++;
  }
  if (before_send) before_send(call);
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
  impl_->sendJson(
      {{"op", "setParameters"}, {"parameters", {{{"name", name}, {"value", value}}}}, {"id", id}});
}

}  // namespace waymark::console
