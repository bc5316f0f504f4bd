// Frames compressed off the recorder's thread and off the cameras': a few worker threads take
// encoding jobs, and the recorder writes the results in the order the frames came (a file's
// messages stay in arrival order per channel). Jobs beyond the bound wait for the oldest.
#pragma once

#include <atomic>
#include <condition_variable>
#include <deque>
#include <functional>
#include <future>
#include <mutex>
#include <thread>
#include <vector>

namespace waymark::rec {

class EncoderPool {
 public:
  /// `threads` workers (at least 1).
  explicit EncoderPool(int threads);
  ~EncoderPool();
  EncoderPool(const EncoderPool&) = delete;
  EncoderPool& operator=(const EncoderPool&) = delete;

  /// Runs `job` on a worker; the future holds its bytes (empty when the encoder refused).
  std::future<std::vector<uint8_t>> submit(std::function<std::vector<uint8_t>()> job);
  /// The workers' CPU time (user + system), seconds, so far.
  double cpuSeconds() const;

 private:
  void work(size_t index);
  std::mutex mu_;
  std::condition_variable cv_;
  std::deque<std::packaged_task<std::vector<uint8_t>()>> jobs_;
  bool closing_ = false;
  std::vector<std::thread> threads_;
  std::vector<std::atomic<double>> cpu_s_;
};

}  // namespace waymark::rec
