// Both servo controllers bring the simulated robot to the wall target from many starts, and the
// whole mission (read, grasp, act) completes; the read is exact and the raw module errors counted.
#include <gtest/gtest.h>

#include "sim/wall_trial.h"

namespace waymark::sim {
namespace {

void runFrom(servo::ControllerKind kind, const std::vector<WallTrialSpec>& specs) {
  const World world = defaultWorld();
  const servo::MissionParams mp = wallMissionParams(world, 0, kind);
  for (const auto& spec : specs) {
    const WallTrialResult r = runWallTrial(world, spec, mp);
    SCOPED_TRACE(std::string(servo::controllerName(kind)) + " from " +
                 std::to_string(spec.distance_m) + " m, lateral " + std::to_string(spec.lateral_m) +
                 ", heading " + std::to_string(spec.heading_deg));
    EXPECT_TRUE(r.reached) << r.reason;
    EXPECT_TRUE(r.identified) << r.reason;
    EXPECT_FALSE(r.data_error);
    EXPECT_TRUE(r.grasped) << r.reason;
    EXPECT_EQ(r.final_state, servo::MissionState::kDone) << r.reason;
    EXPECT_GT(r.raw_modules, 0);
    EXPECT_LT(double(r.raw_module_errors) / std::max(1L, r.raw_modules), 0.05);
  }
}

TEST(WallTrial, ProportionalControllerConvergesFromManyStarts) {
  std::vector<WallTrialSpec> specs;
  for (double d : {0.5, 1.0, 1.5, 2.0})
    for (double side : {-1.0, 1.0}) {
      WallTrialSpec s;
      s.distance_m = d;
      s.lateral_m = side * 0.3 * d;
      s.heading_deg = -side * 20;  // looking away from the target: SEARCH must find it
      s.exposure_ms = d < 1 ? 0.7 : 1.4;
      specs.push_back(s);
    }
  runFrom(servo::ControllerKind::kProportional, specs);
}

TEST(WallTrial, ThePapersControllerConvergesToo) {
  std::vector<WallTrialSpec> specs;
  for (double d : {0.6, 1.8}) {
    WallTrialSpec s;
    s.distance_m = d;
    s.lateral_m = 0.15;
    s.heading_deg = 8;
    s.frame_hz = 5;  // it acts every 200 ms
    specs.push_back(s);
  }
  runFrom(servo::ControllerKind::kPaper, specs);
}

}  // namespace
}  // namespace waymark::sim
