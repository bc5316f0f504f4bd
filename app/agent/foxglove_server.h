// A Foxglove WebSocket protocol server (foxglove.websocket.v1, the protocol Foxglove, Lichtblick
// and foxglove_bridge speak), on Boost.Beast, with no knowledge of Waymark: channels with their
// schemas, clients that subscribe to them, and clients that publish on channels of their own.
//
// It runs on one thread of its own. publish() may be called from any thread and never waits for a
// client: each client has a send queue bounded in bytes, where a droppable message (a frame, a
// scan) replaces the one of its channel still waiting, and is dropped when the queue is full; a
// message that is not droppable (a command, an event) goes ahead of the droppable ones and is
// never dropped. Everything else a client can make the server hold is bounded too (Options, and
// foxglove_session.h): its replies, its channels, its subscriptions, the names in a request; a
// client that stays over its budget is disconnected, and what it held is returned. A client that
// breaks the protocol (malformed JSON, unknown ops, oversized messages, unknown channels) is told
// so with a status message, and counted; a client whose frames cannot be parsed as WebSocket is
// disconnected. The server and the other clients go on.
//
// With a certificate and key (Options::tls_cert, tls_key) it serves wss:// (TLS) instead of ws://.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "common/status.h"

namespace waymark::agent {

struct ServerChannel {
  uint32_t id = 0;
  std::string topic, encoding, schema_name, schema, schema_encoding;
};

/// What a client published on one of its advertised channels.
struct ClientMessage {
  uint64_t client = 0;
  bool authorized = false;  // the client connected with the server's token
  std::string topic, encoding, schema_name;
  std::vector<uint8_t> data;
};

/// A service the server offers (the services capability), e.g. std_srvs/srv/Trigger in cdr.
struct ServiceSpec {
  std::string name, type, request_schema, response_schema;
};

struct ServerStats {
  size_t clients = 0;
  uint64_t sent_messages = 0, sent_bytes = 0;
  uint64_t dropped = 0;  // droppable messages dropped or replaced in a full queue
  uint64_t refused =
      0;  // protocol errors, unknown channels, oversized messages, requests over budget
  uint64_t client_messages = 0;
  uint64_t over_budget = 0;               // times a client went over its reply budget
  uint64_t disconnected_over_budget = 0;  // clients disconnected for staying over a budget
};

class FoxgloveServer {
 public:
  struct Options {
    std::string host = "127.0.0.1";  // localhost unless told otherwise
    uint16_t port = 8765;            // 0: any free port
    std::string name = "waymark-agent";
    /// The token a client passes as ?token=… in its URL to be authorized (empty: everyone is).
    std::string token;
    /// Per client: everything queued to it (frames, events, replies). A frame past it is
    /// dropped; an event past it disconnects the client. Raise it for many large cameras.
    size_t queue_bytes = 16u << 20;
    /// Per client: the replies to its requests (statuses, parameter values, service responses)
    /// waiting to be read. Past it, requests are refused with one status until the client reads.
    size_t reply_bytes = 1u << 20;
    /// A client still holding over half of a budget this long after going over it is
    /// disconnected, s (typical 5).
    double over_budget_s = 5;
    size_t max_client_message = 1u << 20;  // bytes of one message from a client
    size_t max_client_channels = 64;       // channels one client may advertise
    size_t max_subscriptions = 256;        // subscriptions one client may hold
    size_t max_parameter_names = 1024;     // parameters named in one get/set request
    /// PEM files of the server's certificate (chain) and private key: wss:// when both are set.
    std::string tls_cert, tls_key;
  };
  struct Handlers {
    std::function<void(const ClientMessage&)> message;
    /// A client went away (its id, and whether it was authorized).
    std::function<void(uint64_t client, bool authorized)> disconnected;
    /// The parameters capability (both set, or neither): the values of `names` (every one when
    /// empty), and one parameter set by a client ("" when set, else why it was refused).
    std::function<std::vector<std::pair<std::string, double>>(
        const std::vector<std::string>& names)>
        get_parameters;
    std::function<std::string(uint64_t client, bool authorized, const std::string& name,
                              double value)>
        set_parameter;
    /// The services capability: what is offered, and a call's response payload (cdr).
    std::vector<ServiceSpec> services;
    std::function<std::vector<uint8_t>(uint64_t client, bool authorized, const std::string& service,
                                       const std::vector<uint8_t>& request)>
        call;
  };

  FoxgloveServer();
  ~FoxgloveServer();
  FoxgloveServer(const FoxgloveServer&) = delete;
  FoxgloveServer& operator=(const FoxgloveServer&) = delete;

  /// Binds and starts serving; the port bound is port() afterwards. Fails on an address it
  /// cannot bind, or a certificate or key it cannot load.
  Status start(const Options& options, Handlers handlers);
  void stop();
  uint16_t port() const { return port_; }
  bool tls() const;

  /// The channel of `topic` (advertised to every client the first time); cdr with ros2msg
  /// schemas is what Waymark publishes.
  uint32_t channel(const std::string& topic, const std::string& encoding,
                   const std::string& schema_name, const std::string& schema,
                   const std::string& schema_encoding);
  /// The channel of `topic`, 0 when it has none yet.
  uint32_t find(const std::string& topic) const;
  /// True when some client subscribes to the channel.
  bool subscribed(uint32_t channel) const;
  bool hasClients() const { return clients_ > 0; }
  void publish(uint32_t channel, uint64_t stamp_ns,
               std::shared_ptr<const std::vector<uint8_t>> payload, bool droppable);
  /// The time capability: the server's clock now (the clock its messages are stamped with), to
  /// every client.
  void broadcastTime(uint64_t stamp_ns);
  /// A status message (0 info, 1 warning, 2 error) to one client, or to all (client 0).
  void status(uint64_t client, int level, const std::string& message);
  ServerStats stats() const;

  class Session;  // one client (foxglove_server.cpp)
  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
  std::thread thread_;
  std::atomic<uint16_t> port_{0};
  std::atomic<size_t> clients_{0};
};

}  // namespace waymark::agent
