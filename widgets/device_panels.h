// The device panels: connection (ports, baud, handshake state, link statistics, a "link lost"
// banner, laser and camera status), teleop (arrow buttons, speed sliders, motor enable; held
// directions combine into one velocity), and the gripper. They show the display structs they are
// given and emit the operator's requests; the window turns those into device commands.
#pragma once

#include <QStringList>
#include <QWidget>

class QComboBox;
class QLabel;
class QLineEdit;
class QPushButton;
class QSlider;
class QToolButton;
class QCheckBox;

namespace waymark::widgets {

struct LinkDisplay {
  QString state = "disconnected";  // disconnected, syncing, connected, lost
  bool connected = false, lost = false, connecting = false;
  QString port, identity, error;
  double sip_rate_hz = 0, last_packet_age_s = -1;
  quint64 packets = 0, bad_checksum = 0, bad_length = 0, garbage_bytes = 0, commands_sent = 0;
  quint64 dropped_partials = 0;
  int baud = 0;                // the serial rate now (0: pty or TCP)
  bool estop_latched = false;  // motion refused until Motors on
  /// A robot over the network (waymark --agent): the link's line (round trip, drops, control)
  /// shown in place of the serial line's, and what the LINK LOST banner says.
  QString remote, remote_lost;
  QString model, model_warning;  // the robot model the client converts with
  QString config;                // what the robot's config packet said
  QString cameras;               // every camera: role, source, rate
  bool laser_connected = false;
  QString laser_port, laser_model, laser_error;
  double laser_rate_hz = 0;
  quint64 laser_scans = 0, laser_bad_lines = 0;
  QString camera_name, camera_error;
  double camera_fps = 0, camera_latency_ms = 0;
};

class ConnectionPanel : public QWidget {
  Q_OBJECT
 public:
  explicit ConnectionPanel(QWidget* parent = nullptr);
  void setPorts(const QStringList& ports);  // offered in the picker; typed paths also work
  void setDisplay(const LinkDisplay& d);
  void setPort(const QString& port, int baud);
  void setLaserPort(const QString& port);
  bool bannerVisible() const;
  QString bannerText() const;

 signals:
  void connectRequested(const QString& port, int baud);
  void disconnectRequested();
  void laserConnectRequested(const QString& port);
  void refreshPortsRequested();
  void camerasEditRequested();

 private:
  QComboBox* port_;
  QComboBox* baud_;
  QLineEdit* laser_port_;
  QLabel* banner_;
  QLabel* estop_banner_;
  QLabel* model_info_;
  QLabel* robot_info_;
  QLabel* laser_info_;
  QLabel* camera_info_;
};

class TeleopPanel : public QWidget {
  Q_OBJECT
 public:
  enum Dir { kForward = 0, kBack = 1, kLeft = 2, kRight = 3 };
  explicit TeleopPanel(QWidget* parent = nullptr);
  /// Buttons and keys both come here; held directions combine (forward + left = an arc).
  void setDirectionHeld(Dir d, bool held);
  void releaseAll();
  double maxSpeed() const;     // m/s
  double maxTurnRate() const;  // rad/s
  void setSpeeds(double v_mps, double w_dps);
  void setMotorsEnabled(bool on);
  void setEnabledForLink(bool connected);
  /// Whether the keys drive: the window saw the link connected (and this console may drive).
  bool drivable() const;
  /// The robot model's limits: the sliders go no further (m/s, deg/s).
  void setLimits(double max_v_mps, double max_w_dps);

 signals:
  void motionPressed(double v_mps, double w_radps);  // a (new) held velocity
  void motionReleased();                             // every direction released
  void motorsRequested(bool on);

 private:
  void recompute();
  bool held_[4] = {false, false, false, false};
  QToolButton* buttons_[4];
  QSlider* speed_;
  QSlider* turn_;
  QLabel* speed_label_;
  QLabel* turn_label_;
  QCheckBox* motors_;
  double last_v_ = 0, last_w_ = 0;
  bool moving_ = false;
};

struct GripperDisplay {
  bool present = false, open = false, closed = false, moving = false, lift_up = false,
       lift_down = false, lift_moving = false, inner_beam = false, outer_beam = false;
};

class GraspPanel : public QWidget {
  Q_OBJECT
 public:
  enum Action { kOpen, kClose, kLiftUp, kLiftDown, kStore, kDeploy, kGrasp };
  explicit GraspPanel(QWidget* parent = nullptr);
  void setDisplay(const GripperDisplay& d);
  QString stateText() const;

 signals:
  void actionRequested(int action);

 private:
  QLabel* state_;
};

}  // namespace waymark::widgets
