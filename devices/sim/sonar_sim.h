// The simulated sonar ring: each transducer of the robot model's SonarUnit list is a cone
// (the model's beam width) cast in the world from its pose on the robot; the reading is the
// distance to the nearest wall or obstacle point inside the cone, or the model's maximum range
// when there is none. ARCOS fires the ring in banks of eight (transducers 0–7, 8–15, …), one
// transducer of each enabled bank per firing cycle, in index order; the readings fired since
// the last SIP go into the next one. Noise and specular misses (SonarSpec) can be turned off.
// docs/arcos-notes.md "Sonar" is the contract an independent client checks against.
#pragma once

#include <map>
#include <random>
#include <vector>

#include "sim/sim_robot.h"

namespace waymark::sim {

/// One reading: the transducer's index and its range, mm.
struct SonarReading {
  int index = 0;
  double range_mm = 0;
};

/// Nearest distance (m) from `o` to a wall or obstacle point within ±half_beam (rad, < π/2) of
/// heading `th`, and the angle (rad) between that point's surface normal and the line of sight;
/// +inf when nothing is in the cone.
double castSonarCone(const World& world, cv::Point2d o, double th, double half_beam,
                     double* incidence = nullptr);

class SonarRing {
 public:
  SonarRing(const World& world, uint64_t seed);

  /// Fires every transducer due by `now` (s) from the robot's true pose.
  void poll(double now, const Pose2& pose);
  /// The readings fired since the last take, each transducer's latest, in index order.
  std::vector<SonarReading> take();
  /// SONAR: the banks on, bit k = bank k (transducers 8k … 8k+7). All on after OPEN.
  void setBanks(unsigned mask);
  unsigned banks() const { return banks_; }
  /// The banks the model has (bit k set when bank k has a transducer).
  unsigned presentBanks() const { return present_; }
  /// Restarts the firing order (OPEN).
  void restart(double now);

 private:
  double fire(const dev::arcos::RobotModel::Sonar& s, const Pose2& pose);

  const World& world_;
  std::vector<std::vector<dev::arcos::RobotModel::Sonar>> bank_units_;  // by bank, index order
  std::vector<size_t> next_in_bank_;
  std::map<int, double> pending_;
  unsigned banks_ = 0, present_ = 0;
  double next_fire_ = 0;
  std::mt19937_64 rng_;
  std::normal_distribution<double> noise_{0.0, 1.0};
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
};

}  // namespace waymark::sim
