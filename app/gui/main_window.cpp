#include "gui/main_window.h"

#include "gui/console_windows.h"
#include "gui/state_banner.h"

#include "common/stats.h"

#include <algorithm>
#include <cmath>

#include <QAbstractSpinBox>
#include <QAction>
#include <QApplication>
#include <QCloseEvent>
#include <QComboBox>
#include <QDateTime>
#include <QDir>
#include <QDockWidget>
#include <QHBoxLayout>
#include <QKeyEvent>
#include <QLabel>
#include <QLineEdit>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>
#include <QMouseEvent>
#include <QPlainTextEdit>
#include <QScrollArea>
#include <QSettings>
#include <QSignalBlocker>
#include <QStatusBar>
#include <QTabBar>
#include <QTextEdit>
#include <QToolBar>
#include <QToolButton>
#include <QVBoxLayout>

#include "arcos/messages.h"
#include "calibration_panel.h"
#include "camera_settings_dialog.h"
#include "camera_view.h"
#include "decoded_panel.h"
#include "device_panels.h"
#include "fleet_panel.h"
#include "map_view.h"
#include "mission_panel.h"
#include "param_form.h"
#include "sim/chessboard_sim.h"
#include "threshold_panel.h"
#include "transport/byte_stream.h"
#include "tuning_panel.h"
#include "warped_grid_view.h"

namespace waymark::gui {

namespace {

QString q(const std::string& s) {
  return QString::fromStdString(s);
}

}  // namespace

MainWindow::MainWindow(console::ConsoleController& controller, QWidget* parent)
    : QMainWindow(parent), c_(controller) {
  setWindowTitle(c_.simulated() ? tr("Waymark — simulator") : tr("Waymark"));
  setWindowIcon(QIcon(":/waymark.svg"));
  // The log follows the bus's /rosout; what was logged before the window existed comes first.
  log_sub_ = c_.messageBus().subscribe({bus::kLogTopic}, 64);
  // The panels follow the services' views on the bus.
  view_sub_ = c_.messageBus().subscribe({console::kViewPrefix}, 8);
  buildUi();
  buildReplay();
  restoreSettings();
  qApp->installEventFilter(this);
  clock_.start();
  connect(&timer_, &QTimer::timeout, this, &MainWindow::refresh);
  timer_.start(kRefreshMs);
  // On X, the E-STOP keys are read on a thread of their own, so that a press never waits behind
  // the window's drawing.
  if (QGuiApplication::platformName() == "xcb") {
    auto watcher =
        std::make_unique<EstopKeyWatcher>([this](EstopKeyWatcher::Source) { c_.drive().estop(); });
    std::string why;
    if (watcher->start(&why)) {
      estop_keys_ = std::move(watcher);
      c_.log(console::LogLine::kInfo,
             "E-STOP keys (Esc, Space) and button read from the X server on their own thread");
    } else {
      c_.log(console::LogLine::kWarning, "E-STOP keys go through the window only: " + why);
    }
    connect(qApp, &QApplication::focusChanged, this, [this](QWidget*, QWidget* now) {
      if (estop_keys_) estop_keys_->setTyping(takesText(now));
    });
    // The keys stop from every window of the console (a dialog, a chooser, a menu, a floating
    // dock), not only from the main window: the watcher listens while any of them is active.
    auto active = [this](Qt::ApplicationState s) {
      if (estop_keys_) estop_keys_->setActive(s == Qt::ApplicationActive);
    };
    connect(qApp, &QGuiApplication::applicationStateChanged, this, active);
    active(QGuiApplication::applicationState());
  }
}

MainWindow::~MainWindow() {
  c_.messageBus().unsubscribe(log_sub_);
  c_.messageBus().unsubscribe(view_sub_);
  estop_keys_.reset();
  qApp->removeEventFilter(this);
  delete orbit_window_.data();  // while the members its closing touches are still here
}

QDockWidget* MainWindow::addDock(const QString& title, const QString& name, QWidget* w,
                                 Qt::DockWidgetArea area, DockContent content) {
  auto* d = new QDockWidget(title, this);
  d->setObjectName(name);
  if (content == DockContent::kPanel) {
    // A panel scrolls inside its dock: a banner shown or a longer text changes the panel's
    // size hint, and without the scroll area that re-lays out the whole window (and resizes and
    // redraws the map view, which under software GL stalls the UI thread for 100-250 ms).
    auto* scroll = new QScrollArea;
    scroll->setObjectName(name + "_scroll");
    scroll->setWidget(w);
    scroll->setWidgetResizable(true);
    scroll->setFrameShape(QFrame::NoFrame);
    // The dock is as wide as the panel needs, and starts as tall as the layout's share allows
    // (the panel's size hint); what it lacks in height, or later grows by, scrolls. Its minimum
    // height is capped (kMinPanelHeight) so that the docks of one column fit a 768-px screen.
    scroll->setMinimumSize(w->minimumSizeHint().width(),
                           std::min(w->minimumSizeHint().height(), kMinPanelHeight));
    d->setWidget(scroll);
  } else {
    d->setWidget(w);
  }
  addDockWidget(area, d);
  return d;
}

void MainWindow::buildUi() {
  // Panel by panel, in the order the window is laid out; the wiring last, once every panel exists.
  buildTopBar();
  buildCameraView();
  buildDocks();
  buildToolBar();
  buildMenus();  // after the docks: the View menu lists them
  buildStatusBar();
  connectSettingsPanels();
  connectDrivePanels();
  connectCalibration();
  tuning_->setParams(c_.tuning().params());
  threshold_->setParams(c_.tuning().params().binarize);
  camera_view_->setFocus();
  QString orbit_backend;
  widgets::openGlUsable(&orbit_backend);
  c_.log(console::LogLine::kInfo,
         std::string("map view: QPainter, top-down; the 3D map (a window of its own): ") +
             (orbit_backend.startsWith("OpenGL") ? "VTK, " : "QPainter fallback, ") +
             orbit_backend.toStdString());
}

// The menu bar and the state banner.
void MainWindow::buildTopBar() {
  // The top of the window: the menu bar (the E-STOP in its corner), then the state banner,
  // across the whole window and outside every dock. (QMainWindow::menuBar() would replace
  // this with a bare bar: the window uses menu_bar_.)
  auto* top = new QWidget;
  auto* tl = new QVBoxLayout(top);
  tl->setContentsMargins(0, 0, 0, 0);
  tl->setSpacing(0);
  menu_bar_ = new QMenuBar(top);
  tl->addWidget(menu_bar_);
  banner_ = new StateBanner(top);
  tl->addWidget(banner_);
  setMenuWidget(top);
}

// The camera view in the centre, with its camera, view and overlay pickers.
void MainWindow::buildCameraView() {
  // Centre: the camera.
  auto* centre = new QWidget;
  auto* cl = new QVBoxLayout(centre);
  cl->setContentsMargins(2, 2, 2, 2);
  auto* bar = new QHBoxLayout;
  camera_combo_ = new QComboBox;
  camera_combo_->setObjectName("camera_combo");
  for (const auto& n : c_.cameras().cameraNames()) camera_combo_->addItem(q(n));
  mode_combo_ = new QComboBox;
  mode_combo_->addItems({tr("Raw"), tr("Gray"), tr("Binary"), tr("Pink mask")});
  bar->addWidget(new QLabel(tr("Camera")));
  bar->addWidget(camera_combo_);
  bar->addWidget(new QLabel(tr("View")));
  bar->addWidget(mode_combo_);
  auto* overlays = new QToolButton;
  overlays->setText(tr("Overlays"));
  overlays->setObjectName("overlays");
  overlays->setPopupMode(QToolButton::InstantPopup);
  bar->addWidget(overlays);
  bar->addStretch(1);
  cl->addLayout(bar);
  camera_view_ = new widgets::CameraView;
  camera_view_->setFocusPolicy(
      Qt::StrongFocus);  // start with the keys on the view, not a text field
  cl->addWidget(camera_view_, 1);
  setCentralWidget(centre);
  connect(camera_combo_, qOverload<int>(&QComboBox::currentIndexChanged), this,
          [this](int i) { c_.cameras().selectCamera(i); });
  connect(mode_combo_, qOverload<int>(&QComboBox::currentIndexChanged), this,
          [this](int i) { camera_view_->setMode(static_cast<widgets::ImageMode>(i)); });
  const std::pair<const char*, bool widgets::OverlayOptions::*> ov[] = {
      {"Finder hits", &widgets::OverlayOptions::hits},
      {"Finder candidates", &widgets::OverlayOptions::candidates},
      {"Posture", &widgets::OverlayOptions::posture},
      {"Edges and lines", &widgets::OverlayOptions::edges},
      {"Outline and arrow", &widgets::OverlayOptions::outline},
      {"Decoded text", &widgets::OverlayOptions::text},
      {"Pink border", &widgets::OverlayOptions::marker}};
  auto* overlay_menu = new QMenu(overlays);
  for (const auto& [name, member] : ov) {
    QAction* a = overlay_menu->addAction(tr(name));
    a->setCheckable(true);
    a->setChecked(true);
    a->setObjectName(QString("overlay_") + name);
    connect(a, &QAction::toggled, this, [this, m = member](bool on) {
      widgets::OverlayOptions o = camera_view_->overlays();
      o.*m = on;
      camera_view_->setOverlays(o);
    });
  }
  overlays->setMenu(overlay_menu);
}

// Every panel in its dock, and the default layout.
void MainWindow::buildDocks() {
  // Docks.
  threshold_ = new widgets::ThresholdPanel;
  warped_ = new widgets::WarpedGridView;
  decoded_ = new widgets::DecodedPanel;
  tuning_ = new widgets::TuningPanel;
  // The docked map is drawn by QPainter on the window's own raster surface. An OpenGL widget in
  // the window would turn every repaint of it (the camera at 30 fps) into a GL composition of the
  // whole window, and the VTK render sits on the window's thread: under load that was the worst
  // stall (about 100 ms). The 3D orbit, which needs VTK, has a window of its own (openOrbitMap).
  map_ = new widgets::MapPainterView;
  connection_ = new widgets::ConnectionPanel;
  teleop_ = new widgets::TeleopPanel;
  grasp_ = new widgets::GraspPanel;
  calibration_ = new widgets::CalibrationPanel;
  mission_ = new widgets::MissionPanel;
  calibration_->setSimulatedBoardAvailable(c_.simulated());
  log_ = new QPlainTextEdit;
  log_->setReadOnly(true);
  log_->setMaximumBlockCount(5000);
  log_->setObjectName("log");
  log_->setContextMenuPolicy(
      Qt::CustomContextMenu);  // a menu that does not block (console_windows.h)
  connect(log_, &QPlainTextEdit::customContextMenuRequested, this, [this](const QPoint& at) {
    popupMenu(log_->createStandardContextMenu(), log_->mapToGlobal(at));
  });

  auto* map_dock = addDock(tr("Map"), "map", map_, Qt::RightDockWidgetArea, DockContent::kView);
  auto* warped_dock =
      addDock(tr("Warped grid"), "warped", warped_, Qt::RightDockWidgetArea, DockContent::kView);
  auto* decoded_dock = addDock(tr("Decoded data"), "decoded", decoded_, Qt::RightDockWidgetArea);
  tabifyDockWidget(warped_dock, decoded_dock);
  warped_dock->raise();
  auto* conn_dock = addDock(tr("Connection"), "connection", connection_, Qt::LeftDockWidgetArea);
  auto* teleop_dock = addDock(tr("Teleop"), "teleop", teleop_, Qt::LeftDockWidgetArea);
  auto* grasp_dock = addDock(tr("Grasp"), "grasp", grasp_, Qt::LeftDockWidgetArea);
  auto* mission_dock = addDock(tr("Mission"), "mission", mission_, Qt::LeftDockWidgetArea);
  tabifyDockWidget(teleop_dock, grasp_dock);
  tabifyDockWidget(grasp_dock, mission_dock);
  teleop_dock->raise();
  auto* tuning_dock = addDock(tr("Tuning"), "tuning", tuning_, Qt::LeftDockWidgetArea);
  auto* calib_dock =
      addDock(tr("Calibration"), "calibration", calibration_, Qt::LeftDockWidgetArea);
  const std::vector<QDockWidget*> forms = buildTuningForms();  // main_window_tuning.cpp
  tabifyDockWidget(conn_dock, tuning_dock);
  QDockWidget* prev = tuning_dock;
  for (QDockWidget* f : forms) {
    tabifyDockWidget(prev, f);
    prev = f;
  }
  tabifyDockWidget(prev, calib_dock);
  conn_dock->raise();
  auto* thr_dock = addDock(tr("Threshold"), "threshold", threshold_, Qt::BottomDockWidgetArea);
  auto* log_dock = addDock(tr("Log"), "log", log_, Qt::BottomDockWidgetArea, DockContent::kView);
  splitDockWidget(thr_dock, log_dock, Qt::Horizontal);
  if (c_.fleet()) buildVdaFleet(conn_dock);  // main_window_fleet.cpp
  buildSurvey(calib_dock);                   // main_window_survey.cpp
  conn_dock->raise();  // the Connection tab in front, as before the Survey tab joined
  default_layout_ = [this, map_dock, warped_dock, conn_dock, thr_dock] {
    wholeTabLabels();
    resizeDocks({conn_dock, map_dock}, {width() / 4, width() * 3 / 10}, Qt::Horizontal);
    resizeDocks({map_dock, warped_dock}, {height() / 2, height() / 3}, Qt::Vertical);
    resizeDocks({thr_dock}, {height() / 5}, Qt::Vertical);
  };
}

// The docks' tab bars (QMainWindow makes them as docks are tabified): a label is never cut; when
// the tabs do not fit, the bar scrolls.
void MainWindow::wholeTabLabels() {
  for (QTabBar* b : findChildren<QTabBar*>()) {
    b->setElideMode(Qt::ElideNone);
    b->setUsesScrollButtons(true);
  }
}

// The E-STOP action, and its button in the menu bar's corner.
void MainWindow::buildEstop() {
  estop_action_ = new QAction(tr("E-STOP"), this);
  estop_action_->setToolTip(tr("Emergency stop (Space or Esc) — works in every state"));
  estop_action_->setShortcutContext(Qt::ApplicationShortcut);
  connect(estop_action_, &QAction::triggered, this, [this] {
    c_.drive().estop();  // first: the bytes go out before anything else is touched
    teleop_->releaseAll();
  });
  // The E-STOP sits in the menu bar's left corner: the menus drop below the bar, so no menu of
  // the window ever covers it, and no tool bar overflow can hide it.
  estop_button_ = new QToolButton;
  estop_button_->setObjectName("estop");
  estop_button_->setDefaultAction(estop_action_);
  // As wide as its latched text: the menu bar does not re-lay out its corner when the text grows.
  styleEstop(true);
  const int latched_w = estop_button_->sizeHint().width();
  styleEstop(false);
  estop_button_->setFixedWidth(std::max(latched_w, estop_button_->sizeHint().width()));
  // In a layout of its own: the bar lays its corner out by size hint, which a fixed width does
  // not change, but a layout's hint does.
  auto* corner = new QWidget;
  auto* corner_layout = new QHBoxLayout(corner);
  corner_layout->setContentsMargins(0, 0, 0, 0);
  corner_layout->addWidget(estop_button_);
  menu_bar_->setCornerWidget(corner, Qt::TopLeftCorner);
}

// The robot's tool bar, then the remote's and the simulator's actions.
void MainWindow::buildToolBar() {
  // Tool bar: E-STOP first, always visible.
  auto* tb = addToolBar(tr("Robot"));
  tb->setObjectName("robot_toolbar");
  tb->setMovable(false);
  buildEstop();
  tb->addSeparator();
  auto* motors = tb->addAction(tr("Motors on"));
  motors->setObjectName("motors_on");
  motors->setShortcut(QKeySequence(tr("Ctrl+M")));
  motors->setShortcutContext(Qt::ApplicationShortcut);
  motors->setToolTip(
      tr("Motors on (Ctrl+M): re-arms after an E-STOP; the robot stays still until driven"));
  connect(motors, &QAction::triggered, this, [this] { c_.drive().enableMotors(true); });
  pause_action_ = tb->addAction(tr("Pause"));
  pause_action_->setCheckable(true);
  connect(pause_action_, &QAction::toggled, this, [this](bool on) { c_.cameras().setPaused(on); });
  auto* step = tb->addAction(tr("Step"));
  step->setToolTip(tr("Process one frame while paused"));
  connect(step, &QAction::triggered, this, [this] { c_.cameras().stepOnce(); });
  orbit_action_ = tb->addAction(tr("3D map"));
  orbit_action_->setCheckable(true);
  orbit_action_->setObjectName("orbit_map");
  orbit_action_->setToolTip(tr("The map in 3D (VTK), in a window of its own"));
  connect(orbit_action_, &QAction::toggled, this, [this](bool on) {
    if (on)
      openOrbitMap();
    else if (orbit_window_)
      orbit_window_->close();
  });
  auto* cancel_goal = tb->addAction(tr("Cancel goal"));
  connect(cancel_goal, &QAction::triggered, this, [this] { c_.drive().cancelGoal(); });
  record_action_ = tb->addAction(tr("Record"));
  record_action_->setCheckable(true);
  record_action_->setToolTip(
      tr("Record every stream (cameras, laser, odometry, poses, codes) to MCAP in %1")
          .arg(QString::fromStdString(c_.options().record_dir)));
  connect(record_action_, &QAction::toggled, this, [this](bool on) {
    if (on) {
      if (!c_.recorder().startRecording()) {
        const QSignalBlocker block(record_action_);
        record_action_->setChecked(false);
      }
    } else {
      c_.recorder().stopRecording();
    }
    refreshRecording();
  });
  if (c_.remote()) buildRemote(tb);
  if (c_.simulated()) buildSimulatorActions(tb);
}

// The simulator's fault buttons.
void MainWindow::buildSimulatorActions(QToolBar* tb) {
  cable_action_ = tb->addAction(tr("Pull robot cable"));
  cable_action_->setCheckable(true);
  cable_action_->setToolTip(
      tr("Simulator: cut the robot's serial link (both directions go silent)"));
  auto* laser_cable = tb->addAction(tr("Pull laser cable"));
  laser_cable->setCheckable(true);
  laser_cable->setToolTip(
      tr("Simulator: cut the laser's link (navigation stops; the console reconnects when it is "
         "back)"));
  connect(laser_cable, &QAction::toggled, this, [this, laser_cable](bool cut) {
    c_.sim().setLaserCableCut(cut);
    laser_cable->setText(cut ? tr("Plug laser back") : tr("Pull laser cable"));
  });
  auto* laser_error = tb->addAction(tr("Laser error"));
  laser_error->setCheckable(true);
  laser_error->setToolTip(
      tr("Simulator: the laser stops measuring and answers status 50 (hardware trouble) until "
         "unticked"));
  connect(laser_error, &QAction::toggled, this,
          [this](bool on) { c_.sim().setSimLaserError(on ? "50" : ""); });
  auto* noisy = tb->addAction(tr("Noisy cable"));
  noisy->setCheckable(true);
  noisy->setToolTip(
      tr("Simulator: one bit error per thousand bytes on the robot's link, both directions"));
  connect(noisy, &QAction::toggled, this,
          [this](bool on) { c_.sim().setRobotCableNoise(on ? 1e-3 : 0); });
  auto* place = tb->addAction(tr("Place before target"));
  place->setToolTip(
      tr("Simulator: put the robot 1.2 m in front of the wall target (SIM_SET_POSE)"));
  connect(place, &QAction::triggered, this, [this] { c_.sim().placeBeforeTarget(1.2, 0.2, 10); });
  connect(cable_action_, &QAction::toggled, this, [this](bool cut) {
    c_.sim().setRobotCableCut(cut);
    cable_action_->setText(cut ? tr("Plug cable back") : tr("Pull robot cable"));
  });
}

// The File, View and Help menus.
void MainWindow::buildMenus() {
  // Menus.
  auto* file = menu_bar_->addMenu(tr("&File"));
  file->setObjectName("menu_file");
  file->addAction(tr("&Quit"), this, &QWidget::close, QKeySequence::Quit);
  auto* view = menu_bar_->addMenu(tr("&View"));
  view->setObjectName("menu_view");
  for (auto* d : findChildren<QDockWidget*>()) view->addAction(d->toggleViewAction());
  view->addSeparator();
  view->addAction(tr("Fit camera view"), this, [this] {
    camera_view_->fit();
    camera_view_->update();
  });
  view->addAction(tr("Reset map view"), this, [this] { map_->resetView(); });
  view->addAction(tr("Default layout"), this, [this] { default_layout_(); });
  auto* help = menu_bar_->addMenu(tr("&Help"));
  help->setObjectName("menu_help");
  help->addAction(tr("Keys"), this, &MainWindow::showKeys)->setObjectName("action_keys");
}

// The status bar's readouts.
void MainWindow::buildStatusBar() {
  // Status bar.
  status_link_ = new QLabel;
  status_pose_ = new QLabel;
  status_rate_ = new QLabel;
  status_rec_ = new QLabel;
  status_rec_->setObjectName("recordStatus");
  statusBar()->addWidget(status_link_);
  statusBar()->addWidget(status_rec_);
  statusBar()->addWidget(status_pose_, 1);
  statusBar()->addPermanentWidget(status_rate_);
}

// The threshold, tuning, map and connection panels, to the services they set.
void MainWindow::connectSettingsPanels() {
  // Wiring: panels → controller.
  connect(threshold_, &widgets::ThresholdPanel::paramsEdited, this,
          [this](vision::ThresholdMethod m, int manual) {
            vision::QrPipelineParams p = c_.tuning().params();
            p.binarize.method = m;
            p.binarize.manual_threshold = manual;
            applyParams(p);
          });
  connect(tuning_, &widgets::TuningPanel::paramsEdited, this,
          [this](const vision::QrPipelineParams& p) { applyParams(p); });
  connect(map_, &widgets::MapView::goalRequested, this, &MainWindow::mapClicked);
  connect(connection_, &widgets::ConnectionPanel::connectRequested, this,
          [this](const QString& port, int baud) {
            if (!port.isEmpty()) c_.drive().connectRobot(port.toStdString(), baud);
          });
  connect(connection_, &widgets::ConnectionPanel::disconnectRequested, this,
          [this] { c_.drive().disconnectRobot(); });
  connect(connection_, &widgets::ConnectionPanel::laserConnectRequested, this,
          [this](const QString& port) {
            if (!port.isEmpty()) c_.connectLaser(port.toStdString());
          });
  auto ports = [this] {
    QStringList l;
    for (const auto& p : dev::listSerialPorts()) l << q(p.path);
    if (!c_.sim().simRobotPort().empty()) l.prepend(q(c_.sim().simRobotPort()));
    connection_->setPorts(l);
  };
  connect(connection_, &widgets::ConnectionPanel::refreshPortsRequested, this, ports);
  ports();
  connection_->setPort(q(c_.options().robot_port), c_.options().baud);
  connection_->setLaserPort(q(c_.options().laser_port));
}

// The teleop, grasp and mission panels, to the robot.
void MainWindow::connectDrivePanels() {
  connect(teleop_, &widgets::TeleopPanel::motionPressed, this, [this](double v, double w) {
    if (!c_.drive().holdMotion(v, w)) teleop_->releaseAll();
  });
  connect(teleop_, &widgets::TeleopPanel::motionReleased, this,
          [this] { c_.drive().releaseMotion(); });
  connect(connection_, &widgets::ConnectionPanel::camerasEditRequested, this,
          &MainWindow::editCameras);
  connect(teleop_, &widgets::TeleopPanel::motorsRequested, this,
          [this](bool on) { c_.drive().enableMotors(on); });
  connect(grasp_, &widgets::GraspPanel::actionRequested, this, [this](int a) {
    using namespace dev::arcos;
    switch (a) {
      case widgets::GraspPanel::kOpen:
        c_.drive().gripper(kGripOpen);
        break;
      case widgets::GraspPanel::kClose:
        c_.drive().gripper(kGripClose);
        break;
      case widgets::GraspPanel::kLiftUp:
        c_.drive().gripper(kLiftUp);
        break;
      case widgets::GraspPanel::kLiftDown:
        c_.drive().gripper(kLiftDown);
        break;
      case widgets::GraspPanel::kStore:
        c_.drive().gripper(kGripStore);
        break;
      case widgets::GraspPanel::kDeploy:
        c_.drive().gripper(kGripDeploy);
        break;
      case widgets::GraspPanel::kGrasp:
        c_.drive().grasp();
        break;
    }
  });
  connect(mission_, &widgets::MissionPanel::startRequested, this, [this](int k) {
    // The mission needs the forward camera's frames: show them.
    for (int i = 0; i < camera_combo_->count(); ++i)
      if (camera_combo_->itemText(i).startsWith("front")) camera_combo_->setCurrentIndex(i);
    c_.drive().startMission(k == 0 ? servo::ControllerKind::kPaper
                                   : servo::ControllerKind::kProportional);
  });
  connect(mission_, &widgets::MissionPanel::abortRequested, this,
          [this] { c_.drive().abortMission(); });
  connect(mission_, &widgets::MissionPanel::pauseRequested, this,
          [this](bool on) { c_.drive().setMissionPaused(on); });
  connect(mission_, &widgets::MissionPanel::stepRequested, this,
          [this] { c_.drive().stepMission(); });
}

void MainWindow::applyParams(const vision::QrPipelineParams& p) {
  c_.tuning().setParams(p);
  tuning_->setParams(p);
  threshold_->setParams(p.binarize);
}

void MainWindow::restoreSettings() {
  QSettings s;
  restoreGeometry(s.value("window/geometry").toByteArray());
  // The default proportions apply once the window has its size (first run or reset layout).
  if (!restoreState(s.value("window/state").toByteArray()))
    QTimer::singleShot(0, this, default_layout_);
  else
    QTimer::singleShot(0, this, [this] { wholeTabLabels(); });
  teleop_->setSpeeds(s.value("teleop/speed_mps", 0.3).toDouble(),
                     s.value("teleop/turn_dps", 40).toDouble());
  mode_combo_->setCurrentIndex(s.value("camera/mode", 0).toInt());
  const int cam = s.value("camera/index", 0).toInt();
  if (cam < camera_combo_->count()) camera_combo_->setCurrentIndex(cam);
}

void MainWindow::saveSettings() {
  QSettings s;
  s.setValue("window/geometry", saveGeometry());
  s.setValue("window/state", saveState());
  s.setValue("teleop/speed_mps", teleop_->maxSpeed());
  s.setValue("teleop/turn_dps", teleop_->maxTurnRate() * 180 / M_PI);
  s.setValue("camera/mode", mode_combo_->currentIndex());
  s.setValue("camera/index", camera_combo_->currentIndex());
  if (!c_.simulated() && !c_.remote() && !c_.replaying()) {  // (an agent's URL is no port)
    s.setValue("hardware/robot", q(c_.robot().port));
    s.setValue("hardware/baud", c_.options().baud);
    s.setValue("hardware/laser", q(c_.laser().port));
  }
}

void MainWindow::closeEvent(QCloseEvent* e) {
  saveSettings();
  teleop_->releaseAll();
  QMainWindow::closeEvent(e);
}

}  // namespace waymark::gui
