// The recorder: a bus subscriber on its own thread that writes every stream to an MCAP file
// (SessionWriter's topics). It never blocks a publisher: frames it cannot keep up with are dropped
// from its queue and counted. A write error (a full disk) stops the recording with the reason;
// the rest of the program goes on.
#pragma once

#include <atomic>
#include <mutex>
#include <string>
#include <thread>

#include "bus/bus.h"
#include "record/mcap_writer.h"
#include "record/session_writer.h"

namespace waymark::rec {

struct RecorderStats {
  bool active = false;
  std::string path;
  std::string error;        // why the last recording stopped early, or ""
  uint64_t bytes = 0, messages = 0, dropped = 0;
  double seconds = 0;       // since the recording started
  double mb_per_s = 0;      // file bytes over the last second or so
  double cpu_s = 0;         // the recorder thread's CPU time (user + system) so far
};

class Recorder {
 public:
  explicit Recorder(bus::Bus& bus) : bus_(bus) {}
  ~Recorder() { stop(); }
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  /// Opens `path` and starts recording every topic on the bus. `queue` bounds the frames held.
  Status start(const std::string& path, const McapWriterOptions& options = {}, size_t queue = 256);
  /// Writes what is queued, closes the file (summary and footer) and stops.
  Status stop();
  RecorderStats stats() const;

 private:
  void loop();
  Status write(const bus::Message& m);
  bus::Bus& bus_;
  std::shared_ptr<bus::Subscription> sub_;
  std::thread thread_;
  std::atomic<bool> running_{false};
  // The writer is the recorder thread's alone (start and stop join it); the window reads only
  // the counters below, so a chunk being compressed never stalls it.
  McapWriter writer_;
  std::unique_ptr<SessionWriter> session_;
  std::atomic<uint64_t> bytes_{0}, messages_{0};
  std::atomic<double> started_{0}, rate_{0}, cpu_s_{0};
  mutable std::mutex mu_;  // path_ and error_
  std::string path_, error_;
};

}  // namespace waymark::rec
