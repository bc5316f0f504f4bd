#include "sim/simulation.h"

#include <chrono>

namespace waymark::sim {

Simulation::Simulation(World world)
    : world_(std::move(world)),
      robot_(world_),
      ceiling_(world_, world_.ceiling_camera, CameraSim::Kind::kCeiling, world_.robot.seed + 1),
      front_(world_, world_.front_camera, CameraSim::Kind::kFront, world_.robot.seed + 2) {}

void Simulation::attachRobotLink(dev::ByteStream* link) {
  arcos_ = link ? std::make_unique<ArcosServer>(robot_, *link) : nullptr;
}

void Simulation::attachLaserLink(dev::ByteStream* link) {
  scip_ =
      link ? std::make_unique<ScipServer>(world_, robot_, *link, world_.robot.seed + 3) : nullptr;
}

void Simulation::step(double dt) {
  while (dt > 1e-12) {
    const double h = std::min(dt, 0.01);
    robot_.step(h);
    t_ += h;
    dt -= h;
    if (arcos_) arcos_->poll(t_);
    if (scip_) scip_->poll(t_);
  }
}

SimFrame Simulation::renderCeiling() {
  SimFrame f = ceiling_.render(robot_.truePose(), {robot_.v(), robot_.w()}, t_);
  f.odometry = robot_.odometry();
  return f;
}

SimFrame Simulation::renderFront() {
  SimFrame f = front_.render(robot_.truePose(), {robot_.v(), robot_.w()}, t_);
  f.odometry = robot_.odometry();
  return f;
}

RealTimeRunner::RealTimeRunner(Simulation& sim, double speed, double tick_s)
    : sim_(sim), speed_(speed), tick_s_(tick_s) {}

RealTimeRunner::~RealTimeRunner() {
  stop();
}

void RealTimeRunner::start() {
  if (running_.exchange(true)) return;
  thread_ = std::thread([this] { loop(); });
}

void RealTimeRunner::stop() {
  if (!running_.exchange(false)) return;
  if (thread_.joinable()) thread_.join();
}

void RealTimeRunner::post(std::function<void(Simulation&)> fn) {
  std::lock_guard<std::mutex> lk(mu_);
  posted_.push_back(std::move(fn));
}

void RealTimeRunner::setTickHook(std::function<void(Simulation&)> fn) {
  std::lock_guard<std::mutex> lk(mu_);
  hook_ = std::move(fn);
}

void RealTimeRunner::loop() {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  const double sim0 = sim_.time();
  while (running_) {
    const double wall = std::chrono::duration<double>(clock::now() - t0).count();
    const double target = sim0 + wall * speed_;
    if (target > sim_.time()) sim_.step(target - sim_.time());
    std::vector<std::function<void(Simulation&)>> todo;
    std::function<void(Simulation&)> hook;
    {
      std::lock_guard<std::mutex> lk(mu_);
      todo.swap(posted_);
      hook = hook_;
    }
    for (auto& f : todo) f(sim_);
    if (hook) hook(sim_);
    std::this_thread::sleep_for(std::chrono::duration<double>(tick_s_));
  }
}

}  // namespace waymark::sim
