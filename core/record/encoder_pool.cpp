#include "record/encoder_pool.h"

#include <algorithm>
#include <ctime>

namespace waymark::rec {

EncoderPool::EncoderPool(int threads) : cpu_s_(static_cast<size_t>(std::max(1, threads))) {
  for (size_t i = 0; i < cpu_s_.size(); ++i) {
    cpu_s_[i] = 0;
    threads_.emplace_back([this, i] { work(i); });
  }
}

EncoderPool::~EncoderPool() {
  {
    std::lock_guard<std::mutex> lk(mu_);
    closing_ = true;
  }
  cv_.notify_all();
  for (auto& t : threads_) t.join();
}

std::future<std::vector<uint8_t>> EncoderPool::submit(std::function<std::vector<uint8_t>()> job) {
  std::packaged_task<std::vector<uint8_t>()> task(std::move(job));
  auto f = task.get_future();
  {
    std::lock_guard<std::mutex> lk(mu_);
    jobs_.push_back(std::move(task));
  }
  cv_.notify_one();
  return f;
}

double EncoderPool::cpuSeconds() const {
  double s = 0;
  for (const auto& c : cpu_s_) s += c;
  return s;
}

void EncoderPool::work(size_t index) {
  while (true) {
    std::packaged_task<std::vector<uint8_t>()> task;
    {
      std::unique_lock<std::mutex> lk(mu_);
      cv_.wait(lk, [&] { return closing_ || !jobs_.empty(); });
      // Jobs still queued at close are run: the recorder waits for every frame it handed over.
      if (jobs_.empty()) return;
      task = std::move(jobs_.front());
      jobs_.pop_front();
    }
    task();
    timespec cpu{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &cpu);
    cpu_s_[index] = static_cast<double>(cpu.tv_sec) + cpu.tv_nsec * 1e-9;
  }
}

}  // namespace waymark::rec
