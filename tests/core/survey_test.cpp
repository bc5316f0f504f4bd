// The ceiling survey (core/survey) and the map check on synthetic drives whose truth is known
// exactly: a robot driving rows under a grid of codes, its odometry 0.5 % long and turning 0.5 %
// too far, each code's points measured with millimetre noise. The simulator's drive and its
// accuracy figures are `waymark-cli survey`'s (tests/CMakeLists: cli_survey_*).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "loc/pose_filter.h"
#include "survey/map_check.h"
#include "survey/survey.h"

using namespace waymark;

namespace {

struct Drive {
  std::vector<loc::Landmark> codes;  // the truth
  std::vector<loc::Pose2D> truth;    // the robot at each frame
  std::vector<survey::Frame> frames;
};

std::vector<cv::Point2d> codePoints(double size) {
  const loc::Landmark l{0, 0, 0, 0, size};
  std::vector<cv::Point2d> p;
  for (const auto& c : l.corners()) p.push_back(c);
  const double f = 3.5 / 21;
  const cv::Point2d e1 = p[1] - p[0], e2 = p[3] - p[0];
  p.push_back(p[0] + f * (e1 + e2));
  p.push_back(p[1] + f * (e2 - e1));
  p.push_back(p[3] + f * (e1 - e2));
  return p;
}

cv::Point2d apply(const loc::Pose2D& T, const cv::Point2d& p) {
  const double c = std::cos(T.yaw), s = std::sin(T.yaw);
  return {T.x + c * p.x - s * p.y, T.y + s * p.x + c * p.y};
}

/// Rows of codes 1.4 m apart, driven lap after lap along lanes beside each row, up the rows and
/// back down, with real U-turns between lanes; a frame every step (10 cm or a tenth of a U-turn).
/// The odometry integrates each step 0.5 % long and turning 0.5 % too far, with a little noise;
/// every code within 0.7 m of the robot is seen, its points with 1 mm noise.
Drive drive(int rows, int cols, int laps, bool payloads, uint32_t seed) {
  Drive d;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c)
      d.codes.push_back({r * cols + c + 1, 0.2 + 1.4 * c, 0.1 + 1.4 * r,
                         (r * cols + c) % 3 == 0 ? 0.0 : 0.02 * c, 0.12});
  std::mt19937 rng(seed);
  std::normal_distribution<double> px(0, 0.001), odo(0, 0.002);
  const std::vector<cv::Point2d> local = codePoints(0.12);
  const double x0 = 0.0, x1 = 0.2 + 1.4 * (cols - 1) + 0.2;
  // The steps (distance, turn) of the drive.
  std::vector<std::pair<double, double>> steps;
  double heading = 0, y = 0.1 - 0.2;
  auto uturn = [&](double to_y) {
    const double radius = std::abs(to_y - y) / 2;
    const double sign = (std::cos(heading) > 0) == (to_y > y) ? 1.0 : -1.0;
    for (int k = 0; k < 10; ++k) steps.push_back({M_PI * radius / 10, sign * M_PI / 10});
    heading += sign * M_PI;
    y = to_y;
  };
  auto lane = [&] {
    for (double s = 0; s < x1 - x0; s += 0.1) steps.push_back({0.1, 0});
  };
  for (int lap = 0; lap < laps; ++lap) {
    const double off = lap % 2 ? 0.2 : -0.2;
    for (int k = 0; k < rows; ++k) {
      const int r = lap % 2 ? rows - 1 - k : k;
      if (lap > 0 || k > 0) uturn(0.1 + 1.4 * r + off);
      lane();
    }
  }
  loc::Pose2D truth{x0, 0.1 - 0.2, 0}, odom{};
  for (size_t i = 0; i <= steps.size(); ++i) {
    if (i > 0) {
      const auto [ds, dth] = steps[i - 1];
      auto integrate = [](loc::Pose2D& q, double s, double th) {
        q.x += s * std::cos(q.yaw + th / 2);
        q.y += s * std::sin(q.yaw + th / 2);
        q.yaw = std::remainder(q.yaw + th, 2 * M_PI);
      };
      integrate(truth, ds, dth);
      integrate(odom, ds * 1.005 + odo(rng) * ds, dth * 1.005 + odo(rng) * std::abs(dth));
    }
    survey::Frame f;
    f.t = 0.1 * static_cast<double>(i);
    f.odom = odom;
    for (const loc::Landmark& c : d.codes) {
      if (std::hypot(c.x - truth.x, c.y - truth.y) > 0.7) continue;
      survey::Sighting s;
      s.id = c.id;
      s.local = local;
      s.weight = {1, 1, 1, 1, 2, 2, 2};
      const loc::Pose2D cp{c.x, c.y, c.yaw_rad};
      for (const cv::Point2d& q : local) {
        const cv::Point2d w = apply(cp, q);
        const loc::Pose2D in_robot = loc::between(truth, {w.x, w.y, 0});
        s.base.push_back({in_robot.x + px(rng), in_robot.y + px(rng)});
      }
      if (payloads) s.payload = c;
      f.codes.push_back(s);
    }
    d.frames.push_back(f);
    d.truth.push_back(truth);
  }
  return d;
}

double errorOf(const survey::SurveyResult& r, const loc::Landmark& truth) {
  for (const auto& c : r.codes)
    if (c.id == truth.id) return std::hypot(c.landmark.x - truth.x, c.landmark.y - truth.y);
  return 1e9;
}

TEST(Survey, MapsEveryCodeToMillimetresAndEstimatesTheOdometrysScale) {
  const Drive d = drive(3, 5, 4, true, 1);
  survey::SurveyParams p;
  p.anchors = {{1, {d.codes[0].x, d.codes[0].y, d.codes[0].yaw_rad}}};
  const survey::SurveyResult r = survey::solveSurvey(d.frames, p);
  ASSERT_TRUE(r.status) << r.status.text();
  ASSERT_EQ(r.codes.size(), d.codes.size());
  double worst = 0, z2 = 0;
  int n = 0;
  for (const loc::Landmark& t : d.codes) {
    const double e = errorOf(r, t);
    worst = std::max(worst, e);
    for (const auto& c : r.codes)
      if (c.id == t.id && !c.anchored) {
        ASSERT_GT(c.landmark.sigma_x, 0);
        ASSERT_GT(c.landmark.sigma_y, 0);
        const double zx = (c.landmark.x - t.x) / c.landmark.sigma_x,
                     zy = (c.landmark.y - t.y) / c.landmark.sigma_y;
        EXPECT_LT(std::abs(zx), 4) << t.id;
        EXPECT_LT(std::abs(zy), 4) << t.id;
        z2 += zx * zx + zy * zy;
        n += 2;
      }
  }
  // Millimetres near the anchor; the anchor's heading turns the rest a little (its σ says so).
  EXPECT_LT(errorOf(r, d.codes[1]), 0.003);
  EXPECT_LT(worst, 0.02);
  EXPECT_NEAR(r.odo_scale, 0.005, 0.001);
  EXPECT_NEAR(r.odo_yaw_scale, 0.005, 0.002);
  // The σ are honest: not ten times too small, not ten times too large.
  const double nrms = std::sqrt(z2 / n);
  EXPECT_GT(nrms, 0.2);
  EXPECT_LT(nrms, 3.0);
}

TEST(Survey, AMisreadCountsForLittleAndIsCounted) {
  Drive d = drive(2, 4, 3, true, 2);
  survey::SurveyParams p;
  p.anchors = {{1, {d.codes[0].x, d.codes[0].y, d.codes[0].yaw_rad}}};
  const survey::SurveyResult clean = survey::solveSurvey(d.frames, p);
  ASSERT_TRUE(clean.status);
  // One code's points read 10 cm off in a few frames (a misread, a reflection).
  int spoiled = 0;
  for (survey::Frame& f : d.frames)
    for (survey::Sighting& s : f.codes)
      if (s.id == 6 && spoiled < 4) {
        for (auto& q : s.base) q.x += 0.10;
        ++spoiled;
      }
  ASSERT_EQ(spoiled, 4);
  const survey::SurveyResult r = survey::solveSurvey(d.frames, p);
  ASSERT_TRUE(r.status);
  // Where the clean survey put it, to within a millimetre and a half.
  const auto six = [](const survey::SurveyResult& s) {
    for (const auto& c : s.codes)
      if (c.id == 6) return c;
    return survey::SurveyedCode{};
  };
  EXPECT_LT(std::hypot(six(r).landmark.x - six(clean).landmark.x,
                       six(r).landmark.y - six(clean).landmark.y),
            0.0015);
  EXPECT_GE(six(r).outlier_views, 3);
  EXPECT_EQ(six(clean).outlier_views, 0);
}

TEST(Survey, CodesThatCarryOnlyTheirIdAreMappedInTheFirstCodesFrame) {
  const Drive d = drive(2, 4, 3, false, 3);
  const survey::SurveyResult r = survey::solveSurvey(d.frames, {});
  ASSERT_TRUE(r.status);
  // The first code seen is the origin: every code's place relative to it is the truth's.
  const loc::Landmark& first = d.codes[0];
  const survey::SurveyedCode* a = nullptr;
  for (const auto& c : r.codes) a = c.anchored ? &c : a;
  ASSERT_TRUE(a);
  EXPECT_EQ(a->id, first.id);
  EXPECT_NEAR(a->landmark.x, 0, 1e-9);
  for (const loc::Landmark& t : d.codes)
    for (const auto& c : r.codes)
      if (c.id == t.id) {
        // Truth in the first code's frame.
        const loc::Pose2D rel = loc::between({first.x, first.y, first.yaw_rad}, {t.x, t.y, 0});
        EXPECT_LT(std::hypot(c.landmark.x - rel.x, c.landmark.y - rel.y), 0.02) << t.id;
      }
  // A survey that sees nothing says so.
  EXPECT_FALSE(survey::solveSurvey({}, {}).status);
  // An anchor never seen is refused.
  survey::SurveyParams p;
  p.anchors = {{99, {}}};
  EXPECT_FALSE(survey::solveSurvey(d.frames, p).status);
}

TEST(Survey, AnchorsAreParsedStrictly) {
  survey::Anchor a;
  ASSERT_TRUE(survey::parseAnchor("1=0.2,0.1,90", a));
  EXPECT_EQ(a.id, 1);
  EXPECT_NEAR(a.pose.yaw, M_PI / 2, 1e-12);
  for (const char* bad :
       {"", "1", "=1,2,3", "1=1,2", "1=1,2,3,4", "x=1,2,3", "1=a,2,3", "1=nan,2,3"})
    EXPECT_FALSE(survey::parseAnchor(bad, a)) << bad;
}

/// The map check's view of a drive: each code's own pose of the robot, from the real code
/// through the map's (a code moved or turned since the map was made puts the robot elsewhere).
std::vector<std::pair<loc::Pose2D, std::vector<loc::SingleCodePose>>> checkFrames(
    const Drive& d, long moved, cv::Point2d by, long turned, double turn_rad) {
  std::vector<std::pair<loc::Pose2D, std::vector<loc::SingleCodePose>>> out;
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0, 0.002), ny(0, 0.003);
  for (size_t i = 0; i < d.frames.size(); ++i) {
    std::vector<loc::SingleCodePose> codes;
    for (const survey::Sighting& s : d.frames[i].codes) {
      const loc::Landmark& c = d.codes[s.id - 1];
      loc::Pose2D real{c.x, c.y, c.yaw_rad};
      if (s.id == moved) {
        real.x += by.x;
        real.y += by.y;
      }
      if (s.id == turned) real.yaw += turn_rad;
      loc::Pose2D z = loc::compose({c.x, c.y, c.yaw_rad}, loc::between(real, d.truth[i]));
      z.x += n(rng);
      z.y += n(rng);
      z.yaw += ny(rng);
      codes.push_back({s.id, z, std::hypot(real.x - d.truth[i].x, real.y - d.truth[i].y)});
    }
    out.push_back({d.frames[i].odom, codes});
  }
  return out;
}

TEST(MapCheck, FlagsTheCodeThatMovedAndTheOneThatTurnedAndNoOther) {
  const Drive d = drive(3, 5, 2, true, 4);
  survey::MapCheck check;
  std::vector<survey::MapFlag> raised;
  for (const auto& [odom, codes] : checkFrames(d, 7, {0.08, 0}, 13, 10 * M_PI / 180))
    for (const auto& f : check.frame(odom, codes)) raised.push_back(f);
  ASSERT_EQ(raised.size(), 2u);
  ASSERT_TRUE(check.flagged(7));
  ASSERT_TRUE(check.flagged(13));
  EXPECT_TRUE(check.flags().at(7).position);
  EXPECT_NEAR(check.flags().at(7).offset_m, 0.08, 0.015);
  EXPECT_NEAR(check.flags().at(7).towards_deg, 0, 15);
  EXPECT_TRUE(check.flags().at(13).heading);
  EXPECT_NEAR(check.flags().at(13).turn_deg, 10, 1.5);
  EXPECT_NE(check.flags().at(7).text.find("code 7 is"), std::string::npos);
  // A pose from the flagged code alone counts for little; beside a trusted one, it is left out.
  loc::PoseEstimate e;
  e.status = Status::ok();
  e.used_ids = {7};
  e.single = {{7, {1, 1, 0}, 0.3}};
  const loc::PoseEstimate w = check.downWeighted(e);
  EXPECT_GT(w.covariance(0, 0), 0.08 * 0.08);
  e.used_ids = {7, 8};
  e.single.push_back({8, {1.02, 1, 0}, 0.5});
  const loc::PoseEstimate w2 = check.downWeighted(e);
  EXPECT_NEAR(w2.pose.x, 1.02, 1e-9);
  ASSERT_EQ(w2.used_ids.size(), 1u);
  EXPECT_EQ(w2.used_ids[0], 8);
  check.reset();
  EXPECT_FALSE(check.flagged(7));
}

TEST(MapCheck, ARobotPickedUpAndPutDownElsewhereIsNotACodeThatMoved) {
  const Drive d = drive(3, 5, 2, true, 7);
  survey::MapCheck check;
  const auto frames = checkFrames(d, -1, {}, -1, 0);
  // Half way, the robot is carried 1.5 m: its odometry does not know, every code says so.
  for (size_t i = 0; i < frames.size(); ++i) {
    loc::Pose2D odom = frames[i].first;
    if (i > frames.size() / 2) odom.x -= 1.5;
    EXPECT_TRUE(check.frame(odom, frames[i].second).empty()) << i;
  }
  EXPECT_TRUE(check.flags().empty());
  // A jump found a few frames late takes back what those frames said.
  survey::MapCheck late;
  std::vector<survey::MapFlag> raised;
  for (const auto& [odom, codes] : checkFrames(d, 7, {0.08, 0}, -1, 0))
    for (const auto& f : late.frame(odom, codes)) raised.push_back(f);
  ASSERT_TRUE(late.flagged(7));
  late.jumped(1000000);
  EXPECT_FALSE(late.flagged(7));
}

TEST(MapCheck, AMapThatIsRightRaisesNothingAndAFarPayloadIsFlaggedAtOnce) {
  const Drive d = drive(3, 5, 3, true, 6);
  survey::MapCheck check;
  for (const auto& [odom, codes] : checkFrames(d, -1, {}, -1, 0))
    EXPECT_TRUE(check.frame(odom, codes).empty());
  EXPECT_TRUE(check.flags().empty());
  std::vector<loc::SingleCodePose> one{{3, {1, 1, 0}, 0.2, 0.05, 0}};
  const auto f = check.frame({}, one);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_TRUE(f[0].payload);
  EXPECT_NE(f[0].text.find("payload"), std::string::npos);
}

}  // namespace
