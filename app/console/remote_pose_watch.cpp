// The fleet's watch on a robot the console does not drive (remote_link.h): its pose for the map,
// and its E-STOP, on a connection of its own that is tried again every second while it is down.
#include "bus/topics.h"
#include "common/stats.h"
#include "console/remote_link.h"
#include "record/ros_msgs.h"

namespace waymark::console {

void RemotePoseWatch::start() {
  loop_.start(
      [this] {
        std::shared_ptr<FoxgloveClient> old;
        {
          std::lock_guard<std::mutex> lk(mu_);
          if ((client_ && client_->open()) || steadySeconds() - tried_at_ < RemoteLink::kRetryS)
            return;
          tried_at_ = steadySeconds();
          old = std::move(client_);
        }
        if (old) old->stop();  // not under mu_: its handlers take it
        std::lock_guard<std::mutex> lk(mu_);
        connect();
      },
      100);
}

void RemotePoseWatch::stop() {
  loop_.stop();
  std::shared_ptr<FoxgloveClient> c;
  {
    std::lock_guard<std::mutex> lk(mu_);
    c = std::move(client_);
  }
  if (c) c->stop();
}

void RemotePoseWatch::connect() {  // with mu_ held
  auto c = std::make_shared<FoxgloveClient>();
  FoxgloveClient::Handlers h;
  h.advertised = [this, raw = c.get()](const RemoteChannel& ch) {
    if (ch.topic != bus::kPoseTopic ||
        ch.schema_name != "geometry_msgs/msg/PoseWithCovarianceStamped")
      return;
    const uint32_t sub = raw->subscribe(ch.id);
    std::lock_guard<std::mutex> lk(mu_);
    sub_ = sub;
  };
  h.message = [this](uint32_t sub, uint64_t, const uint8_t* p, size_t n) {
    rec::Header hd;
    rec::Pose2D pose;
    if (!rec::decodePose(p, n, true, hd, pose)) return;
    std::lock_guard<std::mutex> lk(mu_);
    if (sub != sub_) return;
    pose_ = {pose.x, pose.y, pose.yaw};
    pose_at_ = steadySeconds();
    have_ = true;
  };
  h.opened = [this, raw = c.get()] {
    const uint32_t estop = raw->advertise(bus::kEstop.name, "cdr", bus::kEstop.ros_type, "");
    std::lock_guard<std::mutex> lk(mu_);
    estop_channel_ = estop;
  };
  client_ = c;
  sub_ = estop_channel_ = 0;
  // One that cannot start (a URL or TLS files it cannot use) is tried again with the others; the
  // reason goes with the E-STOP's refusal.
  const Status st = c->start(url_, token_, std::move(h), RemoteLink::kSilenceS, tls_);
  error_ = st ? std::string() : st.text();
}

Status RemotePoseWatch::estop() {
  latched_ = true;
  std::shared_ptr<FoxgloveClient> c;
  uint32_t estop = 0;
  std::string error;
  {
    std::lock_guard<std::mutex> lk(mu_);
    c = client_;
    estop = estop_channel_;
    error = error_;
  }
  if (!c || !c->open() || !estop)
    return {StatusCode::kIoError, "the robot at " + url_ + " is not connected" +
                                      (error.empty() ? "" : " (" + error + ")") +
                                      "; its deadman stops it"};
  c->publish(estop, rec::encodeEmpty());
  return Status::ok();
}

bool RemotePoseWatch::pose(loc::Pose2D& out, bool& live) const {
  std::lock_guard<std::mutex> lk(mu_);
  out = pose_;
  live = steadySeconds() - pose_at_ < 1.0;
  return have_;
}

}  // namespace waymark::console
