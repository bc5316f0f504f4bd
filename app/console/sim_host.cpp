#include "console/sim_host.h"

#include <chrono>
#include <cmath>
#include <deque>
#include <future>
#include <thread>

#include "common/stats.h"
#include "sim/arcos_server.h"
#include "sim/scip_server.h"
#include "sim/simulation.h"
#include "sim/world.h"
#include "transport/pty_pair.h"

namespace waymark::console {

SimHost::SimHost() = default;
SimHost::~SimHost() {
  stop();
}

Status SimHost::start(const sim::World& world, double speed) {
  world_ = std::make_unique<sim::World>(world);
  sim_ = std::make_unique<sim::Simulation>(world);
  Status st;
  robot_pty_ = dev::PtyPair::create(st);
  if (!robot_pty_) return st;
  laser_pty_ = dev::PtyPair::create(st);
  if (!laser_pty_) return st;
  robot_cable_ = std::make_unique<dev::FaultyLink>(robot_pty_->master());
  sim_->attachRobotLink(robot_cable_.get());
  laser_cable_ = std::make_unique<dev::FaultyLink>(laser_pty_->master());
  sim_->attachLaserLink(laser_cable_.get());
  runner_ = std::make_unique<sim::RealTimeRunner>(*sim_, speed, 0.005);
  runner_->start();
  return Status::ok();
}

void SimHost::stop() {
  if (runner_) runner_->stop();
  runner_.reset();
}

std::string SimHost::robotPort() const {
  return robot_pty_ ? robot_pty_->slavePath() : "";
}
std::string SimHost::laserPort() const {
  return laser_pty_ ? laser_pty_->slavePath() : "";
}

GrabFn SimHost::camera(bool ceiling, const std::atomic<int>* fault_flag) {
  sim::RealTimeRunner* runner = runner_.get();
  std::atomic<int>* collisions = &collisions_;
  // One frame as the simulated camera took it: stamped on the steady clock at mid-exposure.
  struct Shot {
    cv::Mat image;
    double stamp_s = 0, exposure_ms = 0;
  };
  // The faults' memory: the frame a frozen camera repeats, the frames a late one still
  // holds back, the frame an out-of-order one delivers after its successor; and the truth
  // as of the latest render (the robot's pose now, not a late frame's).
  struct Faults {
    cv::Mat last;
    std::deque<Shot> late;
    std::optional<Shot> held;
    TruthAt newest;
  };
  auto faults = std::make_shared<Faults>();
  auto render = [runner, ceiling, collisions, faults](Shot& shot) {
    auto done = std::make_shared<std::promise<sim::SimFrame>>();
    auto fut = done->get_future();
    runner->post([done, ceiling, collisions](sim::Simulation& s) {
      *collisions = s.robot().collisions();
      done->set_value(ceiling ? s.renderCeiling() : s.renderFront());
    });
    const double t = steadySeconds();
    // A busy machine can hold the simulation thread back for a while: that makes frames late
    // (and says so), not missing. Missing is a simulator that does not render at all.
    if (fut.wait_for(std::chrono::seconds(2)) != std::future_status::ready)
      return Status(StatusCode::kIoError, "the simulator rendered no frame within 2 s");
    const sim::SimFrame f = fut.get();
    shot = {f.image, t - f.exposure_ms / 2000.0, f.exposure_ms};
    faults->newest = {shot.stamp_s, {f.true_pose.x, f.true_pose.y, f.true_pose.th}};
    return Status::ok();
  };
  return [fault_flag, render, faults](dev::CameraFrame& out, std::optional<TruthAt>& truth) {
    const int fault = *fault_flag;
    if (fault == 2) {
      std::this_thread::sleep_for(std::chrono::milliseconds(30));
      return Status(StatusCode::kIoError, "camera disconnected (simulated)");
    }
    Shot s;
    if (fault == 4 && faults->held) {
      s = *faults->held;  // out of order: the older frame, after the newer one
      faults->held.reset();
    } else {
      if (Status st = render(s); !st) return st;
      if (fault == 4) {
        faults->held = s;
        std::this_thread::sleep_for(std::chrono::milliseconds(33));
        if (Status st = render(s); !st) return st;
      }
      if (fault == 3) {
        // Late: every frame arrives kSimLateS after it was taken (the camera goes on taking
        // them at its rate meanwhile).
        faults->late.push_back(s);
        while (faults->late.front().stamp_s + kSimLateS > steadySeconds()) {
          std::this_thread::sleep_for(std::chrono::milliseconds(33));
          if (Status st = render(s); !st) return st;
          faults->late.push_back(s);
        }
        while (faults->late.size() > 1 && faults->late[1].stamp_s + kSimLateS <= steadySeconds())
          faults->late.pop_front();
        s = faults->late.front();
        faults->late.pop_front();
      } else {
        faults->late.clear();
      }
    }
    if (fault != 1 || faults->last.empty()) faults->last = s.image;
    out.image = faults->last;  // frozen: the same pixels again
    out.stamp_s = s.stamp_s;
    out.steady_stamp = true;
    out.exposure_ms = s.exposure_ms;
    truth = faults->newest;
    return Status::ok();
  };
}

namespace {

// Changes one fault of a simulated cable; false when there is no such cable.
bool editFaults(dev::FaultyLink* cable, const std::function<void(dev::LinkFaults&)>& edit) {
  if (!cable) return false;
  dev::LinkFaults f = cable->faults();
  edit(f);
  cable->setFaults(f);
  return true;
}

}  // namespace

bool SimHost::setRobotCableCut(bool cut) {
  return editFaults(robot_cable_.get(), [cut](dev::LinkFaults& f) { f.cut = cut; });
}

bool SimHost::setRobotCableNoise(double rate) {
  return editFaults(robot_cable_.get(),
                    [rate](dev::LinkFaults& f) { f.bit_error_rate = std::clamp(rate, 0.0, 1.0); });
}

bool SimHost::setLaserCableCut(bool cut) {
  return editFaults(laser_cable_.get(), [cut](dev::LinkFaults& f) { f.cut = cut; });
}

dev::LinkFaults SimHost::robotCableFaults() const {
  return robot_cable_ ? robot_cable_->faults() : dev::LinkFaults{};
}

bool SimHost::setLaserError(const std::string& status) {
  if (!runner_) return false;
  runner_->post([status](sim::Simulation& s) {
    if (s.scip()) s.scip()->setErrorStatus(status);
  });
  return true;
}

bool SimHost::rebootRobot(double boot_s) {
  if (!runner_) return false;
  runner_->post([boot_s](sim::Simulation& s) {
    if (s.arcos()) s.arcos()->reboot(s.time(), boot_s);
  });
  return true;
}

void SimHost::whenRobotAt(const loc::Pose2D& at, double timeout_s,
                          std::function<void(double t)> fn) {
  if (!runner_) return;
  // One check a tick, on the simulation thread: posted again until the robot is there.
  struct Watch {
    loc::Pose2D at;
    double until;
    std::function<void(double)> fn;
    sim::RealTimeRunner* runner;
    void operator()(sim::Simulation& s) const {
      const sim::Pose2 p = s.robot().truePose();
      const double now = steadySeconds();
      if (std::hypot(p.x - at.x, p.y - at.y) < 0.01 &&
          std::abs(std::remainder(p.th - at.yaw, 2 * M_PI)) < 1.5 * M_PI / 180)
        fn(now);
      else if (now > until)
        fn(-1);
      else
        runner->post(*this);
    }
  };
  runner_->post(Watch{at, steadySeconds() + timeout_s, std::move(fn), runner_.get()});
}

bool SimHost::kidnap(const loc::Pose2D& to) {
  if (!runner_) return false;
  runner_->post([to](sim::Simulation& sim) { sim.robot().setTruePose({to.x, to.y, to.yaw}); });
  return true;
}

}  // namespace waymark::console
