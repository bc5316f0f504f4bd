// The console's controller: the facade the window talks to, with no GUI code. It wires the
// services, each with its own state, lock and thread where it needs one: the simulator host
// (sim_host.h), the robot link (robot_link.h), the laser (laser_service.h), localization
// (localization.h), navigation (navigation_service.h), the mission runner (mission_runner.h), and
// a camera-and-pipeline service per camera (camera_service.h); and the replay of a recording
// in their place (controller_replay.cpp). Every stream crosses threads on the bus, where the
// recorder subscribes. Each service also puts its view of itself there (console/view_topics.h: a
// topic's latest value), and the window's panels follow those; the window sends the operator's
// commands through the methods here, and asks them for what is not a stream (the recorder's and
// the replay's state, the cameras' list). Every method is safe to call from the GUI thread; the
// snapshot methods serve tests and the soak as well.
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
#include "console/camera_service.h"
#include "console/laser_service.h"
#include "console/localization.h"
#include "console/mission_runner.h"
#include "console/navigation_service.h"
#include "console/remote_link.h"
#include "console/robot_link.h"
#include "console/robot_port.h"
#include "console/sim_host.h"
#include "loc/camera_model.h"
#include "map/map_scene.h"
#include "loc/landmark.h"
#include "loc/pose_filter.h"
#include "loc/pose_from_codes.h"
#include "marker/pink_border.h"
#include "servo/mission_driver.h"
#include "plan/navigator.h"
#include "record/player.h"
#include "record/recorder.h"
#include "scip/scip.h"
#include "transport/faulty_link.h"
#include "vision/qr_pipeline.h"

namespace waymark::console {

/// One hardware camera: its source, calibration and mount.
struct CameraOptions {
  std::string source;     // /dev/videoN, a number, a video file or an image folder ("" = none)
  std::string info_path;  // ROS camera_info YAML
  std::string mount;      // x,y,z,roll,pitch,yaw (m, deg) of its optical frame on the robot
  std::string controls;   // V4L2 controls: "size=1280x960,fps=30,exposure=auto|MS,gain=G,focus=auto|V"
};

struct ConsoleOptions {
  /// Run on the built-in simulator (the default when no hardware option is given).
  bool simulate = true;
  std::string world_path;       // simulator world; empty = the default world
  /// Simulator: the ceiling camera's size ("1280x960"), behind the world's lens; empty = the
  /// world's own (640x480 in the default world).
  std::string sim_ceiling_size;
  double sim_speed = 1.0;
  std::string robot_port;       // hardware: serial port, pty or tcp:HOST:PORT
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
  std::string camera;           // /dev/videoN, a number, a video file or an image folder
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
};

using MapSnapshot = map::MapScene;


class ConsoleController {
 public:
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

  // --- Robot link ---
  void connectRobot(const std::string& port, int baud);  // asynchronous
  void disconnectRobot();
  RobotSnapshot robot() const;
  /// Commands the robot client sent since `since` (steady seconds), decoded from the wire.
  std::vector<SentCommand> sentCommandsSince(double since) const;
  std::string simRobotPort() const;  // the simulator's pty for the robot ("" on hardware)
  std::string simLaserPort() const;

  // --- Driving ---
  /// Teleop: while held, VEL/RVEL is re-sent every teleop_period_ms; refused (false, logged)
  /// when the link is not connected or the e-stop is latched.
  bool holdMotion(double v_mps, double w_radps);
  /// Ends a hold: one STOP, then quiet. No-op when nothing is held.
  void releaseMotion();
  /// ESTOP now, from any state: cancels teleop, navigation and the mission; latches until the
  /// motors are enabled again. kFleet (the E-STOP button and keys): every robot this console is
  /// attached to, the picked one first; kPicked: only the one the panels show.
  using EstopScope = console::EstopScope;
  void estop(EstopScope scope = EstopScope::kFleet);
  /// Several robots: whether each (in robots()' order) has its E-STOP latched by this console.
  std::vector<bool> robotLatches() const;
  void enableMotors(bool on);
  void gripper(dev::arcos::GripperCmd cmd);
  /// Close, then lift once the paddles report closed (or after 2 s).
  void grasp();
  void setTeleopPeriodMs(int ms) { link_.setTeleopPeriodMs(ms); }
  /// The connected robot's model: its radius for the map and navigation, its limits for teleop.
  /// Before the first connection, the default model (p3dx-sh).
  dev::arcos::RobotModel robotModel() const;
  int teleopPeriodMs() const { return link_.teleopPeriodMs(); }

  // --- Laser ---
  void connectLaser(const std::string& port);
  LaserSnapshot laser() const;

  // --- Cameras and pipeline ---
  std::vector<std::string> cameraNames() const;
  void selectCamera(int index);
  int selectedCamera() const { return selected_camera_; }
  void setPaused(bool paused);
  bool paused() const { return paused_; }
  void stepOnce();
  CameraSnapshot camera() const;
  /// Every camera's role, calibration and rate (for the Connection panel).
  using CameraStatus = console::CameraStatus;
  std::vector<CameraStatus> cameraStatus() const;
  /// Every camera's name on the bus (ceiling_camera, front_camera, …): its topics are
  /// /NAME/image_raw and /NAME/camera_info.
  std::vector<std::string> cameraBusNames() const;
  /// A remote console takes a camera's frames (by its bus name): a forward camera runs for it
  /// as it runs for a mission or a recording.
  void setCameraStreamed(const std::string& bus_name, bool on);
  /// Hardware only: replaces the ceiling and forward cameras (source, calibration, mount,
  /// controls) while the console runs. Call from the window's thread. False on the simulator.
  bool setHardwareCameras(const CameraOptions& ceiling, const CameraOptions& front);
  /// The last captured gray frame of the displayed camera (for calibration capture).
  cv::Mat latestGray() const;
  /// The simulated camera's true calibration (simulator only; for the simulated board).
  std::optional<loc::CameraInfo> simulatedCameraInfo() const;

  vision::QrPipelineParams params() const;
  /// Applies from the next frame of every camera.
  void setParams(const vision::QrPipelineParams& p);
  uint64_t paramsGeneration() const { return settings_.generation(); }
  /// The parameters the last processed frame used (tests check changes reach the pipeline).
  vision::QrPipelineParams lastFrameParams() const;

  /// Localization and navigation's tunables: the pose from the codes (applies from the next
  /// frame), the odometry fusion and the navigator's grid, costmap, planner and DWA (from the
  /// next cycle; a new grid resolution starts the map again).
  struct LocNavTuning {
    loc::PoseParams pose;
    loc::PoseFilterParams filter;
    plan::NavigatorParams nav;
  };
  LocNavTuning locNavTuning() const;
  void setLocNavTuning(const LocNavTuning& t);

  // --- The wall-target mission (forward camera) ---
  /// Starts the mission with the given controller; refused without a forward camera or link.
  bool startMission(servo::ControllerKind controller);
  void abortMission(const std::string& why = "aborted by the operator");
  /// Paused: the mission holds (robot stopped) and advances one control cycle per step.
  void setMissionPaused(bool paused) { mission_.setPaused(paused); }
  void stepMission() { mission_.step(); }
  /// The mission's state: the runner's here, or the remote robot's (from its events).
  MissionSnapshot mission() const;
  bool missionActive() const;  // without copying the history
  using MissionTuning = MissionRunner::Tuning;
  MissionTuning missionTuning() const { return mission_.tuning(); }
  void setMissionTuning(const MissionTuning& t);

  // --- Map, localization, navigation ---
  MapSnapshot map() const;
  void setGoal(cv::Point2d goal);
  /// The navigator's state without building a map snapshot.
  plan::NavState navState() const;
  void cancelGoal(const std::string& why = "cancelled by the operator");

  // --- Simulator only ---
  /// Pulls (true) or re-plugs (false) the simulated robot's cable.
  void setRobotCableCut(bool cut);
  /// Spoils the simulated robot's cable: bit errors per byte in both directions (0 = clean).
  void setRobotCableNoise(double bit_error_rate);
  dev::LinkFaults robotCableFaults() const;
  /// Simulator: a camera that repeats its last frame (1), is disconnected (2), delivers every
  /// frame 300 ms late (3), delivers each pair of frames in the wrong order (4), or works (0).
  void setSimCameraFault(CameraRole role, int fault);
  /// Pulls (true) or re-plugs (false) the simulated laser's cable.
  void setLaserCableCut(bool cut);
  /// The simulated laser in trouble: it stops measuring and answers with this SCIP status
  /// ("50": hardware trouble) until it is given "" (healthy again).
  void setSimLaserError(const std::string& status);
  std::optional<loc::Pose2D> simTruePose() const;
  /// The simulated robot's collisions with walls and obstacles so far (as of the last frame).
  int simCollisions() const { return sim_.collisions(); }
  /// The simulator's world (nullptr on hardware).
  const sim::World* simWorld() const { return sim_.running() ? &sim_.world() : nullptr; }
  /// The simulated robot's controller restarts: silent for `boot_s`, then waiting for a new
  /// handshake with its odometry at the origin (the console reconnects on its own).
  void simRebootRobot(double boot_s = 1.0);
  /// Moves the simulated robot without telling the console (a kidnap: picked up and put down).
  void simKidnap(const loc::Pose2D& to);
  /// The pose filter's restarts from the codes (kidnaps) and the odometry's restarts (reboots).
  int relocalizations() const;
  int odometryResets() const;
  /// Places the simulated robot `distance_m` in front of the wall target (SIM_SET_POSE over
  /// the robot link) and restarts the pose filter.
  bool placeBeforeTarget(double distance_m, double lateral_m = 0, double heading_deg = 0);

  // --- Recording (every stream on the bus, to MCAP) ---
  /// Starts recording to `path` (empty: a new file in options().record_dir); false, logged, if
  /// the file cannot be created. The recorder runs on its own thread.
  bool startRecording(const std::string& path = {});
  void stopRecording();
  rec::RecorderStats recording() const;
  /// The bus every stream crosses threads on (the window and the recorder subscribe).
  bus::Bus& messageBus() { return bus_; }

  // --- Replay (waymark --replay FILE) ---
  bool replaying() const { return player_ != nullptr; }
  /// The timeline (nullptr when not replaying): play, pause, speed, seek, steps, loop.
  rec::Player* replayPlayer() { return player_.get(); }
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
  ReplaySnapshot replay() const;

  // --- Remote (waymark --agent URL) ---
  bool remote() const { return robot_->kind() == RobotPort::Kind::kRemote; }
  /// The network link's state: round trip, frames dropped, who holds control.
  RemoteStatus remoteStatus() const;
  /// A service of the remote robot's (/control/take, /control/release, /record/start,
  /// /record/stop, …); its answer goes to the log. False (logged) when it cannot be called.
  bool callRobotService(const std::string& service);
  /// Every robot of the console's (agent_url first, then other_agents), and the one the panels
  /// show and the operator drives; the others are on the map in their colours.
  std::vector<std::string> robots() const;
  int activeRobot() const { return robot_->activeRobot(); }
  void selectRobot(int index);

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
  CameraService& addFedCamera(const std::string& bus_name, const std::string& how, const sim::World& world);
  Status startReplay(cv::Rect2d& bounds, double& robot_radius_m);
  /// Remote (waymark --agent URL): the robot's streams over the network, its commands back.
  Status startRemote(cv::Rect2d& bounds, double& robot_radius_m);
  /// A replayed ceiling frame (recorded at stamp_ns) against what the recording says it
  /// decoded; `gen`: the settings' generation the frame was decoded with (newer settings start
  /// the score again).
  void scoreReplayFrame(uint64_t stamp_ns, const vision::PipelineTrace& trace, const loc::PoseEstimate* pose,
                        double ms, uint64_t gen);
  /// The console's own robot link as a port (on a cable, or the simulator's pty).
  std::unique_ptr<RobotPort> makeLocalRobot();
  /// Opens a hardware camera as a channel of the given role (kGeneric: the role follows from
  /// the mount); errors are logged and no channel is added.
  void addHardwareCamera(const std::string& label, const CameraOptions& o, CameraRole role);
  /// A camera service of the console, with the landmarks its codes are placed by.
  CameraService& addCamera(const std::string& name, CameraRole role);
  void startCameras();  // every camera not yet running; whether one looks up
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
  std::atomic<int> selected_camera_{0};
  std::atomic<bool> paused_{false};

  // Localization and the map, navigation.
  Localization loc_{bus_};
  NavigationService nav_{bus_};

  // The wall-target mission, through its runner (after the robot link it commands).
  MissionRunner mission_{bus_, link_};

  // The robot the console drives: the local link, a remote robot or a replay's refusals (after
  // the services it drives).
  std::unique_ptr<RobotPort> robot_;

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

  // The recorder (a subscriber of the bus's, destroyed before it).
  std::unique_ptr<rec::Recorder> recorder_;
  std::atomic<bool> recording_{false};
  std::string record_error_logged_;
};

}  // namespace waymark::console
