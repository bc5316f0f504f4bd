// A Foxglove WebSocket protocol client (foxglove.websocket.v1): what a console needs of a server
// that speaks it, Waymark's agent or any other (foxglove_bridge on a ROS 2 robot). Written from
// the protocol's spec, on Boost.Beast, with no knowledge of Waymark.
//
// It runs on one thread of its own. Every call may come from any thread and never waits for the
// network: what is sent is queued on that thread, in order. The handlers are called on that
// thread. The round-trip time is measured with WebSocket pings (every server answers them), once
// a second; a server silent for `silence_s` (no message, no pong) counts as lost, as a pulled
// cable is never told.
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

namespace waymark::console {

struct RemoteChannel {
  uint32_t id = 0;
  std::string topic, encoding, schema_name, schema;
};

struct RemoteService {
  uint32_t id = 0;
  std::string name, type;
};

struct FoxgloveClientStats {
  bool open = false;
  std::string server_name;
  std::vector<std::string> capabilities;
  std::map<std::string, std::string> metadata;
  double rtt_ms = -1;       // the last ping's round trip (-1: none yet)
  double last_heard_s = 0;  // steadySeconds() of the last thing the server sent
  uint64_t messages = 0, bytes = 0;
  std::string error;  // why the connection ended or failed
};

/// How a wss:// server is trusted. With neither field, the system's certificate authorities.
struct TlsTrust {
  std::string
      ca_file;  // PEM file of the authority (or self-signed certificate) that signed the server's
  std::string fingerprint;  // the server certificate's SHA-256, hex (colons allowed): pinned, no
                            // authority needed
};

class FoxgloveClient {
 public:
  struct Handlers {
    std::function<void()> opened;  // serverInfo received
    std::function<void(const RemoteChannel&)> advertised;
    std::function<void(uint32_t channel)> unadvertised;
    std::function<void(uint32_t subscription, uint64_t stamp_ns, const uint8_t* data, size_t size)>
        message;
    std::function<void(int level, const std::string& message)> status;
    std::function<void(uint32_t call, const std::vector<uint8_t>& response)> service_response;
    /// parameterValues: (name, number) for each numeric parameter, and the request's id.
    std::function<void(const std::vector<std::pair<std::string, double>>&, const std::string& id)>
        parameters;
    std::function<void(const std::string& why)> closed;
  };

  FoxgloveClient();
  ~FoxgloveClient();
  FoxgloveClient(const FoxgloveClient&) = delete;
  FoxgloveClient& operator=(const FoxgloveClient&) = delete;

  /// Connects to ws://HOST:PORT[/PATH] or wss://… (TLS: the server's certificate verified by
  /// `tls`, its name or address checked against the URL's host; the token, if any, goes as
  /// ?token=…) and starts the thread; an error is the handler's `closed`, asynchronously (a
  /// certificate refused among them). `silence_s`: see above. Fails at once on a URL it cannot
  /// read, or a CA file or fingerprint it cannot use.
  Status start(const std::string& url, const std::string& token, Handlers handlers,
               double silence_s = 1.0, const TlsTrust& tls = {});
  /// Closes the connection and ends the thread.
  void stop();
  bool open() const { return open_; }
  FoxgloveClientStats stats() const;
  /// Messages received so far (stats().messages, without copying the rest).
  uint64_t messages() const;

  /// The server's channels and services as advertised so far.
  std::vector<RemoteChannel> channels() const;
  uint32_t serviceId(const std::string& name) const;  // 0: not offered

  /// Subscribes to a server channel; the subscription's id (messages come with it).
  uint32_t subscribe(uint32_t channel);
  void unsubscribe(uint32_t subscription);
  /// A channel of the client's (clientPublish); its id.
  uint32_t advertise(const std::string& topic, const std::string& encoding,
                     const std::string& schema_name, const std::string& schema = {});
  void publish(uint32_t client_channel, const std::vector<uint8_t>& payload);
  /// A service call (the services capability); its call id, 0 when the service is not offered.
  /// `before_send` gets the id before the request leaves: a server on loopback can answer before
  /// this returns, and the answer's handler must already know the call.
  uint32_t callService(const std::string& name, const std::vector<uint8_t>& request,
                       const std::function<void(uint32_t call)>& before_send = {},
                       const std::string& encoding = "cdr");
  void getParameters(const std::vector<std::string>& names, const std::string& id);
  void setParameter(const std::string& name, double value, const std::string& id);

  struct Impl;

 private:
  std::shared_ptr<Impl> impl_;
  std::thread thread_;
  std::atomic<bool> open_{false};
};

/// Splits ws://HOST:PORT/PATH or wss://HOST:PORT/PATH (`secure` true); false when it is not such
/// a URL.
bool parseWsUrl(const std::string& url, std::string& host, std::string& port, std::string& target,
                bool* secure = nullptr);

}  // namespace waymark::console
