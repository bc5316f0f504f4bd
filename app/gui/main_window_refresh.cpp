// The window's refresh: the services' views from the bus into the panels (camera, devices, map,
// mission, log), every 30 ms on the GUI thread; only what changed is redrawn.
#include <cmath>

#include <QAction>
#include <QDateTime>
#include <QLabel>
#include <QPlainTextEdit>
#include <QSignalBlocker>
#include <QToolButton>
#include <QVBoxLayout>

#include "arcos/messages.h"
#include "camera_view.h"
#include "decoded_panel.h"
#include "device_panels.h"
#include "fleet_panel.h"
#include "gui/estop_keys.h"
#include "gui/main_window.h"
#include "gui/state_banner.h"
#include "map_view.h"
#include "mission_panel.h"
#include "threshold_panel.h"
#include "warped_grid_view.h"

namespace waymark::gui {

namespace {
QString q(const std::string& s) {
  return QString::fromStdString(s);
}

/// The robot link's panel, from the robot's snapshot.
widgets::LinkDisplay linkDisplay(const console::RobotSnapshot& r) {
  widgets::LinkDisplay d;
  using dev::arcos::LinkState;
  d.state = dev::arcos::linkStateName(r.link);
  d.connected = r.link == LinkState::kConnected;
  d.lost = r.link == LinkState::kLost;
  d.connecting = r.connecting;
  d.port = q(r.port);
  d.identity = q(r.identity);
  d.error = q(r.error);
  d.sip_rate_hz = r.stats.sip_rate_hz;
  d.last_packet_age_s = r.stats.last_sip_age_s;
  d.packets = r.stats.packets;
  d.bad_checksum = r.stats.bad_checksum;
  d.bad_length = r.stats.bad_length;
  d.garbage_bytes = r.stats.garbage_bytes;
  d.commands_sent = r.commands_sent;
  d.dropped_partials = r.stats.dropped_partials;
  d.baud = r.stats.baud;
  d.estop_latched = r.estop_latched;
  return d;
}

/// Each camera's line: its name, calibration, rate or state, and what is wrong with it.
QString camerasLine(const std::vector<console::CameraStatus>& cameras) {
  QString out;
  for (const auto& cs : cameras)
    out +=
        (out.isEmpty() ? "" : "\n") +
        MainWindow::tr("%1 · %2 · %3%4")
            .arg(q(cs.name),
                 cs.calibrated ? MainWindow::tr("calibrated") : MainWindow::tr("no calibration"))
            .arg(cs.frozen
                     ? MainWindow::tr("FROZEN (the same frame repeats; its codes are not trusted)")
                 : cs.idle      ? MainWindow::tr("idle until shown, recorded or a mission runs")
                 : cs.width > 0 ? MainWindow::tr("%1x%2 at %3 fps")
                                      .arg(cs.width)
                                      .arg(cs.height)
                                      .arg(cs.fps, 0, 'f', 1)
                                : MainWindow::tr("%1 fps").arg(cs.fps, 0, 'f', 1))
            .arg(cs.error.empty() ? QString() : " — " + q(cs.error)) +
        (cs.late_ms > cs.kLateMs ? MainWindow::tr(" · LATE: frames arrive %1 ms after capture")
                                       .arg(cs.late_ms, 0, 'f', 0)
                                 : QString()) +
        (cs.out_of_order
             ? MainWindow::tr(" · %1 out of order (not used for the pose)").arg(cs.out_of_order)
             : QString()) +
        (cs.refused.empty() ? QString() : MainWindow::tr(" · refused: %1").arg(q(cs.refused)));
  return out;
}
}  // namespace

void MainWindow::takeViews() {
  bus::Message m;
  while (view_sub_ && view_sub_->wait(m, 0)) views_[m.topic] = std::move(m);
}

void MainWindow::refreshCamera() {
  const auto& s = view<console::CameraSnapshot>(console::kCameraViewTopic);
  const qint64 now = clock_.elapsed();
  if (s.seq == 0 || s.seq == last_camera_seq_) {
    // A paused replay shows the frame it stopped at: no new one is due, and none is missing.
    const bool due = !c_.replaying() || c_.replay().player.playing;
    if (last_frame_ms_ >= 0) camera_view_->setFrameAge(due ? (now - last_frame_ms_) / 1000.0 : 0);
    if (!due) last_frame_ms_ = now;
    return;
  }
  last_camera_seq_ = s.seq;
  last_frame_ms_ = now;
  camera_view_->setFrameAge(0);
  ++ui_stats_.frames_shown;
  shown_times_.push_back(now);
  while (!shown_times_.empty() && shown_times_.front() < now - 1000) shown_times_.pop_front();
  ui_stats_.frames_shown_per_s =
      shown_times_.size() > 1 ? (shown_times_.size() - 1) * 1000.0 /
                                    std::max<qint64>(1, shown_times_.back() - shown_times_.front())
                              : 0;
  camera_view_->setFrame(s.image, s.gray, s.trace);
  if (s.marker && s.marker->found) {
    widgets::MarkerOverlay o{s.marker->box, s.marker->centroid, s.marker->inner, s.marker->contour,
                             s.marker->mask};
    camera_view_->setMarker(o);
  } else {
    std::optional<widgets::MarkerOverlay> none;
    if (s.marker)
      none = widgets::MarkerOverlay{{}, {}, {}, {}, s.marker->mask};  // the mask view still shows
    camera_view_->setMarker(none && !none->mask.empty() ? none : std::nullopt);
  }
  if (!s.trace) return;
  const vision::PipelineTrace& t = *s.trace;
  if (!t.passes.empty())
    threshold_->setBinarization(t.passes.front().binarize, t.passes.front().method, t.pass_scale);
  decoded_->setTrace(t, s.pipeline_ms);
  // The warped grid: the first decoded code, else the most promising attempt.
  const vision::CodeTrace* best = t.decodedCode(0);
  for (const auto& p : t.passes)
    for (const auto& ct : p.codes)
      if (!best && ct.sampling.bits.dim() >= 21) best = &ct;
  if (best || t.passes.empty() || t.passes.front().postures.codes.empty()) warped_->setCode(best);
}

void MainWindow::refreshDevices() {
  const auto& r = view<console::RobotSnapshot>(console::kRobotViewTopic);
  const auto& l = view<console::LaserSnapshot>(console::kLaserViewTopic);
  const auto& cam = view<console::CameraSnapshot>(console::kCameraViewTopic);
  widgets::LinkDisplay d = linkDisplay(r);
  QString remote_line;
  const console::RemoteStatus rs =
      c_.remote() ? c_.drive().remoteStatus() : console::RemoteStatus{};
  if (c_.remote()) {
    remote_line =
        tr("%1 · RTT %2 · %3 frames, %4 dropped · %5 msg/s")
            .arg(q(rs.url), rs.rtt_ms < 0 ? tr("—") : tr("%1 ms").arg(rs.rtt_ms, 0, 'f', 1))
            .arg(rs.frames)
            .arg(rs.frames_dropped)
            .arg(rs.message_rate, 0, 'f', 0);
    if (!rs.control.empty()) remote_line += tr(" · control: %1").arg(q(rs.control));
    d.remote = tr("over the network: ") + remote_line +
               (d.commands_sent ? tr(" · %1 commands sent").arg(d.commands_sent) : "");
    d.remote_lost = tr("LINK LOST — the robot at %1 is not answering (%2). Its deadman stopped it "
                       "within 300 ms of the "
                       "last teleop; the console tries again every second.")
                        .arg(q(rs.url), q(rs.error));
  }
  if (!r.identity.empty() && !c_.remote()) {
    const dev::arcos::RobotModel& mo = r.model;
    d.model = QString::fromStdString(dev::arcos::describeRobotModel(mo));
    d.model_warning = q(r.model_warning);
    if (r.config)
      d.config =
          tr("config packet: %1 %2 #%3 · max %4 mm/s %5 °/s · accel %6 mm/s² · watchdog %7 ms")
              .arg(q(r.config->type), q(r.config->subtype), q(r.config->serial))
              .arg(r.config->transvel_max)
              .arg(r.config->rotvel_max)
              .arg(r.config->trans_accel)
              .arg(r.config->watchdog_ms);
    if (!r.baud_note.empty()) d.config += (d.config.isEmpty() ? "" : " · ") + q(r.baud_note);
    teleop_->setLimits(mo.max_vel_mmps / 1000, mo.max_rvel_dps);
  }
  d.cameras = camerasLine(c_.cameras().cameraStatus());
  d.laser_connected = l.connected;
  d.laser_port = q(l.port);
  d.laser_model = q(l.model);
  d.laser_error = q(l.error);
  d.laser_rate_hz = l.rate_hz;
  d.laser_scans = l.scans;
  d.laser_bad_lines = l.bad_lines;
  if (c_.remote()) {  // the robot's scans over the network
    d.laser_connected = rs.scans > 0 && rs.scan_rate > 0;
    d.laser_model = tr("the robot's laser");
    d.laser_port = tr("the network");
    d.laser_rate_hz = rs.scan_rate;
    d.laser_scans = rs.scans;
    d.laser_error = rs.open ? tr("no scans from the robot") : tr("the robot is not connected");
  }
  d.camera_name = q(cam.camera);
  d.camera_error = q(cam.error);
  d.camera_fps = cam.fps;
  d.camera_latency_ms = cam.latency_ms;
  connection_->setDisplay(d);
  const bool view_only = refreshBanner(r.estop_latched, d.lost, rs);
  teleop_->setEnabledForLink(d.connected && !view_only);
  // After an E-STOP the box is unticked, whatever the motors' flag says: Motors on re-arms.
  if (d.connected) teleop_->setMotorsEnabled(r.state.motors_enabled && !r.estop_latched);
  const dev::arcos::GripperStatus gs = dev::arcos::gripperStatus(r.state);
  widgets::GripperDisplay g{gs.present,   gs.open,        gs.closed,     gs.moving,    gs.lift_up,
                            gs.lift_down, gs.lift_moving, gs.inner_beam, gs.outer_beam};
  grasp_->setDisplay(g);
  QString link = d.lost        ? tr("<b style='color:#c0131b'>LINK LOST</b>")
                 : d.connected ? tr("<b style='color:#138a36'>robot connected</b>")
                               : tr("robot %1").arg(d.state);
  if (r.state.estop_pressed || r.estop_latched)
    link += tr(" · <b style='color:#c0131b'>E-STOP</b>");
  if (r.estop_latched != estop_latched_shown_) styleEstop(r.estop_latched);
  if (!remote_line.isEmpty()) link += " · " + remote_line.toHtmlEscaped();
  status_link_->setText(link);
  double stall10 = 0;
  for (const auto& st : recent_stalls_) stall10 = std::max(stall10, st.second);
  status_rate_->setText(
      tr("camera %1 fps · pipeline %2 ms · latency %3 ms · shown %4 fps · UI stall ≤ %5 ms (10 s)")
          .arg(cam.fps, 0, 'f', 1)
          .arg(cam.pipeline_ms, 0, 'f', 2)
          .arg(cam.latency_ms, 0, 'f', 1)
          .arg(ui_stats_.frames_shown_per_s, 0, 'f', 1)
          .arg(stall10, 0, 'f', 0));
}

void MainWindow::refreshMap() {
  // 5 Hz, as the controller publishes it: the map moves slowly, software GL is dear.
  const auto it = views_.find(console::kMapViewTopic);
  if (it == views_.end() || it->second.stamp_ns == last_map_stamp_) return;
  last_map_stamp_ = it->second.stamp_ns;
  const auto& m = view<widgets::MapScene>(console::kMapViewTopic);
  map_->setScene(m);
  if (orbit_map_) orbit_map_->setScene(m);
  const double sx = std::sqrt(std::max(0.0, m.covariance(0, 0))) * 100,
               sy = std::sqrt(std::max(0.0, m.covariance(1, 1))) * 100;
  status_pose_->setText(m.pose_valid
                            ? tr("pose x %1 m  y %2 m  θ %3°  (σ %4 × %5 cm)")
                                  .arg(m.pose.x, 0, 'f', 3)
                                  .arg(m.pose.y, 0, 'f', 3)
                                  .arg(m.pose.yaw * 180 / M_PI, 0, 'f', 1)
                                  .arg(sx, 0, 'f', 2)
                                  .arg(sy, 0, 'f', 2)
                            : tr("pose: odometry only (no ceiling code seen yet)  x %1  y %2")
                                  .arg(m.pose.x, 0, 'f', 3)
                                  .arg(m.pose.y, 0, 'f', 3));
}

void MainWindow::mapClicked(double x, double y) {
  if (vda_fleet_ && vda_fleet_->orderByClicks()) {  // a node of the fleet's next order
    addFleetNode(x, y);                             // main_window_fleet.cpp
    return;
  }
  c_.drive().setGoal({x, y});
}

QWidget* MainWindow::openOrbitMap() {
  if (!orbit_window_) {
    // A window of its own: its OpenGL surface stays out of the main window's (see buildDocks).
    auto* w = new QWidget(this, Qt::Window);
    w->setObjectName("window_orbit_map");
    w->setWindowTitle(tr("Waymark — 3D map"));
    w->setAttribute(Qt::WA_DeleteOnClose);
    auto* lay = new QVBoxLayout(w);
    lay->setContentsMargins(0, 0, 0, 0);
    orbit_map_ = widgets::createMapView(w);
    lay->addWidget(orbit_map_);
    connect(orbit_map_, &widgets::MapView::goalRequested, this, &MainWindow::mapClicked);
    connect(w, &QObject::destroyed, this, [this] {
      orbit_map_ = nullptr;
      const QSignalBlocker block(orbit_action_);
      orbit_action_->setChecked(false);
    });
    // Over the middle of the console, as its dialogs open: the menu bar and its E-STOP stay
    // in sight.
    w->resize(std::min(900, width() * 2 / 3), std::min(700, height() * 2 / 3));
    w->move(geometry().center() - QPoint(w->width() / 2, w->height() / 2));
    orbit_window_ = w;
    const auto it = views_.find(console::kMapViewTopic);
    if (it != views_.end()) orbit_map_->setScene(view<widgets::MapScene>(console::kMapViewTopic));
    orbit_map_->setOrbit3D(true);
  }
  {
    const QSignalBlocker block(orbit_action_);
    orbit_action_->setChecked(true);
  }
  orbit_window_->show();
  orbit_window_->raise();
  return orbit_window_;
}

// The log: the lines from before the window (once), then the bus's /rosout.
void MainWindow::refreshLog() {
  auto show = [this](bool error, bool warning, const std::string& text) {
    const QString t = QDateTime::currentDateTime().toString("hh:mm:ss ");
    const QString colour = error ? "#c0131b" : warning ? "#b06d00" : "#222";
    log_->appendHtml(QStringLiteral("<span style='color:%1'>%2%3</span>")
                         .arg(colour, t, q(text).toHtmlEscaped()));
  };
  if (log_seq_ == 0) {
    for (const auto& l : c_.takeLog()) {
      show(l.level == console::LogLine::kError, l.level == console::LogLine::kWarning, l.text);
      log_seq_ = std::max(log_seq_, l.seq);
    }
    if (log_seq_ == 0)
      log_seq_ = 1;  // nothing before: the bus's lines all count (from 1)
    else
      ++log_seq_;  // the next line to show
  }
  bus::Message m;
  while (log_sub_ && log_sub_->wait(m, 0)) {
    const auto* l = m.as<bus::LogLine>();
    if (!l || l->seq < log_seq_) continue;  // already shown from the history
    log_seq_ = l->seq + 1;
    show(l->level >= bus::LogLine::kError, l->level == bus::LogLine::kWarn, l->text);
  }
}

void MainWindow::refreshMission() {
  const auto& m = view<console::MissionSnapshot>(console::kMissionViewTopic);
  widgets::MissionDisplay d;
  d.state = servo::missionStateName(m.state) +
            QString(m.paused && m.active ? tr(" (paused)") : QString());
  d.active = m.active;
  d.failed = m.state == servo::MissionState::kFailed;
  d.done = m.state == servo::MissionState::kDone;
  d.controller = q(m.controller);
  d.reason = q(m.reason);
  d.read_text = q(m.read_text);
  d.action = q(m.action);
  d.time_to_align_s = m.time_to_align_s;
  d.last_v = m.last_v;
  d.last_w = m.last_w;
  for (const auto& e : m.history)
    d.history << QString("%1 s  %2%3")
                     .arg(e.t, 6, 'f', 1)
                     .arg(servo::missionStateName(e.state))
                     .arg(e.what.empty() ? QString() : ": " + q(e.what));
  mission_->setDisplay(d);
}

// The Record button's state, the banner's RECORDING segment and the status bar's recording line:
// the file, its time, size and rate and the free disk, or why it stopped (a full disk stops the
// recording; the console goes on).
void MainWindow::refreshRecording() {
  const rec::RecorderStats r = c_.recorder().recording();
  const QString file = QString::fromStdString(r.path).section('/', -1);
  if (!r.active) banner_->set(StateBanner::State::kRecording, {});
  if (r.active) record_seen_active_ = true;
  if (!r.error.empty()) {
    // A recording that stopped on its own (a full disk) is said here; one that could not start
    // was said by the recorder's service already.
    if (record_seen_active_ && QString::fromStdString(r.error) != last_record_error_) {
      last_record_error_ = QString::fromStdString(r.error);
      c_.log(console::LogLine::kError, r.error);
    }
    record_seen_active_ = false;
    status_rec_->setText(tr("REC stopped: %1").arg(QString::fromStdString(r.error)));
    status_rec_->setStyleSheet("color: #d0021b; font-weight: bold;");
    if (record_action_->isChecked()) {
      const QSignalBlocker block(record_action_);
      record_action_->setChecked(false);
    }
    return;
  }
  if (!r.active) {
    status_rec_->setText(r.path.empty()
                             ? QString()
                             : tr("recorded %1 (%2 MB)").arg(file).arg(r.bytes / 1e6, 0, 'f', 1));
    status_rec_->setStyleSheet({});
    return;
  }
  // The disk: what is free and, at the current rate, how long until the recorder stops itself.
  const QString disk = !r.free_known        ? QString()
                       : r.seconds_left < 0 ? tr(" · %1 GB free").arg(r.free_bytes / 1e9, 0, 'f', 1)
                                            : tr(" · %1 GB free, %2 min left")
                                                  .arg(r.free_bytes / 1e9, 0, 'f', 1)
                                                  .arg(r.seconds_left / 60, 0, 'f', 0);
  const int s = static_cast<int>(r.seconds);
  const QString figures = tr("%1:%2 · %3 MB · %4 MB/min · %5 dropped%6")
                              .arg(s / 60)
                              .arg(s % 60, 2, 10, QChar('0'))
                              .arg(r.bytes / 1e6, 0, 'f', 1)
                              .arg(r.mb_per_s * 60, 0, 'f', 0)
                              .arg(r.dropped)
                              .arg(disk);
  status_rec_->setText(tr("● REC %1 · %2").arg(file, figures));
  status_rec_->setStyleSheet("color: #d0021b;");
  banner_->set(StateBanner::State::kRecording, tr("● RECORDING %1").arg(figures));
}

double UiStats::stallPercentile(double p) const {
  uint64_t n = 0;
  for (uint32_t c : stall_bins) n += c;
  if (n == 0) return 0;
  const double want = p / 100 * double(n);
  uint64_t seen = 0;
  for (size_t i = 0; i < stall_bins.size(); ++i) {
    seen += stall_bins[i];
    if (double(seen) >= want) return double(i);
  }
  return double(stall_bins.size() - 1);
}

void MainWindow::resetUiStats() {
  ui_stats_ = {};
  shown_times_.clear();
  last_tick_ms_ = -1;
}

void MainWindow::refresh() {
  const qint64 start = clock_.elapsed();
  if (last_tick_ms_ >= 0) {
    const double late = double(start - last_tick_ms_ - kRefreshMs);
    ui_stats_.max_stall_ms = std::max(ui_stats_.max_stall_ms, late);
    ++ui_stats_.stall_bins[size_t(std::clamp(late, 0.0, double(ui_stats_.stall_bins.size() - 1)))];
    if (late > 0) recent_stalls_.push_back({start, late});
    while (!recent_stalls_.empty() && recent_stalls_.front().first < start - 10000)
      recent_stalls_.pop_front();
    if (tick_observer_) tick_observer_(std::max(0.0, late));
  }
  last_tick_ms_ = start;
  ++ui_stats_.ticks;
  if (estop_keys_ && estop_button_) {
    // Where the E-STOP button is, for the watcher's thread (device pixels in this window).
    const double r = devicePixelRatioF();
    const QRect b(estop_button_->mapTo(this, QPoint(0, 0)), estop_button_->size());
    const bool shown = estop_button_->isVisible();
    estop_keys_->setButton(winId(), int(b.x() * r), int(b.y() * r), shown ? int(b.width() * r) : 0,
                           int(b.height() * r));
  }
  takeViews();
  auto part = [&](double& worst, auto fn) {
    const qint64 t0 = clock_.elapsed();
    (this->*fn)();
    worst = std::max(worst, double(clock_.elapsed() - t0));
  };
  part(ui_stats_.max_camera_ms, &MainWindow::refreshCamera);
  part(ui_stats_.max_devices_ms, &MainWindow::refreshDevices);
  part(ui_stats_.max_map_ms, &MainWindow::refreshMap);
  ui_stats_.max_map_ms = std::max(ui_stats_.max_map_ms, map_->takeMaxPaintMs());
  refreshMission();
  refreshFleet();
  refreshVdaFleet();
  refreshSurvey();
  refreshRecording();
  refreshReplay();
  refreshLog();
  ui_stats_.max_refresh_ms = std::max(ui_stats_.max_refresh_ms, double(clock_.elapsed() - start));
}

QString MainWindow::statusText() const {
  return status_link_->text() + " | " + status_pose_->text() + " | " + status_rate_->text();
}

}  // namespace waymark::gui
