// What the remote console's test and benchmark run beside the console: a waymark-agent process
// on the simulator, a TCP relay between the console and the agent whose cable can be pulled (it
// stops forwarding and closes nothing, as a cable does), and a watcher attached to the agent
// directly (not through the relay) that sees the robot's odometry and the commands on its wire.
#pragma once

#include <QProcess>
#include <QRegularExpression>
#include <QTcpServer>
#include <QTcpSocket>
#include <QtTest>

#include <atomic>
#include <memory>
#include <mutex>
#include <vector>

#include "bus/topics.h"
#include "console/foxglove_client.h"
#include "record/ros_msgs.h"

namespace waymark {

/// waymark-agent on the simulator, on a free port of loopback.
class AgentProcess {
 public:
  ~AgentProcess() { stop(); }
  /// Starts it and waits for the line that names its port; "" on success, else why not.
  QString start(const QString& binary, const QString& token, const QStringList& extra = {}) {
    p_.setProcessChannelMode(QProcess::MergedChannels);
    p_.start(binary, QStringList{"--listen", "127.0.0.1:0", "--token", token} + extra);
    if (!p_.waitForStarted(5000)) return "the agent did not start: " + p_.errorString();
    const QRegularExpression re("serving ws://127\\.0\\.0\\.1:(\\d+)");
    for (int i = 0; i < 200 && port_ == 0; ++i) {
      p_.waitForReadyRead(100);
      out_ += QString::fromUtf8(p_.readAll());
      const auto m = re.match(out_);
      if (m.hasMatch()) port_ = m.captured(1).toUShort();
      if (p_.state() != QProcess::Running) break;
    }
    return port_ ? QString() : "the agent named no port: " + out_;
  }
  void stop() {
    if (p_.state() == QProcess::NotRunning) return;
    p_.terminate();
    if (!p_.waitForFinished(5000)) p_.kill();
  }
  quint16 port() const { return port_; }
  QString url() const { return QString("ws://127.0.0.1:%1").arg(port_); }

 private:
  QProcess p_;
  QString out_;
  quint16 port_ = 0;
};

/// Forwards every connection made to it to 127.0.0.1:`to`, on the Qt event loop. pull() stops
/// forwarding in both directions and closes nothing.
class TcpRelay : public QObject {
 public:
  explicit TcpRelay(quint16 to) : to_(to) {
    server_.listen(QHostAddress::LocalHost, 0);
    QObject::connect(&server_, &QTcpServer::newConnection, this, [this] {
      while (QTcpSocket* in = server_.nextPendingConnection()) {
        auto* out = new QTcpSocket(this);
        out->connectToHost(QHostAddress::LocalHost, to_);
        auto pipe = [this](QTcpSocket* from, QTcpSocket* to) {
          QObject::connect(from, &QTcpSocket::readyRead, this, [this, from, to] {
            if (pulled_) return;  // the bytes stay in the socket: nobody reads them
            to->write(from->readAll());
          });
        };
        pipe(in, out);
        pipe(out, in);
      }
    });
  }
  quint16 port() const { return server_.serverPort(); }
  void pull() { pulled_ = true; }

 private:
  QTcpServer server_;
  quint16 to_;
  bool pulled_ = false;
};

/// Attached to the agent directly: the odometry's speed, and each command the agent's link tap
/// saw go to the robot (its number, and the agent's wall clock, ns).
class Watcher {
 public:
  bool start(const QString& url) {
    console::FoxgloveClient::Handlers h;
    h.advertised = [this](const console::RemoteChannel& c) {
      if (c.topic == bus::kOdomTopic) odom_sub_ = client_.subscribe(c.id);
      if (c.topic == bus::kRobotLinkTopic) link_sub_ = client_.subscribe(c.id);
    };
    h.message = [this](uint32_t sub, uint64_t, const uint8_t* p, size_t n) {
      rec::Header hd;
      if (sub == odom_sub_) {
        rec::Pose2D pose;
        double v = 0, w = 0;
        if (rec::decodeOdometry(p, n, hd, pose, v, w)) {
          v_ = v;
          ++odom_;
        }
      } else if (sub == link_sub_) {
        bus::LinkBytes b;
        if (!rec::decodeLinkBytes(p, n, hd, b) || !b.to_device) return;
        // A command packet: FA FB, its length, its number (ESTOP 55, STOP 29, …).
        for (size_t i = 0; i + 3 < b.data.size(); ++i)
          if (b.data[i] == 0xFA && b.data[i + 1] == 0xFB) {
            std::lock_guard<std::mutex> lk(mu_);
            commands_.emplace_back(b.data[i + 3], hd.stamp_ns);
          }
      }
    };
    return static_cast<bool>(client_.start(url.toStdString(), "", std::move(h), 5.0));
  }
  ~Watcher() { client_.stop(); }
  double speed() const { return v_; }
  uint64_t odometry() const { return odom_; }
  static constexpr uint8_t kStop = 29, kGripper = 33, kEStop = 55;
  /// When command `number` went to the robot since `wall_ns`.
  std::vector<uint64_t> sentAfter(uint8_t number, uint64_t wall_ns) const {
    std::lock_guard<std::mutex> lk(mu_);
    std::vector<uint64_t> out;
    for (const auto& [n, t] : commands_)
      if (n == number && t >= wall_ns) out.push_back(t);
    return out;
  }

 private:
  console::FoxgloveClient client_;
  std::atomic<uint32_t> odom_sub_{0}, link_sub_{0};
  std::atomic<double> v_{0};
  std::atomic<uint64_t> odom_{0};
  mutable std::mutex mu_;
  std::vector<std::pair<uint8_t, uint64_t>> commands_;
};

}  // namespace waymark
