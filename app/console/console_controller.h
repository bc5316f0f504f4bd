// The console's controller: the composition root of the console, with no GUI code. It builds
// the services, each with its own state, lock and thread where it needs one: the simulator host
// (sim_host.h), the robot link (robot_link.h), the laser (laser_service.h), localization
// (localization.h), navigation (navigation_service.h), the mission runner (mission_runner.h), and
// a camera-and-pipeline service per camera (camera_service.h); and the robot port they drive
// (robot_port.h: the local link, a remote robot or a replay). Every stream crosses threads on the
// bus, where the recorder subscribes. Each service also puts its view of itself there
// (console/view_topics.h: a topic's latest value), and the window's panels follow those.
//
// The window gets small interfaces from it: the robot's commands (drive()), the cameras
// (cameras()), the tuning forms' settings (tuning()), the simulator's faults (sim()) and the
// recorder (recorder()); and it asks it for what is not a stream (the replay's state). Every
// method is safe to call from the GUI thread; the snapshot methods serve tests and the soak as
// well.
#pragma once

#include <atomic>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "arcos/robot_client.h"
#include "bus/bus.h"
#include "bus/topics.h"
#include "camera/capture.h"
#include "console/camera_deck.h"
#include "console/camera_service.h"
#include "console/fleet_link.h"
#include "console/laser_service.h"
#include "console/localization.h"
#include "console/mission_runner.h"
#include "console/navigation_service.h"
#include "console/recording_service.h"
#include "console/remote_link.h"
#include "console/robot_drive.h"
#include "console/robot_link.h"
#include "console/robot_port.h"
#include "console/sim_controls.h"
#include "console/sim_host.h"
#include "console/survey_service.h"
#include "console/tuning_service.h"
#include "loc/camera_model.h"
#include "loc/landmark.h"
#include "loc/pose_filter.h"
#include "loc/pose_from_codes.h"
#include "map/map_scene.h"
#include "marker/pink_border.h"
#include "plan/navigator.h"
#include "record/player.h"
#include "record/recorder.h"
#include "scip/scip.h"
#include "servo/mission_driver.h"
#include "transport/faulty_link.h"
#include "vision/qr_pipeline.h"

namespace waymark::console {

struct ConsoleOptions {
  /// Run on the built-in simulator (the default when no hardware option is given).
  bool simulate = true;
  std::string world_path;  // simulator world; empty = the default world
  /// Simulator: the ceiling camera's size ("1280x960"), behind the world's lens; empty = the
  /// world's own (640x480 in the default world).
  std::string sim_ceiling_size;
  double sim_speed = 1.0;
  std::string robot_port;  // hardware: serial port, pty or tcp:HOST:PORT
  int baud = 9600;
  /// The robot model (--robot-model) and/or parameter file (--robot-params); both empty: the
  /// built-in model of the subtype the robot reports.
  std::string robot_model, robot_params;
  std::string laser_port;
  /// The robot's two cameras on hardware: the upward one localizes from the ceiling codes, the
  /// forward one runs the wall-target mission.
  CameraOptions ceiling_camera{"", "", "0,0,0.60,0,0,90", ""};
  CameraOptions front_camera{"", "", "0.20,0,0.35,-90,0,-90", ""};
  /// A single camera whose role follows from its mount (upward within 30°: ceiling).
  std::string camera;  // /dev/videoN, a number, a video file or an image folder
  std::string camera_info_path;
  std::string mount = "0,0,0.60,0,0,90";  // the camera's mount (upward camera by default)
  std::string laser_mount = "0.15,0,0.30,0,0,0";
  std::string landmarks_path;
  double ceiling_height_m = 2.45;
  int camera_fps = 30;
  /// Teleop: while a direction is held the command is re-sent this often, ms.
  int teleop_period_ms = 100;
  /// Where the Record button writes (waymark-YYYYMMDD-HHMMSS.mcap).
  std::string record_dir = ".";
  /// How recordings keep camera frames: raw, png (lossless, the default) or jpeg[:Q]
  /// (waymark --record-images).
  std::string record_images = "png";
  /// A recording does not start, or stops cleanly, below this much free disk (MB).
  double record_min_free_mb = 256;
  /// Where copies of the last landmark map and calibrations that loaded are kept, for a start
  /// with a corrupt one ("" keeps none).
  std::string last_good_dir;
  /// Replay this recording instead of running devices (waymark --replay FILE); world_path then
  /// names the recording's world (its codes' positions), the default world when empty.
  std::string replay_path;
  /// Attach to a robot over the Foxglove WebSocket protocol instead of running devices
  /// (waymark --agent ws://HOST:PORT): Waymark's agent, or a ROS 2 robot's foxglove_bridge.
  /// world_path names the world of its codes, as for a replay; the token gives control.
  std::string agent_url, agent_token;
  /// wss:// agents: the CA file that signed their certificates, or one pinned SHA-256
  /// fingerprint (both empty: the system's authorities).
  std::string agent_tls_ca, agent_tls_fingerprint;
  /// More robots, watched on the map (their own localization's /pose) until the operator picks
  /// one (selectRobot): a URL's own ?token=… is its token, else agent_token.
  std::vector<std::string> other_agents;
  /// The robot's topics, when not Waymark's names (remote_link.h: "odom=/wheel/odom,…").
  std::string agent_topics;
  /// Also watch every VDA 5050 vehicle on this MQTT broker (waymark --fleet mqtt://…), with the
  /// CA of an mqtts:// broker, under this interface name (fleet_link.h).
  std::string fleet_url, fleet_ca, fleet_interface = "uagv";
};

using MapSnapshot = map::MapScene;

class ConsoleController {
 public:
  using EstopScope = console::EstopScope;
  using CameraStatus = console::CameraStatus;
  using LocNavTuning = console::LocNavTuning;
  using MissionTuning = MissionRunner::Tuning;
  /// The codes the displayed ceiling frame decoded then (recorded) and now.
  struct ReplayFrame {
    uint64_t stamp_ns = 0;
    std::vector<std::string> then, now;
  };
  struct ReplaySnapshot {
    bool active = false;
    rec::PlayerState player;
    rec::ReplayScore::Summary score;  // over the frames replayed since the settings last changed
    ReplayFrame frame;
  };

  explicit ConsoleController(ConsoleOptions options);
  ~ConsoleController();
  ConsoleController(const ConsoleController&) = delete;
  ConsoleController& operator=(const ConsoleController&) = delete;

  /// Builds the simulator (if any), connects the devices named in the options and starts the
  /// cameras. Errors of single devices are logged, not fatal; a bad world file is.
  Status start();
  void shutdown();
  const ConsoleOptions& options() const { return opt_; }
  bool simulated() const { return opt_.simulate; }

  // --- The services the window drives (each lives as long as the controller) ---
  /// The robot's commands: teleop, E-STOP, motors, gripper, goals, the mission, the fleet.
  RobotDrive& drive() const { return *drive_; }
  /// The cameras: which is displayed, pausing and stepping, their states, replacing them.
  CameraDeck& cameras() const { return *deck_; }
  /// The settings of the tuning forms: pipeline, localization and navigation, mission.
  TuningService& tuning() const { return *tuning_; }
  /// The simulator's faults and truths (each a no-op on hardware).
  SimControls& sim() const { return *sim_controls_; }
  /// Every stream on the bus, to MCAP.
  RecordingService& recorder() const { return *recorder_; }
  /// The VDA 5050 vehicles on the broker of --fleet (nullptr without one).
  FleetLink* fleet() const { return fleet_.get(); }
  /// The Survey mode (survey_service.h): the ceiling's codes mapped as the robot drives.
  SurveyService& survey() const { return *survey_; }
  /// Localization: its landmark map (useLandmarks), its map check's flags.
  Localization& localization() { return loc_; }
  /// The bus every stream crosses threads on (the window and the recorder subscribe).
  bus::Bus& messageBus() { return bus_; }

  // --- Views (the panels follow them on the bus; tests and the soak ask here) ---
  RobotSnapshot robot() const;
  LaserSnapshot laser() const;
  /// The mission's state: the runner's here, or the remote robot's (from its events).
  MissionSnapshot mission() const;
  bool missionActive() const;  // without copying the history
  MapSnapshot map() const;
  /// The navigator's state without building a map snapshot.
  plan::NavState navState() const;
  /// The pose filter's restarts from the codes (kidnaps) and the odometry's restarts (reboots).
  int relocalizations() const;
  int odometryResets() const;
  void connectLaser(const std::string& port);

  // --- Replay (waymark --replay FILE) and remote (waymark --agent URL) ---
  bool replaying() const { return player_ != nullptr; }
  /// The timeline (nullptr when not replaying): play, pause, speed, seek, steps, loop.
  rec::Player* replayPlayer() { return player_.get(); }
  ReplaySnapshot replay() const;
  /// Attached to a robot over the network (for the window's remote panels).
  bool remote() const { return drive_->port().kind() == RobotPort::Kind::kRemote; }

  // --- Log ---
  void log(LogLine::Level level, const std::string& text);
  /// The log so far (the last 2000 lines), taken: a window takes it once, then follows the
  /// bus's /rosout, skipping the lines it took (by their numbers).
  std::vector<LogLine> takeLog();

 private:
  class FeedSink;
  /// A replay's or a remote robot's: the world (--world, else the default) gives the codes'
  /// positions, the ceiling, the sensors' mounts, the map's extent and the robot's radius; the
  /// streams come through the feed sink.
  Status useReferenceWorld(sim::World& world, cv::Rect2d& bounds, double& robot_radius_m);
  /// A camera fed with the frames of a recording or a remote robot, by its bus name.
  CameraService& addFedCamera(const std::string& bus_name, const std::string& how,
                              const sim::World& world);
  Status startReplay(cv::Rect2d& bounds, double& robot_radius_m);
  /// Remote (waymark --agent URL): the robot's streams over the network, its commands back.
  Status startRemote(cv::Rect2d& bounds, double& robot_radius_m);
  /// The built-in simulator: its world (the map's extent, the robot's radius, the navigator's
  /// grid, the codes' positions), its robot and laser on ptys, its cameras.
  Status startSimulator(cv::Rect2d& bounds, double& robot_radius_m, plan::NavigatorParams& np);
  /// Hardware: the landmark map and the cameras of the options (the robot and laser connect
  /// by their ports).
  void startHardware();
  /// A replayed ceiling frame (recorded at stamp_ns) against what the recording says it
  /// decoded; `gen`: the settings' generation the frame was decoded with (newer settings start
  /// the score again).
  void scoreReplayFrame(uint64_t stamp_ns, const vision::PipelineTrace& trace,
                        const loc::PoseEstimate* pose, double ms, uint64_t gen);
  /// The console's own robot link as a port (on a cable, or the simulator's pty).
  std::unique_ptr<RobotPort> makeLocalRobot();
  /// Opens a hardware camera as a channel of the given role (kGeneric: the role follows from
  /// the mount); errors are logged and no channel is added.
  void addHardwareCamera(const std::string& label, const CameraOptions& o, CameraRole role);
  /// A camera service of the console, with the landmarks its codes are placed by.
  CameraService& addCamera(const std::string& name, CameraRole role);
  void startCameras();  // every camera not yet running; whether one looks up
  /// The hardware cameras replaced (not started); false on the simulator.
  bool replaceHardwareCameras(const CameraOptions& ceiling, const CameraOptions& front);
  /// What a recording starts with: the sensors' mounts and the cameras' calibrations.
  rec::LatchedTopics latchedTopics(uint64_t t0_ns) const;
  std::function<void(LogLine::Level, const std::string&)> logFn() {
    return [this](LogLine::Level l, const std::string& text) { log(l, text); };
  }
  /// A scan taken at stamp_s (the clock of the camera frames' stamps) into the map.
  void integrateScan(const dev::scip::LaserScan& scan, double stamp_s);
  loc::Pose2D currentPose(bool* valid = nullptr) const;
  /// Loads a file the console depends on; a corrupt one is named in the log and its last good
  /// copy used instead. False when neither loads.
  bool loadFile(const std::string& what, const std::string& path,
                const std::function<Status(const std::string&)>& load);
  /// The mission runner's view of the other services.
  void setupMission();

  // Members in the order they are built: the bus first, which every service binds to (and is
  // destroyed last, when they are gone); the robot port last of the services it drives.
  ConsoleOptions opt_;
  bus::Bus bus_;

  // Simulator
  SimHost sim_;

  // The robot link (the console's own, on a cable or the simulator's pty).
  RobotLink link_;

  // Laser
  LaserService laser_{bus_};
  loc::Mount laser_mount_;
  /// Scans waiting for a code frame taken after them to confirm the pose (the laser's thread,
  /// or the player's in a replay).
  struct PendingScan {
    double stamp_s;
    map::Scan scan;
    loc::Pose2D sensor;
    uint64_t epoch;  // localization's when it was queued
  };
  std::deque<PendingScan> pending_scans_;

  // Cameras: a service each (created before start, replaced only from the window's thread).
  PipelineSettings settings_;
  std::vector<std::unique_ptr<CameraService>> cameras_;

  // Localization and the map, navigation.
  Localization loc_{bus_};
  NavigationService nav_{bus_};

  // The wall-target mission, through its runner (after the robot link it commands).
  MissionRunner mission_{bus_, link_};

  // The services the window drives, after the parts they bind: the robot's commands over the
  // port (the local link, a remote robot or a replay's refusals), the cameras, the settings, the
  // simulator's faults, the recorder (a subscriber of the bus's, destroyed before it).
  std::unique_ptr<RobotDrive> drive_;
  std::unique_ptr<CameraDeck> deck_;
  std::unique_ptr<TuningService> tuning_;
  std::unique_ptr<SimControls> sim_controls_;
  std::unique_ptr<RecordingService> recorder_;

  // The Survey mode: the ceiling's codes mapped from the robot's views while it drives.
  std::unique_ptr<SurveyService> survey_;

  // The fleet on an MQTT broker (--fleet), drawn among the others on the map.
  std::unique_ptr<FleetLink> fleet_;

  // The map's view, composed of localization's and navigation's at 5 Hz for the panels.
  WorkerLoop views_{"views"};

  mutable std::mutex log_mu_;
  std::deque<LogLine> log_;
  uint64_t log_seq_ = 0;

  // Replay
  std::unique_ptr<rec::Player> player_;
  std::unique_ptr<rec::PlayerSink> feed_sink_;  // a FeedSink (replay or remote)
  mutable std::mutex replay_mu_;
  std::unique_ptr<rec::ReplayScore> replay_score_;
  std::optional<uint64_t> score_gen_;
  ReplayFrame replay_frame_;
};

}  // namespace waymark::console
