// The recorder: a bus subscriber on its own thread that writes every stream to an MCAP file
// (SessionWriter's topics). It never blocks a publisher: frames it cannot keep up with are dropped
// from its queue and counted. Frames are compressed (png by default) on the recorder's thread,
// never on a camera's. A recording starts with the latched topics (/tf_static, camera_info).
//
// Disk: the free space of the file's filesystem is checked before the file is created and about
// once a second while recording; below min_free_bytes the recorder closes the file (the open
// chunk, the summary and the footer: a whole, indexed file) and says why. A write error (a disk
// filled by someone else) stops it too, with the reason; the rest of the program goes on.
#pragma once

#include <atomic>
#include <deque>
#include <future>
#include <mutex>
#include <string>
#include <thread>

#include "bus/bus.h"
#include "record/encoder_pool.h"
#include "record/mcap_writer.h"
#include "record/session_writer.h"

namespace waymark::rec {

struct RecorderOptions {
  McapWriterOptions mcap;
  /// How frames are kept; png (lossless) unless the operator chose raw or jpeg.
  ImageRecording images;
  /// Written first, as a ROS recorder receives latched topics when it subscribes.
  LatchedTopics latched;
  /// Camera frames (droppable messages) the queue holds before the oldest goes.
  size_t queue = 256;
  /// The recording does not start, or stops cleanly, when the filesystem has less free space
  /// than this (bytes). Leave room for the last chunk and the summary: a few chunk_bytes.
  /// Typical 256 MB on a laptop; tests use a few MB on a small tmpfs.
  uint64_t min_free_bytes = 256ull << 20;
  /// How often the free space is looked at while recording (seconds of wall clock).
  double disk_check_period_s = 1.0;
  /// Threads that compress frames (png, jpeg). Two keep up with two 640x480 cameras at 30 fps
  /// in png on a laptop; raise it for more or larger cameras.
  int encoder_threads = 2;
};

/// The free bytes for an unprivileged writer on the filesystem holding `path` (a file or a
/// directory; a file not yet created is looked up by its directory); false when it cannot be
/// read.
bool freeDiskBytes(const std::string& path, uint64_t& free_bytes);

/// The free space on a recording's filesystem against a margin, looked up once a period or
/// once a quarter of the margin has been written since the last look, whichever comes first
/// (statvfs is cheap, but not free at 100 messages a second; a recorder faster than real time
/// must not outrun its margin). The recorder and `waymark-cli record` both stop on it.
class DiskGuard {
 public:
  DiskGuard(uint64_t min_free_bytes = 256ull << 20, double period_s = 1.0)
      : min_free_(min_free_bytes), period_s_(period_s) {}
  /// An error saying why ("3 MB free on the disk, below the margin of 4 MB") when the
  /// free space is below the margin; ok when it is above or cannot be read. `bytes_written`:
  /// the file's size now; `now`: look whatever the period.
  Status check(const std::string& path, uint64_t bytes_written, bool now = false);
  bool known() const { return known_; }
  uint64_t freeBytes() const { return free_; }
  uint64_t margin() const { return min_free_; }

 private:
  uint64_t min_free_;
  double period_s_;
  double last_s_ = -1e18;
  uint64_t last_bytes_ = 0;
  bool known_ = false;
  uint64_t free_ = 0;
};

struct RecorderStats {
  bool active = false;
  std::string path;
  std::string error;          // why the last recording stopped early, or ""
  uint64_t bytes = 0;         // the file's size so far
  uint64_t messages = 0;      // messages in the file (what a reader will count)
  uint64_t dropped = 0;       // frames the recorder could not keep up with
  uint64_t before_start = 0;  // messages captured before the latched topics' stamp, not kept
  double seconds = 0;         // since the recording started (frozen when it stops)
  double mb_per_s = 0;        // file bytes over the last second or so
  double cpu_s = 0;           // the recorder's and its encoders' CPU time (user + system) so far
  uint64_t free_bytes = 0;    // free space on the file's filesystem, at the last check
  bool free_known = false;
  /// Seconds until the free space falls to the margin at the current rate; negative: unknown
  /// (no rate yet).
  double seconds_left = -1;
  std::string images;  // raw, png or jpeg:Q
};

class Recorder {
 public:
  explicit Recorder(bus::Bus& bus) : bus_(bus) {}
  ~Recorder() { static_cast<void>(stop()); }  // nobody is left to tell: the stats hold the error
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  /// Opens `path` and starts recording every topic on the bus, the latched topics first.
  /// Fails (nothing created) when the disk has less than options.min_free_bytes free.
  Status start(const std::string& path, const RecorderOptions& options = {});
  /// Writes what is queued, closes the file (summary and footer) and stops.
  Status stop();
  RecorderStats stats() const;

 private:
  void loop();
  Status write(const bus::Message& m);
  /// The latched topics, once, before the first message (or at stop when none came).
  Status writeLatched();
  /// A message received: a frame to compress goes to the pool, and everything waits in arrival
  /// order for the frames ahead of it.
  void queue(const bus::Message& m);
  /// Writes the messages at the head whose frames are encoded (all of them, waiting, when
  /// `all`; the oldest, waiting, while more than the bound are held).
  Status writeReady(bool all);
  /// The guard's verdict, its numbers copied for stats().
  Status checkDisk(bool now);
  void fail(const Status& st);
  bus::Bus& bus_;
  std::shared_ptr<bus::Subscription> sub_;
  std::thread thread_;
  std::atomic<bool> running_{false};
  RecorderOptions opt_;
  // The writer is the recorder thread's alone (start and stop join it); the window reads only
  // the counters below, so a chunk being compressed never stalls it.
  McapWriter writer_;
  std::unique_ptr<SessionWriter> session_;
  bool latched_due_ = false;  // the recorder thread's (start and stop join it)
  uint64_t latched_ns_ = 0;   // the latched topics' stamp: nothing older is written after them
  std::atomic<uint64_t> before_start_{0};
  struct Pending {
    bus::Message m;
    std::future<std::vector<uint8_t>> encoded;  // valid for a frame sent to the pool
  };
  std::deque<Pending> pending_;  // the recorder thread's
  std::unique_ptr<EncoderPool> pool_;
  std::atomic<uint64_t> bytes_{0}, messages_{0}, free_{0};
  std::atomic<bool> free_known_{false};
  std::atomic<double> started_{0}, ended_{0}, rate_{0}, cpu_s_{0}, pool_cpu_s_{0};
  DiskGuard disk_;         // the recorder thread's, once started
  mutable std::mutex mu_;  // path_ and error_
  std::string path_, error_;
};

}  // namespace waymark::rec
