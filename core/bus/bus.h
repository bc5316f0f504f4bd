// A Qt-free message bus: timestamped messages on named topics, delivered to subscribers through
// bounded queues on the subscriber's own thread.
//
// Delivery is chosen by the publisher. kLatest messages (camera frames, scans) may be dropped:
// a subscriber's capacity bounds the droppable messages it holds, and when they fill it the
// oldest one goes, counted per topic. kReliable messages (commands, E-STOP, mission events) are
// never dropped and do not count against the capacity. kState messages (what a panel shows: a
// service's view of itself) are a topic's latest value: a subscriber holds at most one of each
// such topic, a newer one replaces it (that is not a drop), and they do not count against the
// capacity either. A publisher never waits for a subscriber.
//
// Topics use ROS names (/ceiling_camera/image_raw, /scan, …); a subscription takes topic
// prefixes ("/" for everything).
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <typeinfo>
#include <vector>

namespace waymark::bus {

enum class Delivery { kLatest, kReliable, kState };

/// A topic as bus/topics.h registers it: its name, its payload type T, how it is delivered and
/// the ROS schema its recorded message has. Topics of one camera each ("/<camera>/image_raw")
/// hold what follows the camera's name. T is bus/topics.h's WireOnly for a topic only a recording
/// or the agent's clients see, and ConsoleView for a console panel's view (its type is the
/// console's own).
template <class T>
struct Topic {
  using Payload = T;
  const char* name;  // "/scan"; per_camera: "/image_raw"
  Delivery delivery;
  const char* ros_type;  // the recorded schema ("sensor_msgs/msg/LaserScan"); "" when not recorded
  bool per_camera = false;
  /// Transient local in a recording (rosbag2's QoS): a reader that joins late still gets it.
  bool latched = false;

  /// The name: a per-camera topic's on `camera`, any other's as it is.
  std::string on(const std::string& camera) const {
    return per_camera ? "/" + camera + name : std::string(name);
  }
};

struct Message {
  std::string topic;
  uint64_t stamp_ns = 0;  // wall clock, nanoseconds since the Unix epoch
  Delivery delivery = Delivery::kLatest;
  const std::type_info* type = nullptr;
  std::shared_ptr<const void> payload;

  /// The payload if it is a T, else nullptr.
  template <class T>
  const T* as() const {
    return type && *type == typeid(T) ? static_cast<const T*>(payload.get()) : nullptr;
  }
};

class Subscription {
 public:
  Subscription(std::vector<std::string> prefixes, size_t capacity, bool states = true)
      : prefixes_(std::move(prefixes)), capacity_(capacity), states_(states) {}
  /// Waits up to timeout_s for the oldest queued message; false on timeout or once closed and
  /// empty.
  bool wait(Message& out, double timeout_s);
  bool matches(const std::string& topic) const;
  /// Whether it takes kState messages (a recorder or a bridge of streams does not).
  bool takesStates() const { return states_; }
  void push(const Message& m);
  void close();
  uint64_t dropped() const;
  std::map<std::string, uint64_t> droppedByTopic() const;
  size_t depth() const;

 private:
  const std::vector<std::string> prefixes_;
  const size_t capacity_;
  const bool states_;
  mutable std::mutex mu_;
  std::condition_variable cv_;
  std::deque<Message> queue_;
  size_t latest_ = 0;  // droppable messages in the queue
  std::map<std::string, uint64_t> dropped_;
  bool closed_ = false;
};

class Bus {
 public:
  template <class T>
  void publish(const std::string& topic, uint64_t stamp_ns, T value,
               Delivery d = Delivery::kLatest) {
    Message m;
    m.topic = topic;
    m.stamp_ns = stamp_ns;
    m.delivery = d;
    m.type = &typeid(T);
    m.payload = std::make_shared<const T>(std::move(value));
    deliver(m);
  }
  /// Publishes on a registered topic, with its delivery (a per-camera topic: on `camera`).
  template <class T>
  void publish(const Topic<T>& t, uint64_t stamp_ns, T value, const std::string& camera = "") {
    publish(t.on(camera), stamp_ns, std::move(value), t.delivery);
  }
  /// `states` false: the subscription takes the streams, not the panels' views (kState).
  std::shared_ptr<Subscription> subscribe(std::vector<std::string> prefixes, size_t capacity,
                                          bool states = true);
  void unsubscribe(const std::shared_ptr<Subscription>& s);
  /// True when some subscriber takes this topic with this delivery (publishers may skip building
  /// a message).
  bool wanted(const std::string& topic, Delivery d = Delivery::kLatest) const;

 private:
  void deliver(const Message& m);
  mutable std::mutex mu_;
  std::vector<std::shared_ptr<Subscription>> subs_;
};

/// Wall-clock nanoseconds for a steady-clock time in seconds (the console's stamps), by an offset
/// fixed at the first call.
uint64_t wallNs(double steady_s);

}  // namespace waymark::bus
