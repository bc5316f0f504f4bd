#include "device_panels.h"

#include <QCheckBox>
#include <QComboBox>
#include <QFormLayout>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QScrollArea>
#include <QSlider>
#include <QToolButton>
#include <QVBoxLayout>
#include <cmath>

namespace waymark::widgets {

// --- Connection ---------------------------------------------------------------------------------

ConnectionPanel::ConnectionPanel(QWidget* parent) : QWidget(parent) {
  auto* lay = new QVBoxLayout(this);
  banner_ = new QLabel;
  banner_->setAlignment(Qt::AlignCenter);
  banner_->setStyleSheet(
      "QLabel { background: #c0131b; color: white; font-weight: bold; padding: 6px; }");
  banner_->hide();
  lay->addWidget(banner_);
  estop_banner_ =
      new QLabel(tr("E-STOP LATCHED — every motion command is refused. Press \"Motors on\" "
                    "(tool bar) to re-arm the robot."));
  estop_banner_->setObjectName("estopBanner");
  estop_banner_->setAlignment(Qt::AlignCenter);
  estop_banner_->setWordWrap(true);
  estop_banner_->setStyleSheet(
      "QLabel { background: #c0131b; color: white; font-weight: bold; padding: 6px; }");
  estop_banner_->hide();
  lay->addWidget(estop_banner_);
  auto* form = new QFormLayout;
  port_ = new QComboBox;
  port_->setEditable(true);
  port_->setToolTip(tr("Serial port (libserialport enumeration), a pty path or tcp:HOST:PORT"));
  port_->setMinimumContentsLength(18);
  auto* refresh = new QToolButton;
  refresh->setText(QStringLiteral("⟳"));
  refresh->setToolTip(tr("Enumerate serial ports again"));
  auto* prow = new QHBoxLayout;
  prow->addWidget(port_, 1);
  prow->addWidget(refresh);
  form->addRow(tr("Robot port"), prow);
  baud_ = new QComboBox;
  for (int b : {9600, 19200, 38400, 57600, 115200}) baud_->addItem(QString::number(b), b);
  form->addRow(tr("Baud"), baud_);
  auto* brow = new QHBoxLayout;
  auto* connect_btn = new QPushButton(tr("Connect"));
  auto* disconnect_btn = new QPushButton(tr("Disconnect"));
  brow->addWidget(connect_btn);
  brow->addWidget(disconnect_btn);
  form->addRow(QString(), brow);
  robot_info_ = new QLabel;
  robot_info_->setWordWrap(true);
  robot_info_->setTextFormat(Qt::RichText);
  form->addRow(tr("Robot"), robot_info_);
  model_info_ = new QLabel;
  model_info_->setWordWrap(true);
  model_info_->setTextFormat(Qt::RichText);
  form->addRow(tr("Model"), model_info_);
  laser_port_ = new QLineEdit;
  laser_port_->setObjectName("laser_port");
  laser_port_->setPlaceholderText("/dev/ttyACM0");
  auto* lrow = new QHBoxLayout;
  auto* laser_btn = new QPushButton(tr("Connect"));
  lrow->addWidget(laser_port_, 1);
  lrow->addWidget(laser_btn);
  form->addRow(tr("Laser port"), lrow);
  laser_info_ = new QLabel;
  laser_info_->setWordWrap(true);
  form->addRow(tr("Laser"), laser_info_);
  camera_info_ = new QLabel;
  camera_info_->setWordWrap(true);
  auto* cameras_btn = new QPushButton(tr("Cameras…"));
  cameras_btn->setObjectName("camerasButton");
  cameras_btn->setToolTip(
      tr("The robot's upward and forward cameras: device, calibration, mount, V4L2 controls"));
  auto* crow = new QVBoxLayout;
  crow->addWidget(camera_info_);
  crow->addWidget(cameras_btn, 0, Qt::AlignLeft);
  form->addRow(tr("Cameras"), crow);
  connect(cameras_btn, &QPushButton::clicked, this, &ConnectionPanel::camerasEditRequested);
  // The details scroll under the banners, so the dock can be short on a small screen.
  auto* details = new QWidget;
  auto* dlay = new QVBoxLayout(details);
  dlay->setContentsMargins(0, 0, 0, 0);
  dlay->addLayout(form);
  dlay->addStretch(1);
  auto* scroll = new QScrollArea;
  scroll->setWidget(details);
  scroll->setWidgetResizable(true);
  scroll->setFrameShape(QFrame::NoFrame);
  scroll->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  lay->addWidget(scroll, 1);
  connect(refresh, &QToolButton::clicked, this, &ConnectionPanel::refreshPortsRequested);
  connect(connect_btn, &QPushButton::clicked, this, [this] {
    emit connectRequested(port_->currentText().trimmed(), baud_->currentData().toInt());
  });
  connect(disconnect_btn, &QPushButton::clicked, this, &ConnectionPanel::disconnectRequested);
  connect(laser_btn, &QPushButton::clicked, this,
          [this] { emit laserConnectRequested(laser_port_->text().trimmed()); });
}

void ConnectionPanel::setPorts(const QStringList& ports) {
  const QString current = port_->currentText();
  port_->clear();
  port_->addItems(ports);
  port_->setCurrentText(current);
}

void ConnectionPanel::setPort(const QString& port, int baud) {
  port_->setCurrentText(port);
  const int i = baud_->findData(baud);
  if (i >= 0) baud_->setCurrentIndex(i);
}

void ConnectionPanel::setLaserPort(const QString& port) {
  laser_port_->setText(port);
}

void ConnectionPanel::setDisplay(const LinkDisplay& d) {
  if (d.lost) {
    banner_->setText(!d.remote_lost.isEmpty()
                         ? d.remote_lost
                         : tr("LINK LOST — no SIP for %1 s on %2. The robot's watchdog stops it; "
                              "teleop is refused until you reconnect.")
                               .arg(d.last_packet_age_s, 0, 'f', 1)
                               .arg(d.port));
    banner_->setWordWrap(true);
    banner_->show();
  } else {
    banner_->hide();
  }
  estop_banner_->setVisible(d.estop_latched);
  QString m = d.model.toHtmlEscaped();
  if (!d.model_warning.isEmpty())
    m += "<br><b style='color:#b06d00'>" + d.model_warning.toHtmlEscaped() + "</b>";
  if (!d.config.isEmpty()) m += "<br>" + d.config.toHtmlEscaped();
  model_info_->setText(m);
  const QString colour = d.connected    ? "#138a36"
                         : d.lost       ? "#c0131b"
                         : d.connecting ? "#b06d00"
                                        : "#555";
  QString s = QStringLiteral("<b style='color:%1'>%2</b>")
                  .arg(colour, d.connecting ? tr("handshaking…") : d.state);
  if (!d.identity.isEmpty()) s += " — " + d.identity.toHtmlEscaped();
  if (!d.remote.isEmpty())
    s += "<br>" + d.remote.toHtmlEscaped();
  else
    s += tr("<br>SIP %1 Hz · last packet %2 · %3 packets · %4 bad checksums · %5 bad lengths · %6 "
            "stale partials · %7 garbage bytes · %8 commands sent")
             .arg(d.sip_rate_hz, 0, 'f', 1)
             .arg(d.last_packet_age_s < 0 ? tr("never")
                                          : tr("%1 s ago").arg(d.last_packet_age_s, 0, 'f', 2))
             .arg(d.packets)
             .arg(d.bad_checksum)
             .arg(d.bad_length)
             .arg(d.dropped_partials)
             .arg(d.garbage_bytes)
             .arg(d.commands_sent);
  if (d.baud > 0) s += tr(" · %1 baud").arg(d.baud);
  if (!d.error.isEmpty())
    s += "<br><span style='color:#c0131b'>" + d.error.toHtmlEscaped() + "</span>";
  robot_info_->setText(s);
  laser_info_->setText(d.laser_connected ? tr("%1 on %2 — %3 scans/s, %4 scans, %5 bad lines")
                                               .arg(d.laser_model, d.laser_port)
                                               .arg(d.laser_rate_hz, 0, 'f', 1)
                                               .arg(d.laser_scans)
                                               .arg(d.laser_bad_lines)
                                         : (d.laser_error.isEmpty()
                                                ? tr("not connected")
                                                : tr("not connected: %1").arg(d.laser_error)));
  // Every camera on its own line when the window lists them; else the one shown.
  camera_info_->setText(!d.cameras.isEmpty() ? d.cameras
                        : d.camera_error.isEmpty()
                            ? tr("%1 — %2 fps, latency %3 ms")
                                  .arg(d.camera_name)
                                  .arg(d.camera_fps, 0, 'f', 1)
                                  .arg(d.camera_latency_ms, 0, 'f', 1)
                            : tr("%1 — %2").arg(d.camera_name, d.camera_error));
}

bool ConnectionPanel::bannerVisible() const {
  return !banner_->isHidden();
}
QString ConnectionPanel::bannerText() const {
  return banner_->text();
}

// --- Teleop -------------------------------------------------------------------------------------

TeleopPanel::TeleopPanel(QWidget* parent) : QWidget(parent) {
  auto* lay = new QVBoxLayout(this);
  auto* grid = new QGridLayout;
  const char* glyph[4] = {"▲", "▼", "◀", "▶"};
  const char* tip[4] = {"Forward (↑ or W)", "Back (↓ or S)", "Turn left (← or A)",
                        "Turn right (→ or D)"};
  const int pos[4][2] = {{0, 1}, {2, 1}, {1, 0}, {1, 2}};
  for (int i = 0; i < 4; ++i) {
    auto* b = new QToolButton;
    b->setText(QString::fromUtf8(glyph[i]));
    b->setToolTip(tr(tip[i]));
    b->setMinimumSize(48, 32);
    b->setFocusPolicy(Qt::NoFocus);
    connect(b, &QToolButton::pressed, this,
            [this, i] { setDirectionHeld(static_cast<Dir>(i), true); });
    connect(b, &QToolButton::released, this,
            [this, i] { setDirectionHeld(static_cast<Dir>(i), false); });
    grid->addWidget(b, pos[i][0], pos[i][1]);
    buttons_[i] = b;
  }
  auto* hint = new QLabel(tr("hold"));
  hint->setAlignment(Qt::AlignCenter);
  grid->addWidget(hint, 1, 1);
  lay->addLayout(grid);
  auto* form = new QFormLayout;
  speed_ = new QSlider(Qt::Horizontal);
  speed_->setRange(5, 150);  // cm/s
  speed_->setValue(30);
  turn_ = new QSlider(Qt::Horizontal);
  turn_->setRange(5, 120);  // deg/s
  turn_->setValue(40);
  speed_label_ = new QLabel;
  turn_label_ = new QLabel;
  auto* srow = new QHBoxLayout;
  srow->addWidget(speed_, 1);
  srow->addWidget(speed_label_);
  auto* trow = new QHBoxLayout;
  trow->addWidget(turn_, 1);
  trow->addWidget(turn_label_);
  form->addRow(tr("Speed"), srow);
  form->addRow(tr("Turn rate"), trow);
  motors_ = new QCheckBox(tr("Motors enabled"));
  motors_->setToolTip(tr("ENABLE 1/0; enabling also re-arms the robot after an e-stop"));
  form->addRow(QString(), motors_);
  lay->addLayout(form);
  lay->addStretch(1);
  auto labels = [this] {
    speed_label_->setText(tr("%1 m/s").arg(speed_->value() / 100.0, 0, 'f', 2));
    turn_label_->setText(tr("%1 °/s").arg(turn_->value()));
    if (moving_) recompute();
  };
  labels();
  connect(speed_, &QSlider::valueChanged, this, labels);
  connect(turn_, &QSlider::valueChanged, this, labels);
  connect(motors_, &QCheckBox::clicked, this, &TeleopPanel::motorsRequested);
}

double TeleopPanel::maxSpeed() const {
  return speed_->value() / 100.0;
}
double TeleopPanel::maxTurnRate() const {
  return turn_->value() * M_PI / 180.0;
}

void TeleopPanel::setSpeeds(double v, double w_dps) {
  speed_->setValue(static_cast<int>(std::lround(v * 100)));
  turn_->setValue(static_cast<int>(std::lround(w_dps)));
}

void TeleopPanel::setMotorsEnabled(bool on) {
  if (motors_->isChecked() != on) motors_->setChecked(on);
}

void TeleopPanel::setLimits(double max_v_mps, double max_w_dps) {
  speed_->setMaximum(std::max(speed_->minimum(), static_cast<int>(std::floor(max_v_mps * 100))));
  turn_->setMaximum(std::max(turn_->minimum(), static_cast<int>(std::floor(max_w_dps))));
}

void TeleopPanel::setEnabledForLink(bool connected) {
  for (auto* b : buttons_) b->setEnabled(connected);
  motors_->setEnabled(connected);
  if (!connected) releaseAll();
}

bool TeleopPanel::drivable() const {
  return buttons_[kForward]->isEnabled();
}

void TeleopPanel::setDirectionHeld(Dir d, bool held) {
  if (held_[d] == held) return;
  if (held && !buttons_[d]->isEnabled()) return;  // no link, or view only: the keys drive nothing
  held_[d] = held;
  buttons_[d]->setDown(held);
  recompute();
}

void TeleopPanel::releaseAll() {
  for (int i = 0; i < 4; ++i) {
    held_[i] = false;
    buttons_[i]->setDown(false);
  }
  recompute();
}

void TeleopPanel::recompute() {
  const double v = (int(held_[kForward]) - int(held_[kBack])) * maxSpeed();
  const double w = (int(held_[kLeft]) - int(held_[kRight])) * maxTurnRate();
  const bool any = held_[0] || held_[1] || held_[2] || held_[3];
  if (!any) {
    if (moving_) {
      moving_ = false;
      emit motionReleased();
    }
    return;
  }
  if (moving_ && v == last_v_ && w == last_w_) return;
  moving_ = true;
  last_v_ = v;
  last_w_ = w;
  emit motionPressed(v, w);
}

// --- Grasp --------------------------------------------------------------------------------------

GraspPanel::GraspPanel(QWidget* parent) : QWidget(parent) {
  auto* lay = new QVBoxLayout(this);
  auto* grid = new QGridLayout;
  const std::pair<Action, const char*> buttons[] = {{kOpen, "Open"},      {kClose, "Close"},
                                                    {kLiftUp, "Lift up"}, {kLiftDown, "Lift down"},
                                                    {kStore, "Store"},    {kDeploy, "Deploy"}};
  int k = 0;
  for (const auto& [a, name] : buttons) {
    auto* b = new QPushButton(tr(name));
    connect(b, &QPushButton::clicked, this, [this, a = a] { emit actionRequested(a); });
    grid->addWidget(b, k / 2, k % 2);
    ++k;
  }
  auto* grasp = new QPushButton(tr("Grasp (close, then lift)"));
  grasp->setStyleSheet("font-weight: bold");
  connect(grasp, &QPushButton::clicked, this, [this] { emit actionRequested(kGrasp); });
  lay->addLayout(grid);
  lay->addWidget(grasp);
  state_ = new QLabel(tr("no gripper reported"));
  state_->setWordWrap(true);
  lay->addWidget(state_);
  lay->addStretch(1);
}

void GraspPanel::setDisplay(const GripperDisplay& d) {
  if (!d.present) {
    state_->setText(tr("no gripper reported by the robot"));
    return;
  }
  auto yes = [](bool b) { return b ? QStringLiteral("●") : QStringLiteral("○"); };
  state_->setText(tr("paddles: %1 · lift: %2\nbreak beams: inner %3  outer %4")
                      .arg(d.moving   ? tr("moving")
                           : d.closed ? tr("closed")
                           : d.open   ? tr("open")
                                      : tr("between"))
                      .arg(d.lift_moving ? tr("moving")
                           : d.lift_up   ? tr("up")
                           : d.lift_down ? tr("down")
                                         : tr("between"))
                      .arg(yes(d.inner_beam), yes(d.outer_beam)));
}

QString GraspPanel::stateText() const {
  return state_->text();
}

}  // namespace waymark::widgets
