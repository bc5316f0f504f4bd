// Inside FoxgloveServer (foxglove_server.h): the server's shared state and one client's session.
// Not for use outside app/agent.
//
// A session holds the protocol (foxglove.websocket.v1) for one client; the stream under it (plain
// TCP, or TLS for wss://) is its subclass's, in foxglove_server.cpp. Everything a session does runs
// on the server's one thread.
//
// What a client can make the agent hold is bounded, per client (FoxgloveServer::Options):
// - replies (statuses, parameter values, service responses) count against reply_bytes; past it a
//   request is refused (one status says so) and its reply never built;
// - everything queued (frames, events, replies) counts against queue_bytes; a frame past it is
//   dropped, an event past it disconnects the client (it can no longer be told everything);
// - a client that stays past a budget for over_budget_s is disconnected;
// - its advertised channels, subscriptions and the parameter names of one request are capped.
// What a session held is freed when the client goes, and the heap trimmed, so that a flood's
// memory goes back to the system.
#pragma once

#include <array>
#include <deque>
#include <functional>
#include <future>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include <boost/asio.hpp>
#include <boost/asio/ssl.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <nlohmann/json.hpp>

#include "agent/foxglove_server.h"

namespace waymark::agent {

/// A channel's entry in an advertise message.
nlohmann::json foxgloveAdvertisement(const ServerChannel& c);
/// Compares two secrets in a time that tells nothing of either.
bool sameSecret(const std::string& a, const std::string& b);

struct FoxgloveServer::Impl {
  boost::asio::io_context ioc;
  std::future<void> ran_out;  // ready when ioc.run() has returned
  std::unique_ptr<boost::asio::ip::tcp::acceptor> acceptor;
  std::unique_ptr<boost::asio::ssl::context> tls;  // wss:// when set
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
  std::atomic<uint64_t> over_budget{0}, disconnected_over_budget{0};

  void accept();
  std::vector<std::shared_ptr<Session>> all() const {
    std::lock_guard<std::mutex> lk(mu);
    return {sessions.begin(), sessions.end()};
  }
};

class FoxgloveServer::Session : public std::enable_shared_from_this<Session> {
 public:
  /// What a queued message is, for its budget.
  enum class Kind {
    kFrame,  // a droppable channel message: a newer one of its channel replaces it
    kEvent,  // a channel message or protocol message the client must get (never dropped)
    kReply,  // the answer to a client's request (a status, parameter values, a service response)
  };

  explicit Session(Impl& impl);
  virtual ~Session() = default;
  /// Starts serving the client: the TLS handshake (wss://), then the upgrade request.
  virtual void start() = 0;

  uint64_t id() const { return id_; }
  bool authorized() const { return authorized_; }

  /// A message on a channel, if this client subscribes to it.
  void send(uint32_t channel, uint64_t stamp_ns,
            const std::shared_ptr<const std::vector<uint8_t>>& payload, bool droppable);
  /// A binary message whole (no channel): the server's time.
  void sendRaw(std::shared_ptr<const std::vector<uint8_t>> bytes, Kind kind);
  void sendText(const nlohmann::json& j, Kind kind);
  void status(int level, const std::string& message) {
    sendText({{"op", "status"}, {"level", level}, {"message", message}}, Kind::kReply);
  }
  void close();

 protected:
  using Done = std::function<void(boost::beast::error_code, size_t)>;
  // The stream, one subclass per kind (foxglove_server.cpp).
  virtual void readRequest(Done done) = 0;  // the HTTP upgrade request, into req_
  virtual void writeResponse(
      std::shared_ptr<boost::beast::http::response<boost::beast::http::string_body>> res,
      Done done) = 0;
  virtual void acceptUpgrade(std::function<void(boost::beast::error_code)> done) = 0;
  virtual void readMessage(Done done) = 0;  // one WebSocket message, into rbuf_
  virtual bool gotText() const = 0;
  virtual void writeMessage(bool binary, const std::array<boost::asio::const_buffer, 2>& buffers,
                            Done done) = 0;
  virtual void closeStream() = 0;
  virtual void setTimeout(std::chrono::steady_clock::duration d) = 0;  // zero: none

  /// The upgrade request has been read (or failed).
  void onRequest(boost::beast::error_code ec);

  Impl& impl_;
  boost::beast::flat_buffer rbuf_;
  boost::beast::http::request<boost::beast::http::string_body> req_;

 private:
  struct Out {
    bool binary = false;
    std::string text;
    std::array<uint8_t, 13> head{};
    size_t head_size = 13;  // 0: the payload is the whole message
    std::shared_ptr<const std::vector<uint8_t>> payload;
    uint32_t channel = 0;
    Kind kind = Kind::kEvent;
    size_t bytes = 0;
  };

  void reject(boost::beast::http::status status, const std::string& why);
  void onOpen();
  void read();
  void refuse(const std::string& why);
  void onText(const std::string& text);
  void parameters(const std::string& op, const nlohmann::json& j);
  void advertise(const nlohmann::json& channels);
  void subscribe(const nlohmann::json& subs);
  void unsubscribe(uint32_t sub);
  void onServiceCall(const std::vector<uint8_t>& d);
  void onBinary(const std::vector<uint8_t>& d);
  /// True when a reply fits the reply budget; otherwise the request is refused (one status per
  /// time over budget) and the over-budget clock runs.
  bool replyRoom(size_t bytes);
  void overBudget();
  void enqueue(Out o);
  void writeNext();

  uint64_t id_ = 0;
  bool authorized_ = false, open_ = false, closed_ = false, writing_ = false;
  bool told_over_ = false;  // the client was told it is over budget (once per time over)
  std::unique_ptr<boost::asio::steady_timer> over_timer_;
  std::map<uint32_t, uint32_t> channel_of_sub_, sub_of_channel_;
  std::map<uint32_t, ServerChannel> client_channels_;
  std::deque<Out> queue_;
  size_t bytes_ = 0, reply_bytes_ = 0, peak_bytes_ = 0;
};

}  // namespace waymark::agent
