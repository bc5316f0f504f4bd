// What the remote console's test and benchmark run beside the console: a waymark-agent process
// on the simulator, a TCP relay between the console and the agent whose cable can be pulled (it
// stops forwarding and closes nothing, as a cable does), and a watcher attached to the agent
// directly (not through the relay) that sees the robot's odometry and the commands on its wire.
#pragma once

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>
#include <QProcess>
#include <QRegularExpression>
#include <QtTest>

#include <atomic>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "bus/topics.h"
#include "console/foxglove_client.h"
#include "console/robot_link.h"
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
  qint64 pid() const { return p_.processId(); }
  QString url() const { return QString("ws://127.0.0.1:%1").arg(port_); }
  /// What it printed since the last call (its log: why it refused or dropped a client).
  QString takeOutput() {
    const QString out = out_ + QString::fromUtf8(p_.readAll());
    out_.clear();
    return out;
  }

 private:
  QProcess p_;
  QString out_;
  quint16 port_ = 0;
};

/// A step that failed shows every side's log since the step before (the agents' output and the
/// console's log): on a loaded machine that is how one tells a slow agent from a dropped link or
/// a refused call. Call it from a test's cleanup(); it takes the logs either way.
inline void printLogsIfFailed(const std::vector<AgentProcess*>& agents,
                              const std::vector<console::LogLine>& console) {
  std::vector<QString> out;
  for (AgentProcess* a : agents) out.push_back(a->takeOutput());
  if (!QTest::currentTestFailed()) return;
  for (size_t i = 0; i < out.size(); ++i)
    for (const QString& l : out[i].split('\n', Qt::SkipEmptyParts))
      qWarning("agent %zu: %s", i + 1, qPrintable(l));
  for (const auto& l : console) qWarning("console: %s", l.text.c_str());
}

/// Forwards every connection made to it to 127.0.0.1:`to`, on a thread of its own (a cable does
/// not wait for the console's GUI thread: on a loaded machine a relay on that thread held the
/// link's bytes for seconds, and the console rightly called the link lost). pull() stops
/// forwarding in both directions and closes nothing, and plug() starts it again; drop() closes
/// every connection it carries (as a network that went away tells both ends) and goes on
/// forwarding new ones.
class TcpRelay {
 public:
  explicit TcpRelay(quint16 to) : to_(to) {
    listen_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    socklen_t len = sizeof a;
    if (::bind(listen_, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0 &&
        ::listen(listen_, 8) == 0 &&
        ::getsockname(listen_, reinterpret_cast<sockaddr*>(&a), &len) == 0)
      port_ = ntohs(a.sin_port);
    if (::pipe2(wake_, O_CLOEXEC) != 0) wake_[0] = wake_[1] = -1;
    thread_ = std::thread([this] { run(); });
  }
  ~TcpRelay() {
    stop_ = true;
    poke();
    thread_.join();
    for (int fd : {listen_, wake_[0], wake_[1]}) ::close(fd);
    for (const auto& [a, b] : pairs_) {
      ::close(a);
      ::close(b);
    }
  }
  quint16 port() const { return port_; }
  void pull() {
    pulled_ = true;
    poke();
  }
  void plug() {
    pulled_ = false;
    poke();
  }
  void drop() {
    drop_ = true;
    poke();
  }

 private:
  void poke() {
    const char c = 1;
    (void)!::write(wake_[1], &c, 1);
  }
  void run() {
    std::vector<pollfd> fds;
    while (!stop_) {
      fds.assign({{wake_[0], POLLIN, 0}, {listen_, POLLIN, 0}});
      if (!pulled_)  // once pulled, the bytes stay in the sockets: nobody reads them
        for (const auto& [a, b] : pairs_) {
          fds.push_back({a, POLLIN, 0});
          fds.push_back({b, POLLIN, 0});
        }
      if (::poll(fds.data(), fds.size(), -1) < 0) continue;
      if (fds[0].revents) {
        char buf[64];
        (void)!::read(wake_[0], buf, sizeof buf);
      }
      if (drop_.exchange(false)) {
        for (const auto& [a, b] : pairs_) {
          ::close(a);
          ::close(b);
        }
        pairs_.clear();
        continue;
      }
      if (fds[1].revents & POLLIN) accept();
      for (size_t i = 2; i < fds.size(); ++i)
        if (fds[i].revents) forward(fds[i].fd);
    }
  }
  void accept() {
    const int in = ::accept4(listen_, nullptr, nullptr, SOCK_CLOEXEC);
    if (in < 0) return;
    const int out = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    a.sin_port = htons(to_);
    if (::connect(out, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
      ::close(in);
      ::close(out);
      return;
    }
    pairs_.emplace_back(in, out);
  }
  void forward(int from) {
    for (size_t k = 0; k < pairs_.size(); ++k) {
      auto [a, b] = pairs_[k];
      if (from != a && from != b) continue;
      const int to = from == a ? b : a;
      char buf[65536];
      const ssize_t n = ::read(from, buf, sizeof buf);
      bool ok = n > 0;
      for (ssize_t done = 0; ok && done < n;) {
        const ssize_t w = ::send(to, buf + done, static_cast<size_t>(n - done), MSG_NOSIGNAL);
        ok = w > 0;
        done += w;
      }
      if (!ok) {  // one end went: so does the other, as the far end of a TCP connection would
        ::close(a);
        ::close(b);
        pairs_.erase(pairs_.begin() + static_cast<long>(k));
      }
      return;
    }
  }

  quint16 to_;
  quint16 port_ = 0;
  int listen_ = -1;
  int wake_[2] = {-1, -1};
  std::vector<std::pair<int, int>> pairs_;  // (console's end, agent's end); the relay's thread only
  std::atomic<bool> pulled_{false}, stop_{false}, drop_{false};
  std::thread thread_;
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
