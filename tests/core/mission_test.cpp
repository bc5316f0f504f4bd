// The wall-target mission's pieces: pink-border segmentation (rendered and real-looking images,
// pink among other colours, partial occlusion), the action payload (valid and hostile), both servo
// controllers, and every state's timeout, e-stop and link loss in the state machine.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "marker/pink_border.h"
#include "servo/action_payload.h"
#include "servo/mission.h"
#include "servo/visual_servo.h"

namespace waymark {
namespace {

const cv::Scalar kPinkBgr(199, 97, 242);  // the simulator's border reflectance × 255

/// A wall with a pink frame (outer 200 px, 30 px thick) around a white window at (220, 140), and
/// patches of colours that are not the border: red, orange, skin, purple-blue, green, gray.
cv::Mat scene(bool occlude = false, double light = 1.0) {
  cv::Mat img(480, 640, CV_8UC3, cv::Scalar(190, 205, 210));
  cv::rectangle(img, cv::Rect(220, 140, 200, 200), kPinkBgr, cv::FILLED);
  cv::rectangle(img, cv::Rect(250, 170, 140, 140), cv::Scalar(230, 230, 230), cv::FILLED);
  const std::pair<cv::Rect, cv::Scalar> patches[] = {
      {{20, 20, 80, 60}, {40, 40, 220}},     // red
      {{120, 20, 80, 60}, {30, 140, 250}},   // orange
      {{20, 380, 80, 60}, {140, 170, 230}},  // skin
      {{520, 20, 80, 60}, {200, 60, 90}},    // purple-blue
      {{520, 380, 80, 60}, {60, 180, 60}},   // green
      {{440, 200, 60, 60}, {128, 128, 128}}  // gray
  };
  for (const auto& [r, c] : patches) cv::rectangle(img, r, c, cv::FILLED);
  if (occlude)
    cv::rectangle(img, cv::Rect(200, 250, 260, 40), cv::Scalar(60, 60, 60), cv::FILLED);  // an arm
  img.convertTo(img, -1, light);
  cv::Mat noise(img.size(), CV_16SC3);
  cv::randn(noise, 0, 4);
  cv::Mat out;
  img.convertTo(out, CV_16SC3);
  out += noise;
  out.convertTo(out, CV_8UC3);
  return out;
}

TEST(PinkBorder, FindsTheFrameAmongOtherColoursWithBothMethods) {
  for (auto method : {marker::MarkerMethod::kRedBlueGreen, marker::MarkerMethod::kHsv}) {
    marker::MarkerParams p;
    p.method = method;
    const marker::MarkerResult r = marker::findPinkBorder(scene(), p);
    ASSERT_TRUE(r.found) << int(method);
    EXPECT_EQ(r.components, 1) << "a distractor was taken for pink, method " << int(method);
    EXPECT_NEAR(r.box.x, 220, 3);
    EXPECT_NEAR(r.box.y, 140, 3);
    EXPECT_NEAR(r.box.width, 200, 4);
    EXPECT_NEAR(r.box.height, 200, 4);
    EXPECT_NEAR(r.centroid.x, 320, 2);
    EXPECT_NEAR(r.centroid.y, 240, 2);
    EXPECT_TRUE(r.inner_from_hole);
    // The window: the white square, with at most a few pixels of the frame around it.
    EXPECT_TRUE((r.inner & cv::Rect(250, 170, 140, 140)) == cv::Rect(250, 170, 140, 140));
    EXPECT_LE(r.inner.width, 152);
    EXPECT_LE(r.inner.height, 152);
    EXPECT_NEAR(r.area_px, 200 * 200 - 140 * 140, 1500);
  }
}

TEST(PinkBorder, SurvivesPartialOcclusionAndDimLight) {
  marker::MarkerParams p;
  const marker::MarkerResult r = marker::findPinkBorder(scene(true), p);
  ASSERT_TRUE(r.found);
  // The arm cuts the frame in two; the larger part is kept and the window comes from its box.
  EXPECT_NEAR(r.box.x, 220, 3);
  EXPECT_GE(r.box.height, 100);
  EXPECT_FALSE(r.inner.empty());
  // Dim light (60 %): the paper's combination still separates pink from the rest.
  const marker::MarkerResult dim = marker::findPinkBorder(scene(false, 0.6), p);
  ASSERT_TRUE(dim.found);
  EXPECT_EQ(dim.components, 1);
  EXPECT_NEAR(dim.box.width, 200, 4);
}

TEST(PinkBorder, NothingPinkIsNothingFoundAndBadInputIsRefused) {
  cv::Mat img = scene();
  cv::rectangle(img, cv::Rect(200, 120, 240, 240), cv::Scalar(190, 205, 210), cv::FILLED);
  EXPECT_FALSE(marker::findPinkBorder(img, {}).found);
  EXPECT_FALSE(marker::findPinkBorder(cv::Mat(), {}).found);
  EXPECT_FALSE(marker::findPinkBorder(cv::Mat(10, 10, CV_8UC1, cv::Scalar(0)), {}).found);
}

TEST(ActionPayload, IsDescribedWithItsDestinationAndWhatItActsOn) {
  const cv::Rect2d area(-0.5, -0.5, 7, 5);
  const std::pair<const char*, const char*> cases[] = {
      {"WMA:cup:goto:1.0,1.5", "goto (1.00, 1.50) m with cup"},
      {"WMA:box-2:goto:-0.25,4.5,90", "goto (-0.25, 4.50) m, yaw 90° with box-2"},
      {"WMA:cup:wait:2.5", "wait 2.5 s with cup"},
      {"WMA:cup:grasp", "grasp cup"}};
  for (const auto& [text, said] : cases) {
    servo::ActionPayload a;
    ASSERT_TRUE(servo::parseActionPayload(text, area, a)) << text;
    EXPECT_EQ(servo::describeAction(a), said) << text;
  }
}

TEST(ActionPayload, AcceptsTheDocumentedFormsAndRefusesEverythingElseWithAReason) {
  const cv::Rect2d area(-0.5, -0.5, 7, 5);
  servo::ActionPayload a;
  ASSERT_TRUE(servo::parseActionPayload("WMA:cup:goto:1.0,1.5", area, a));
  EXPECT_EQ(a.object, "cup");
  EXPECT_EQ(a.action, servo::ActionKind::kGoto);
  EXPECT_DOUBLE_EQ(a.goal.x, 1.0);
  EXPECT_FALSE(a.goal_yaw_deg);
  ASSERT_TRUE(servo::parseActionPayload("WMA:box-2:goto:-0.25,4.5,90", area, a));
  EXPECT_DOUBLE_EQ(*a.goal_yaw_deg, 90);
  ASSERT_TRUE(servo::parseActionPayload("WMA:cup:wait:2.5", area, a));
  EXPECT_DOUBLE_EQ(a.wait_s, 2.5);
  for (const char* ok : {"WMA:cup:grasp", "WMA:cup:release", "WMA:cup:none"})
    EXPECT_TRUE(servo::parseActionPayload(ok, area, a)) << ok;
  const std::pair<std::string, std::string> bad[] = {
      {"WMA:cup:explode", "unknown action"},
      {"WMA:cup:goto:9.0,1.0", "outside the map"},
      {"WMA:cup:goto:1.0", "x,y"},
      {"WMA:cup:goto:1e3,1", "plain decimal"},
      {"WMA:cup:goto:nan,1", "plain decimal"},
      {"WMA:cup:goto:inf,1", "plain decimal"},
      {"WMA:cup:goto:0x10,1", "plain decimal"},
      {"WMA:cup:goto:1.,1", "plain decimal"},
      {"WMA:cup:goto:1,2,400", "yaw"},
      {"WMA:cup:wait:0", "more than 0"},
      {"WMA:cup:wait:601", "at most 600"},
      {"WMA:cup:wait", "duration"},
      {"WMA:cup:grasp:now", "no arguments"},
      {"WMA:Cup:grasp", "object name"},
      {"WMA::grasp", "object name"},
      {"WMA:" + std::string(33, 'a') + ":grasp", "1–32"},
      {"WMA:cup:grasp:1:2", "too many"},
      {"WM:1:2:3", "not a WMA"},
      {"", "not a WMA"},
      {"WMA:cup:grasp\n", "non-printable"},
      {"WMA:c\xc3\xbcp:grasp", "non-ASCII"},
      {"WMA:cup:wait:" + std::string(200, '1'), "bytes"},
  };
  for (const auto& [text, why] : bad) {
    const Status st = servo::parseActionPayload(text, area, a);
    EXPECT_FALSE(st) << text;
    EXPECT_NE(st.message().find(why), std::string::npos) << text << " → " << st.message();
  }
}

TEST(VisualServo, PaperControllerStepsEvery200msAndStopsWithin5px) {
  servo::ServoParams p;
  p.controller = servo::ControllerKind::kPaper;
  p.expected_size_px = 400;
  servo::VisualServo s(p);
  // Too small (far) and to the right: forward 10 mm/s, turn right 1°/s.
  servo::ServoCommand c = s.update(0, 200, 400);
  EXPECT_DOUBLE_EQ(c.v, 0.010);
  EXPECT_NEAR(c.w, -M_PI / 180, 1e-12);
  // Within the period the command is held even if the errors changed.
  c = s.update(0.1, 500, 200);
  EXPECT_DOUBLE_EQ(c.v, 0.010);
  c = s.update(0.2, 500, 200);  // too big (close), to the left
  EXPECT_DOUBLE_EQ(c.v, -0.010);
  EXPECT_GT(c.w, 0);
  c = s.update(0.4, 404, 323);
  EXPECT_TRUE(c.aligned);
  EXPECT_EQ(c.v, 0);
  EXPECT_EQ(c.w, 0);
}

TEST(VisualServo, ProportionalControllerIsProportionalToTheDistanceError) {
  servo::ServoParams p;
  p.expected_size_px = 400;
  p.standoff_m = 0.25;
  p.gain_v = 0.8;
  servo::VisualServo s(p);
  // Half the expected size = twice the stand-off: 0.25 m too far → 0.2 m/s (centred: no slowdown).
  servo::ServoCommand c = s.update(0, 200, p.centre_x_px);
  EXPECT_NEAR(c.v, 0.8 * 0.25, 1e-9);
  EXPECT_EQ(c.w, 0);
  c = s.update(0.05, 100, p.centre_x_px);  // 0.75 m too far: limited
  EXPECT_NEAR(c.v, p.max_speed_mps, 1e-9);
  c = s.update(0.1, 398, p.centre_x_px + 100);  // size fine, target right
  EXPECT_LT(c.w, 0);
  EXPECT_EQ(c.v, 0);
}

// --- The state machine -------------------------------------------------------------------------

servo::MissionInput seen(double t, double size, double cx = 320.5) {
  servo::MissionInput in;
  in.t = t;
  in.have_frame = true;
  in.marker_found = true;
  in.marker_size_px = size;
  in.marker_centre_x_px = cx;
  return in;
}

servo::MissionParams fastParams() {
  servo::MissionParams p;
  p.servo.expected_size_px = 400;
  p.servo.centre_x_px = 320.5;
  p.map_area = {-1, -1, 8, 6};
  return p;
}

/// Drives a mission to READ with a stationary, aligned view.
void toRead(servo::Mission& m, double& t) {
  m.start(t);
  m.step(seen(t += 0.1, 400));  // SEARCH → APPROACH
  ASSERT_EQ(m.state(), servo::MissionState::kApproach);
  m.step(seen(t += 0.1, 400));  // aligned
  ASSERT_EQ(m.state(), servo::MissionState::kAligned);
  for (int i = 0; i < 10 && m.state() == servo::MissionState::kAligned; ++i)
    m.step(seen(t += 0.1, 400));
  ASSERT_EQ(m.state(), servo::MissionState::kRead);
}

TEST(Mission, RunsThroughEveryStateToDone) {
  servo::Mission m(fastParams());
  double t = 0;
  toRead(m, t);
  servo::MissionInput in = seen(t += 0.1, 400);
  in.read_attempted = true;
  in.read_text = "WMA:cup:wait:1";
  in.beam_broken = true;
  servo::MissionOutput o = m.step(in);
  EXPECT_EQ(o.state, servo::MissionState::kGrasp);
  o = m.step(in);  // closes
  EXPECT_EQ(o.gripper, servo::GripperRequest::kClose);
  in.paddles_closed = true;
  o = m.step(in);
  EXPECT_EQ(o.gripper, servo::GripperRequest::kLiftUp);
  in.lift_up = true;
  o = m.step(in);
  EXPECT_EQ(o.state, servo::MissionState::kAct);
  for (int i = 0; i < 20 && m.active(); ++i) {
    in.t = (t += 0.1);
    m.step(in);
  }
  EXPECT_EQ(m.state(), servo::MissionState::kDone);
  EXPECT_GE(m.timeToAlign(), 0);
  EXPECT_GE(m.history().size(), 7u);
}

TEST(Mission, EveryStateTimesOut) {
  const servo::MissionParams p = fastParams();
  auto expectTimeout = [](servo::Mission& m, servo::MissionInput in, double& t, double limit,
                          const char* state) {
    const double until = t + limit + 1;
    while (m.active() && t < until) {
      in.t = (t += 0.1);
      m.step(in);
    }
    EXPECT_EQ(m.state(), servo::MissionState::kFailed) << state;
    EXPECT_NE(m.reason().find(std::string(state) + " timed out"), std::string::npos) << m.reason();
  };
  {  // SEARCH: never sees the border (and turns meanwhile).
    servo::Mission m(p);
    double t = 0;
    m.start(0);
    servo::MissionInput in;
    in.have_frame = true;
    in.t = 0.1;
    EXPECT_GT(m.step(in).w, 0);
    expectTimeout(m, in, t, p.search_timeout_s, "SEARCH");
  }
  {  // APPROACH: visible but never the right size.
    servo::Mission m(p);
    double t = 0;
    m.start(0);
    m.step(seen(t += 0.1, 100));
    expectTimeout(m, seen(t, 100), t, p.approach_timeout_s, "APPROACH");
  }
  {  // ALIGNED: the robot never stands still.
    servo::Mission m(p);
    double t = 0;
    m.start(0);
    m.step(seen(t += 0.1, 400));
    m.step(seen(t += 0.1, 400));
    servo::MissionInput in = seen(t, 400);
    in.v = 0.05;
    expectTimeout(m, in, t, p.aligned_timeout_s, "ALIGNED");
  }
  {  // READ: frames come but the pipeline is never run (read_attempted stays false).
    servo::Mission m(p);
    double t = 0;
    toRead(m, t);
    expectTimeout(m, seen(t, 400), t, p.read_timeout_s, "READ");
  }
  {  // GRASP: the paddles never report closed.
    servo::Mission m(p);
    double t = 0;
    toRead(m, t);
    servo::MissionInput in = seen(t += 0.1, 400);
    in.read_attempted = true;
    in.read_text = "WMA:cup:grasp";
    in.beam_broken = true;
    m.step(in);
    in.read_text.reset();
    expectTimeout(m, in, t, p.grasp_timeout_s, "GRASP");
  }
  {  // ACT: navigation never arrives.
    servo::Mission m(p);
    double t = 0;
    toRead(m, t);
    servo::MissionInput in = seen(t += 0.1, 400);
    in.read_attempted = true;
    in.read_text = "WMA:cup:goto:1,1";
    in.beam_broken = in.paddles_closed = in.lift_up = true;
    for (int i = 0; i < 4; ++i) m.step(in);
    ASSERT_EQ(m.state(), servo::MissionState::kAct);
    in.read_text.reset();
    in.nav = plan::NavState::kActive;
    expectTimeout(m, in, t, p.act_timeout_s, "ACT");
  }
}

TEST(Mission, LosingTheTargetEstopAndLinkLossStopTheRobotAndSayWhy) {
  const servo::MissionParams p = fastParams();
  {
    servo::Mission m(p);
    double t = 0;
    m.start(0);
    m.step(seen(t += 0.1, 200));
    servo::MissionInput gone;
    gone.have_frame = true;
    servo::MissionOutput o;
    for (int i = 0; i < 30 && m.active(); ++i) {
      gone.t = (t += 0.1);
      o = m.step(gone);
      if (m.active()) {
        EXPECT_TRUE(o.drive && o.v == 0 && o.w == 0);  // stands still meanwhile
      }
    }
    EXPECT_EQ(m.state(), servo::MissionState::kFailed);
    EXPECT_NE(m.reason().find("target lost"), std::string::npos);
    EXPECT_TRUE(o.stop);
  }
  for (int which = 0; which < 2; ++which)
    for (int steps = 0; steps < 4; ++steps) {  // in SEARCH, APPROACH, ALIGNED, READ
      servo::Mission m(p);
      double t = 0;
      m.start(0);
      for (int i = 0; i < steps * 2; ++i) m.step(seen(t += 0.25, 400));
      servo::MissionInput in = seen(t += 0.1, 400);
      (which == 0 ? in.estop : in.link_ok) = which == 0;
      const servo::MissionOutput o = m.step(in);
      EXPECT_TRUE(o.stop);
      EXPECT_FALSE(o.drive);
      EXPECT_EQ(m.state(), servo::MissionState::kFailed);
      EXPECT_EQ(m.reason(), which == 0 ? "e-stop" : "robot link lost");
    }
}

TEST(Mission, AHostilePayloadIsRefusedAndTheRobotDoesNothing) {
  for (const char* text :
       {"WMA:cup:selfdestruct", "WMA:cup:goto:100,100", "DROP TABLE", "WMA:cup:wait:1e9"}) {
    servo::Mission m(fastParams());
    double t = 0;
    toRead(m, t);
    servo::MissionInput in = seen(t += 0.1, 400);
    in.read_attempted = true;
    in.read_text = text;
    in.beam_broken = true;
    const servo::MissionOutput o = m.step(in);
    EXPECT_EQ(m.state(), servo::MissionState::kFailed) << text;
    EXPECT_NE(m.reason().find("action refused"), std::string::npos) << m.reason();
    EXPECT_EQ(o.gripper, servo::GripperRequest::kNone);
    EXPECT_FALSE(o.drive);
    EXPECT_FALSE(o.start_goto);
    EXPECT_TRUE(o.stop);
  }
}

}  // namespace
}  // namespace waymark
