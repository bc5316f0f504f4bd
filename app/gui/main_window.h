// The operator console's window: the camera view in the middle, every other panel a dock widget
// (layout, sizes and choices persist), an always-visible E-STOP (also Space and Esc), keyboard
// teleop (arrows/WASD), and a 30 ms refresh timer that pulls the controller's snapshots and
// redraws only what changed (redraws are coalesced; no device work happens on this thread).
#pragma once

#include <array>
#include <deque>
#include <functional>
#include <map>
#include <memory>

#include <QElapsedTimer>
#include <QMainWindow>
#include <QPointer>
#include <QTimer>

#include "camera_settings_dialog.h"
#include "console/calibration_session.h"
#include "console/console_controller.h"
#include "console/view_topics.h"
#include "gui/estop_keys.h"

class QComboBox;
class QLabel;
class QPlainTextEdit;
class QAction;
class QDockWidget;
class QToolButton;
class QMouseEvent;
class QMenuBar;
class QContextMenuEvent;

namespace waymark::widgets {
class CameraView;
class ThresholdPanel;
class WarpedGridView;
class DecodedPanel;
class TuningPanel;
class ParamPanel;
class MapView;
class ConnectionPanel;
class TeleopPanel;
class GraspPanel;
class CalibrationPanel;
class MissionPanel;
class ReplayPanel;
class FleetPanel;
class SurveyPanel;
}  // namespace waymark::widgets

class QToolBar;

namespace waymark::gui {

class StateBanner;

/// UI-thread responsiveness, measured by the refresh timer itself.
struct UiStats {
  double max_stall_ms = 0;    // worst lateness of a refresh tick beyond its period
  double max_refresh_ms = 0;  // worst time spent inside one refresh
  double frames_shown_per_s = 0;
  double max_camera_ms = 0, max_devices_ms = 0;  // per part of a refresh
  double max_map_ms = 0;  // the map's scene update or one paint of it, whichever is longer
  uint64_t ticks = 0, frames_shown = 0;
  /// Ticks by their lateness, in 1 ms bins (the last bin holds every later one).
  std::array<uint32_t, 1001> stall_bins{};
  /// The lateness `p` % of ticks stay within, ms (0 before any tick).
  double stallPercentile(double p) const;
};

class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  explicit MainWindow(console::ConsoleController& controller, QWidget* parent = nullptr);
  ~MainWindow() override;

  // For tests and the --measure mode.
  widgets::CameraView* cameraView() const { return camera_view_; }
  widgets::ThresholdPanel* thresholdPanel() const { return threshold_; }
  widgets::WarpedGridView* warpedGrid() const { return warped_; }
  widgets::DecodedPanel* decodedPanel() const { return decoded_; }
  widgets::TuningPanel* tuningPanel() const { return tuning_; }
  widgets::MapView* mapView() const { return map_; }
  widgets::ConnectionPanel* connectionPanel() const { return connection_; }
  widgets::TeleopPanel* teleopPanel() const { return teleop_; }
  widgets::GraspPanel* graspPanel() const { return grasp_; }
  widgets::CalibrationPanel* calibrationPanel() const { return calibration_; }
  widgets::MissionPanel* missionPanel() const { return mission_; }
  widgets::ReplayPanel* replayPanel() const { return replay_; }  // nullptr unless replaying
  QAction* estopAction() const { return estop_action_; }
  QMenuBar* consoleMenuBar() const { return menu_bar_; }
  StateBanner* banner() const { return banner_; }
  /// Whether the E-STOP keys are read on their own thread (X with XInput 2), not only by the
  /// window.
  bool estopKeysDirect() const { return estop_keys_ && estop_keys_->running(); }
  const UiStats& uiStats() const { return ui_stats_; }
  void resetUiStats();
  QString statusText() const;
  /// Hardware: replaces the robot's two cameras (what the Cameras… dialog applies) and
  /// remembers them.
  void applyCameras(const widgets::CameraSetting& ceiling, const widgets::CameraSetting& front);
  /// Opens the 3D map (VTK's orbit where OpenGL works) in a window of its own, or raises it, and
  /// returns it. It gets the map's scenes while it is open.
  QWidget* openOrbitMap();
  /// Opens the Cameras dialog (not modal) and returns it; hardware applies what it sets.
  QWidget* openCamerasDialog();
  /// Remote: asks whether to take control from `holder` (not modal); Yes takes it. nullptr on a
  /// console that is not remote.
  QWidget* askTakeControl(const QString& holder);
  /// What Help > Keys says (also the man page's and the README's words).
  static QString keysText();
  /// Runs one refresh now (tests).
  void refresh();
  /// Called at every refresh tick with its lateness beyond the period, ms (the soak's stalls).
  void setTickObserver(std::function<void(double late_ms)> f) { tick_observer_ = std::move(f); }

 protected:
  bool eventFilter(QObject* o, QEvent* e) override;
  void closeEvent(QCloseEvent* e) override;
  void changeEvent(QEvent* e) override;
  void contextMenuEvent(QContextMenuEvent* e) override;

 private:
  static constexpr int kRefreshMs = 30;  // the refresh tick; its lateness is the UI stall measured
  void buildUi();
  // buildUi's parts, panel by panel (main_window.cpp).
  void buildTopBar();
  void buildCameraView();
  void buildDocks();
  void buildEstop();
  void buildToolBar();
  void buildSimulatorActions(QToolBar* tb);
  void buildMenus();
  void buildStatusBar();
  void connectSettingsPanels();
  void connectDrivePanels();
  void connectCalibration();
  /// kView: a view that fills its dock (map, image, log); kPanel: controls and readouts, which
  /// scroll inside the dock so that their content never re-lays out the window.
  enum class DockContent { kView, kPanel };
  /// The least height a panel's dock keeps (px); the rest of the panel scrolls.
  static constexpr int kMinPanelHeight = 120;
  QDockWidget* addDock(const QString& title, const QString& name, QWidget* w,
                       Qt::DockWidgetArea area, DockContent content = DockContent::kPanel);
  void restoreSettings();
  void wholeTabLabels();
  void saveSettings();
  void refreshCamera();
  void refreshDevices();
  void refreshMap();
  void refreshLog();
  void refreshMission();
  void refreshRecording();
  /// The forms of the mission's tables and of localization and navigation's
  /// (main_window_tuning.cpp).
  std::vector<QDockWidget*> buildTuningForms();
  void buildReplay();  // main_window_replay.cpp
  /// Attached to robots over the network: the robot picker, control and the robot's recorder
  /// (main_window_remote.cpp).
  void buildRemote(QToolBar* bar);
  void refreshReplay();
  void refreshFleet();
  /// --fleet: the VDA 5050 vehicles' panel beside `beside`, and its refresh
  /// (main_window_fleet.cpp).
  void buildVdaFleet(QDockWidget* beside);
  void refreshVdaFleet();
  /// The Survey panel beside `beside`, and its refresh (main_window_survey.cpp).
  void buildSurvey(QDockWidget* beside);
  void refreshSurvey();
  /// A click on the map while ordering: a node there, moved to free space (the laser's map) when
  /// it is in or next to an obstacle.
  void addFleetNode(double x, double y);
  /// The state banner's lines from the robot's view; returns whether the console is VIEW ONLY
  /// (main_window_estop.cpp).
  bool refreshBanner(bool latched, bool link_lost,
                     const console::RemoteStatus&
                         remote);  // each robot's latch in the picker (main_window_remote.cpp)
  void applyParams(const vision::QrPipelineParams& p);
  void captureCalibrationView(bool simulated_board);
  void showCalibration();
  void editCameras();
  /// main_window_estop.cpp: a press on the E-STOP button from any window; its look.
  bool estopClick(QObject* o, QMouseEvent* m);
  /// A teleop key (X keycode `code`, 0 when unknown) went down or up (its release confirmed
  /// after kReleaseConfirmMs).
  void holdTeleopKey(int dir, bool press, unsigned code);
  /// How long a teleop key's release waits for the press that X auto-repeat sends after it,
  /// ms: X's repeat pairs come within about 1 ms of each other; 40 ms allows a busy window. A
  /// window busier than that asks the X server (the E-STOP watcher's raw events) whether the key
  /// is still held, for up to kHeldKeyTrustS after its last press.
  static constexpr int kReleaseConfirmMs = 40;
  static constexpr double kHeldKeyTrustS = 1.0;
  std::array<QTimer*, 4> release_timers_{};
  std::array<unsigned, 4> held_codes_{};
  std::array<double, 4> last_press_s_{};
  void styleEstop(bool latched);
  void showKeys();

  console::ConsoleController& c_;
  console::CalibrationSession calib_;
  QTimer timer_;
  QElapsedTimer clock_;
  qint64 last_tick_ms_ = -1;
  UiStats ui_stats_;
  std::deque<qint64> shown_times_;
  std::deque<std::pair<qint64, double>> recent_stalls_;  // (time, stall) over the last 10 s
  uint64_t last_camera_seq_ = 0;
  qint64 last_frame_ms_ = -1;  // clock_ time the camera's last new frame was shown
  int sim_board_views_ = 0;

  widgets::CameraView* camera_view_ = nullptr;
  widgets::ThresholdPanel* threshold_ = nullptr;
  widgets::WarpedGridView* warped_ = nullptr;
  widgets::DecodedPanel* decoded_ = nullptr;
  widgets::TuningPanel* tuning_ = nullptr;
  widgets::MapView* map_ = nullptr;
  widgets::ConnectionPanel* connection_ = nullptr;
  widgets::TeleopPanel* teleop_ = nullptr;
  widgets::GraspPanel* grasp_ = nullptr;
  widgets::CalibrationPanel* calibration_ = nullptr;
  widgets::MissionPanel* mission_ = nullptr;
  widgets::ReplayPanel* replay_ = nullptr;
  widgets::FleetPanel* vda_fleet_ = nullptr;          // --fleet only
  std::vector<std::pair<double, double>> vda_draft_;  // the order's points clicked on the map
  qint64 vda_refreshed_ms_ = -1;
  widgets::SurveyPanel* survey_ = nullptr;
  qint64 survey_refreshed_ms_ = -1;
  QToolButton* estop_button_ = nullptr;
  QMenuBar* menu_bar_ = nullptr;
  StateBanner* banner_ = nullptr;
  bool view_only_logged_ = false;  // the one log line VIEW ONLY writes
  bool estop_latched_shown_ = false;
  unsigned long last_click_stop_ms_ = 0;  // the press the window's path last stopped for
  QPlainTextEdit* log_ = nullptr;
  QComboBox* camera_combo_ = nullptr;
  QComboBox* mode_combo_ = nullptr;
  QComboBox* robot_picker_ = nullptr;  // several robots only
  QAction* estop_action_ = nullptr;
  QAction* pause_action_ = nullptr;
  QAction* cable_action_ = nullptr;
  QAction* orbit_action_ = nullptr;
  QAction* record_action_ = nullptr;
  QLabel* status_rec_ = nullptr;
  QString last_record_error_;
  bool record_seen_active_ = false;  // the recording now shown was running at some refresh
  QLabel* status_pose_ = nullptr;
  QLabel* status_rate_ = nullptr;
  QLabel* status_link_ = nullptr;
  /// A click on a map's floor: a goal there, or the fleet's next order node.
  void mapClicked(double x, double y);
  QPointer<QWidget> orbit_window_;                            // the 3D map, while it is open
  widgets::MapView* orbit_map_ = nullptr;                     // its view
  console::ConsoleController::MissionTuning mission_tuning_;  // what the mission form edits
  console::ConsoleController::LocNavTuning locnav_tuning_;    // what the localization form edits
  widgets::ParamPanel* last_edited_ = nullptr;                // what Ctrl+Z undoes a change of
  std::function<void()> default_layout_;
  std::function<void(double)> tick_observer_;
  std::unique_ptr<EstopKeyWatcher> estop_keys_;
  std::shared_ptr<bus::Subscription> log_sub_;  // /rosout
  uint64_t log_seq_ = 0;                        // the next line to show
  /// The services' views (console/view_topics.h): each topic's latest value, as the bus
  /// delivered it, taken once a refresh.
  std::shared_ptr<bus::Subscription> view_sub_;
  std::map<std::string, bus::Message> views_;
  uint64_t last_map_stamp_ = 0;
  void takeViews();
  /// A view's latest value (a default one before the service first published it).
  template <class T>
  const T& view(const char* topic) const {
    static const T none{};
    const auto it = views_.find(topic);
    const T* v = it == views_.end() ? nullptr : it->second.as<T>();
    return v ? *v : none;
  }
};

}  // namespace waymark::gui
