#include "servo/mission_driver.h"

#include <cmath>

#include <opencv2/imgproc.hpp>

#include "common/stats.h"

namespace waymark::servo {

void MissionDriver::start(double t) {
  mission_.start(t);
  want_read_ = false;
  goto_started_ = false;
}

bool MissionDriver::looking() const {
  return mission_.state() != MissionState::kGrasp && mission_.state() != MissionState::kAct;
}

CodeRead MissionDriver::readCode(bool want, const cv::Mat& image, const marker::MarkerResult& m,
                                 const vision::QrPipelineParams& qp) {
  CodeRead r;
  if (!want || !m.found || m.inner.empty() || image.empty()) return r;
  const cv::Rect inner = m.inner & cv::Rect(0, 0, image.cols, image.rows);
  if (inner.empty()) return r;
  const double t0 = steadySeconds();
  // Identification on the border's window only (the paper's "inner region").
  cv::Mat gray;
  if (image.channels() == 3)
    cv::cvtColor(image(inner), gray, cv::COLOR_BGR2GRAY);
  else
    gray = image(inner);
  r.attempted = true;
  r.trace = vision::runQrPipeline(gray, qp);
  if (!r.trace.decoded.empty()) r.text = r.trace.decoded.front().text;
  r.ms = (steadySeconds() - t0) * 1000;
  return r;
}

MissionOutput MissionDriver::step(double t, const marker::MarkerResult* m, const CodeRead& read,
                                  const RobotSense& s) {
  MissionInput in;
  in.t = t;
  in.estop = s.estop;
  in.link_ok = s.link_ok;
  in.have_frame = m != nullptr;
  if (m) {
    in.marker_found = m->found;
    in.marker_size_px = m->box.height;
    in.marker_centre_x_px = m->box.x + m->box.width / 2.0;
  }
  in.read_attempted = read.attempted;
  in.read_text = read.text;
  in.v = s.v;
  in.w = s.w;
  in.gripper_present = s.gripper_present;
  in.paddles_open = s.paddles_open;
  in.paddles_closed = s.paddles_closed;
  in.lift_up = s.lift_up;
  in.lift_down = s.lift_down;
  in.beam_broken = s.beam_broken;
  if (goto_started_) in.nav = s.nav;
  MissionOutput out = mission_.step(in);
  want_read_ = out.want_read;
  if (goto_started_) out.drive = false;
  if (out.start_goto) goto_started_ = true;
  return out;
}

void MissionDriver::dispatch(const MissionOutput& out, MissionActuators& act) {
  if (out.stop) act.stop();
  if (out.drive) act.drive(out.v, out.w);
  if (out.gripper != GripperRequest::kNone) act.gripper(out.gripper);
  if (out.start_goto) {
    const auto& g = *out.start_goto;
    act.startGoto(g.goal, g.goal_yaw_deg ? std::optional<double>(*g.goal_yaw_deg * M_PI / 180)
                                         : std::nullopt);
  }
}

}  // namespace waymark::servo
