// Small shared helpers for timing and summary statistics (benchmarks, rates, time stamps).
#pragma once

#include <vector>

namespace waymark {

/// Seconds on the monotonic clock (steady_clock), for time stamps and timeouts.
double steadySeconds();

/// Percentile p (0–100) of a sample by linear interpolation (copy taken); 0 for an empty one.
double percentile(std::vector<double> v, double p);
inline double median(std::vector<double> v) { return percentile(std::move(v), 50); }

}  // namespace waymark
