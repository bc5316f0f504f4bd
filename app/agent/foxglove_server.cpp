#include "agent/foxglove_server.h"

#include <chrono>
#include <future>
#include <type_traits>

#include <boost/beast/ssl.hpp>
#include <boost/beast/websocket.hpp>
#include <boost/beast/websocket/ssl.hpp>

#include "agent/foxglove_session.h"

#include "console/foxglove_protocol.h"

namespace waymark::agent {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace ssl = asio::ssl;
using tcp = asio::ip::tcp;
using json = nlohmann::json;

using namespace foxglove;

namespace {

/// A session on one kind of stream: beast::tcp_stream (ws://) or an ssl_stream over it (wss://).
template <class Stream>
class StreamSession final : public FoxgloveServer::Session {
 public:
  template <class... Args>
  StreamSession(FoxgloveServer::Impl& impl, tcp::socket socket, Args&... tls)
      : Session(impl), ws_(std::move(socket), tls...) {}

  void start() override {
    setTimeout(std::chrono::seconds(10));  // the TLS handshake and the upgrade request
    if constexpr (std::is_same_v<Stream, beast::tcp_stream>) {
      readRequest([self = shared()](beast::error_code ec, size_t) { self->onRequestDone(ec); });
    } else {
      ws_.next_layer().async_handshake(
          ssl::stream_base::server, [self = shared()](beast::error_code ec) {
            if (ec) return self->onRequestDone(ec);  // not TLS, or a certificate the client refused
            self->readRequest([self](beast::error_code e, size_t) { self->onRequestDone(e); });
          });
    }
  }

 private:
  std::shared_ptr<StreamSession> shared() {
    return std::static_pointer_cast<StreamSession>(shared_from_this());
  }
  void onRequestDone(beast::error_code ec) { onRequest(ec); }

  void readRequest(Done done) override {
    http::async_read(ws_.next_layer(), rbuf_, req_, std::move(done));
  }
  void writeResponse(std::shared_ptr<http::response<http::string_body>> res, Done done) override {
    http::async_write(ws_.next_layer(), *res, std::move(done));
  }
  void acceptUpgrade(std::function<void(beast::error_code)> done) override {
    ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
    const std::string name = impl_.opt.name;
    ws_.set_option(websocket::stream_base::decorator([name](websocket::response_type& res) {
      res.set(http::field::sec_websocket_protocol, kSubprotocol);
      res.set(http::field::server, name);
    }));
    ws_.read_message_max(impl_.opt.max_client_message);
    ws_.async_accept(req_, std::move(done));
  }
  void readMessage(Done done) override { ws_.async_read(rbuf_, std::move(done)); }
  bool gotText() const override { return ws_.got_text(); }
  void writeMessage(bool binary, const std::array<asio::const_buffer, 2>& buffers,
                    Done done) override {
    ws_.binary(binary);
    ws_.async_write(buffers, std::move(done));
  }
  void closeStream() override {
    beast::error_code ec;
    beast::get_lowest_layer(ws_).socket().close(ec);
  }
  void setTimeout(std::chrono::steady_clock::duration d) override {
    if (d.count() > 0)
      beast::get_lowest_layer(ws_).expires_after(d);
    else
      beast::get_lowest_layer(ws_).expires_never();
  }

  websocket::stream<Stream> ws_;
};

/// The server's TLS context from PEM files; null with a reason when they cannot be loaded.
std::unique_ptr<ssl::context> tlsContext(const std::string& cert, const std::string& key,
                                         std::string& why) {
  auto ctx = std::make_unique<ssl::context>(ssl::context::tls_server);
  ctx->set_options(ssl::context::default_workarounds | ssl::context::no_sslv2 |
                   ssl::context::no_sslv3 | ssl::context::no_tlsv1 | ssl::context::no_tlsv1_1 |
                   ssl::context::single_dh_use);
  beast::error_code ec;
  ctx->use_certificate_chain_file(cert, ec);
  if (ec) {
    why = "--tls-cert " + cert + ": " + ec.message();
    return nullptr;
  }
  ctx->use_private_key_file(key, ssl::context::pem, ec);
  if (ec) {
    why = "--tls-key " + key + ": " + ec.message();
    return nullptr;
  }
  if (SSL_CTX_check_private_key(ctx->native_handle()) != 1) {
    why = "--tls-key " + key + " does not belong to the certificate " + cert;
    return nullptr;
  }
  return ctx;
}

}  // namespace

void FoxgloveServer::Impl::accept() {
  acceptor->async_accept(asio::make_strand(ioc), [this](beast::error_code ec, tcp::socket socket) {
    if (ec) {
      if (ec == asio::error::operation_aborted) return;
    } else {
      if (tls)
        std::make_shared<StreamSession<beast::ssl_stream<beast::tcp_stream>>>(
            *this, std::move(socket), *tls)
            ->start();
      else
        std::make_shared<StreamSession<beast::tcp_stream>>(*this, std::move(socket))->start();
    }
    accept();
  });
}

FoxgloveServer::FoxgloveServer() : impl_(std::make_unique<Impl>()) {}
FoxgloveServer::~FoxgloveServer() {
  stop();
}

Status FoxgloveServer::start(const Options& options, Handlers handlers) {
  impl_->opt = options;
  impl_->handlers = std::move(handlers);
  impl_->clients = &clients_;
  impl_->session_id =
      static_cast<uint64_t>(std::chrono::system_clock::now().time_since_epoch().count());
  if (options.tls_cert.empty() != options.tls_key.empty())
    return {StatusCode::kInvalidArgument, "wss:// needs both --tls-cert and --tls-key"};
  if (!options.tls_cert.empty()) {
    std::string why;
    impl_->tls = tlsContext(options.tls_cert, options.tls_key, why);
    if (!impl_->tls) return {StatusCode::kInvalidArgument, why};
  }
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
    return {StatusCode::kIoError, "cannot listen on " + options.host + ":" +
                                      std::to_string(options.port) + ": " + ec.message()};
  port_ = acceptor->local_endpoint().port();
  impl_->acceptor = std::move(acceptor);
  impl_->accept();
  std::promise<void> ran_out;
  impl_->ran_out = ran_out.get_future();
  thread_ = std::thread([this, done = std::move(ran_out)]() mutable {
    impl_->ioc.run();
    done.set_value();
  });
  return Status::ok();
}

void FoxgloveServer::stop() {
  if (!thread_.joinable()) return;
  asio::post(impl_->ioc, [this] {
    beast::error_code ec;
    impl_->acceptor->close(ec);
    for (const auto& s : impl_->all()) s->close();
  });
  // The loop ends by itself once the closes have run and nothing is left to do; a client that
  // does not answer its close is given a second.
  impl_->ran_out.wait_for(std::chrono::seconds(1));
  impl_->ioc.stop();
  thread_.join();
}

uint32_t FoxgloveServer::channel(const std::string& topic, const std::string& encoding,
                                 const std::string& schema_name, const std::string& schema,
                                 const std::string& schema_encoding) {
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
  const json adv = {{"op", "advertise"}, {"channels", {foxgloveAdvertisement(c)}}};
  for (const auto& s : to)
    asio::post(impl_->ioc, [s, adv] { s->sendText(adv, Session::Kind::kEvent); });
  return c.id;
}

bool FoxgloveServer::tls() const {
  return impl_->tls != nullptr;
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

void FoxgloveServer::publish(uint32_t channel, uint64_t stamp_ns,
                             std::shared_ptr<const std::vector<uint8_t>> payload, bool droppable) {
  for (const auto& s : impl_->all())
    asio::post(impl_->ioc, [s, channel, stamp_ns, payload, droppable] {
      s->send(channel, stamp_ns, payload, droppable);
    });
}

void FoxgloveServer::broadcastTime(uint64_t stamp_ns) {
  auto bytes = std::make_shared<std::vector<uint8_t>>(9, kTime);
  for (int i = 0; i < 8; ++i) (*bytes)[1 + i] = static_cast<uint8_t>(stamp_ns >> (8 * i));
  for (const auto& s : impl_->all())
    asio::post(impl_->ioc, [s, bytes] { s->sendRaw(bytes, Session::Kind::kFrame); });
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
  s.over_budget = impl_->over_budget;
  s.disconnected_over_budget = impl_->disconnected_over_budget;
  return s;
}

}  // namespace waymark::agent
