// Small shared helpers for timing and summary statistics (benchmarks, rates, time stamps).
#pragma once

#include <cstdint>

#include <algorithm>
#include <deque>
#include <vector>

namespace waymark {

/// Seconds on the monotonic clock (steady_clock), for time stamps and timeouts.
double steadySeconds();
/// Milliseconds since the Unix epoch on the wall clock (timestamps other machines read).
int64_t unixMs();

/// Percentile p (0–100) of a sample by linear interpolation (copy taken); 0 for an empty one.
double percentile(std::vector<double> v, double p);
/// The mean (0 for none).
inline double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0 : s / static_cast<double>(v.size());
}
inline double median(std::vector<double> v) {
  return percentile(std::move(v), 50);
}

/// Events (frames, scans) per second over the last second: `now` is added to `times`, and the
/// times older than a second are dropped.
inline double fpsOver(std::deque<double>& times, double now) {
  times.push_back(now);
  while (!times.empty() && times.front() < now - 1.0) times.pop_front();
  return times.size() > 1 ? (times.size() - 1) / std::max(1e-3, times.back() - times.front()) : 0;
}

}  // namespace waymark
