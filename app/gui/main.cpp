// waymark: the operator console. With no arguments it starts on the built-in simulator (the
// simulated robot and laser behind pseudo-terminals, reached through the same ARCOS and SCIP
// clients a real robot uses, and the simulated cameras). Any hardware option switches to
// hardware; options given once are remembered and offered (in the log); --last uses them.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <deque>
#include <iostream>
#include <memory>
#include <vector>

#include <QApplication>
#include <QCommandLineParser>
#include <QDir>
#include <QScreen>
#include <QSettings>
#include <QStandardPaths>
#include <QTimer>

#include "common/cli_table.h"
#include "common/parse.h"
#include "common/stats.h"
#include "console/token_file.h"
#include "gui/estop_keys.h"
#include "gui/main_window.h"
#include "gui/measure.h"
#include "gui/soak.h"
#include "loc/camera_model.h"
#include "transport/mqtt_client.h"

namespace {

/// Why the console cannot open a window here ("" when it can): Qt's platform plugin would
/// otherwise abort (rc 134, "Reinstalling the application may fix this problem").
std::string displayProblem() {
  if (!qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM") ||
      !qEnvironmentVariableIsEmpty("WAYLAND_DISPLAY"))
    return {};
  return waymark::gui::xDisplayProblem();
}

using namespace waymark;

/// The console's command line: every option, in the order --help lists them.
struct ConsoleCli {
  std::deque<QCommandLineOption> all;  // (a deque: the references below stay valid as it grows)
  const QCommandLineOption& add(QCommandLineOption o) { return all.emplace_back(std::move(o)); }
  /// Every option with --help and --version, as the docs list them.
  std::vector<DocRow> rows() const {
    std::vector<DocRow> r;
    for (const QCommandLineOption& op : all) {
      const QString value = op.valueName().isEmpty() ? QString() : "<" + op.valueName() + ">";
      r.push_back({optionTerm(op.names().front().toStdString(), value.toStdString()),
                   op.description().toStdString()});
    }
    addHelpAndVersionRows(r);
    return r;
  }

  const QCommandLineOption& robot =
      add({"robot", "Robot serial port (ARCOS), a pty, or tcp:HOST:PORT.", "port"});
  const QCommandLineOption& baud =
      add({"baud", "Robot baud rate (default 9600; the handshake tries others).", "rate", "9600"});
  const QCommandLineOption& robot_model =
      add({"robot-model",
           "Robot model to convert with (p3dx-sh, p3dx, p3at, amigo, …; default: the subtype the "
           "robot reports).",
           "name"});
  const QCommandLineOption& robot_params =
      add({"robot-params", "Robot parameter file (.p, the standard Pioneer format) over the model.",
           "file"});
  const QCommandLineOption& laser = add({"laser", "Laser serial port (SCIP 2.0).", "port"});
  const QCommandLineOption& ceiling_cam =
      add({"ceiling-camera",
           "Upward camera (localization): /dev/videoN, an index, a video file or an image folder.",
           "source"});
  const QCommandLineOption& ceiling_info =
      add({"ceiling-camera-info", "ROS camera_info YAML of the upward camera.", "file"});
  const QCommandLineOption& ceiling_mount =
      add({"ceiling-mount",
           "Upward camera mount x,y,z,roll,pitch,yaw (m, deg). Default 0,0,0.60,0,0,90.", "pose"});
  const QCommandLineOption& ceiling_controls = add(
      {"ceiling-camera-controls",
       "V4L2 controls of the upward camera: size=WxH,fps=F,exposure=auto|MS,gain=G,focus=auto|V.",
       "spec"});
  const QCommandLineOption& front_cam =
      add({"front-camera", "Forward camera (wall-target mission): source as for --ceiling-camera.",
           "source"});
  const QCommandLineOption& front_info =
      add({"front-camera-info", "ROS camera_info YAML of the forward camera.", "file"});
  const QCommandLineOption& front_mount =
      add({"front-mount",
           "Forward camera mount x,y,z,roll,pitch,yaw. Default 0.20,0,0.35,-90,0,-90.", "pose"});
  const QCommandLineOption& front_controls =
      add({"front-camera-controls",
           "V4L2 controls of the forward camera, as for --ceiling-camera-controls.", "spec"});
  const QCommandLineOption& camera =
      add({"camera",
           "A single camera whose role follows from its mount: /dev/videoN, an index, a video file "
           "or an image folder.",
           "source"});
  const QCommandLineOption& info =
      add({"camera-info", "ROS camera_info YAML of the camera.", "file"});
  const QCommandLineOption& mount =
      add({"mount",
           "Camera mount x,y,z,roll,pitch,yaw (m, deg; REP-103). Default 0,0,0.60,0,0,90 (upward).",
           "pose"});
  const QCommandLineOption& laser_mount =
      add({"laser-mount", "Laser mount x,y,z,roll,pitch,yaw. Default 0.15,0,0.30,0,0,0.", "pose"});
  const QCommandLineOption& landmarks =
      add({"landmarks", "Landmark map YAML (landmarks: [{id, x, y, yaw, size}]).", "file"});
  const QCommandLineOption& ceiling =
      add({"ceiling-height-m", "Ceiling height, m (default 2.45).", "m"});
  const QCommandLineOption& world =
      add({"world", "Simulator: world file (default: the built-in world).", "file"});
  const QCommandLineOption& sim_ceiling =
      add({"sim-ceiling-size",
           "Simulator: the ceiling camera's size, WxH (e.g. 1280x960 or 1920x1080), behind the "
           "world's lens.",
           "WxH"});
  const QCommandLineOption& speed =
      add({"sim-speed", "Simulator: speed factor against real time (default 1).", "x", "1"});
  const QCommandLineOption& simulate = add(
      {"simulator", "Run on the built-in simulator (what no option does too; kept for scripts)."});
  const QCommandLineOption& last =
      add({"last",
           "Start on the hardware remembered from the last run that named some (its robot, "
           "laser and cameras); options given as well override it. Without --last the "
           "remembered hardware is only offered, in the log."});
  const QCommandLineOption& forget =
      add({"forget-hardware", "Forget remembered hardware options."});
  const QCommandLineOption& fps = add({"fps", "Camera frame rate (default 30).", "fps", "30"});
  const QCommandLineOption& record_dir =
      add({"record-dir",
           "Where the Record button writes its MCAP files (default ~/waymark-recordings).", "dir"});
  const QCommandLineOption& record_images = add(
      {"record-images", "How recordings keep frames: raw, png (lossless, the default) or jpeg[:Q].",
       "mode", "png"});
  const QCommandLineOption& record_min_free =
      add({"record-min-free",
           "Free disk (MB) below which a recording does not start, or stops with a whole file "
           "(default 256).",
           "mb", "256"});
  const QCommandLineOption& record_measure =
      add({"record",
           "With --measure: record every stream while measuring, and add the recording's "
           "figures (MB, drops, CPU)."});
  const QCommandLineOption& measure =
      add({"measure",
           "Run for S seconds, print frame rate, latency and the worst UI-thread stall as JSON, "
           "and exit.",
           "s"});
  const QCommandLineOption& soak =
      add({"soak",
           "Simulator: a scripted operator for M minutes (goals, missions, teleop, E-STOPs, "
           "cable pulls, parameter edits); writes report.json, report.md, samples.csv and "
           "soak.png, and exits.",
           "minutes"});
  const QCommandLineOption& soak_out =
      add({"soak-out", "Where --soak writes its report (default soak).", "dir", "soak"});
  const QCommandLineOption& soak_seed =
      add({"soak-seed", "The scripted operator's random seed (default 1).", "n", "1"});
  const QCommandLineOption& soak_script =
      add({"soak-script",
           "What --soak does: faults (the default: every action, cable pulls, noise and "
           "E-STOPs among them) or calm (goals, missions and teleop, the first minute recorded, "
           "no fault; the robot stands still for the second half; the report lists every "
           "warning and error logged).",
           "name", "faults"});
  const QCommandLineOption& replay =
      add({"replay",
           "Open the console on a recording (MCAP): a timeline to play, seek, step and loop, the "
           "pipeline re-run on its frames with the settings of now, and the score against what "
           "was decoded then. Robot commands are disabled. --world names the recording's world.",
           "file"});
  const QCommandLineOption& agent =
      add({"agent",
           "Attach to a robot over the Foxglove WebSocket protocol: waymark-agent, or a ROS 2 "
           "robot's foxglove_bridge (ws://HOST:PORT[/?token=T]). Repeated: several robots on one "
           "map, the first shown and driven until another is picked. --world names the world of "
           "their codes.",
           "url"});
  const QCommandLineOption& token =
      add({"token",
           "With --agent: the agent's control token (without it the console only watches). It "
           "shows in ps to every local user: --token-file keeps it private.",
           "token"});
  const QCommandLineOption& token_file =
      add({"token-file",
           "With --agent: read the control token from FILE (only its owner may read it).", "file"});
  const QCommandLineOption& tls_ca =
      add({"tls-ca",
           "With --agent wss://…: trust the agent's certificate as signed by this CA (PEM; or "
           "the agent's self-signed certificate itself).",
           "file"});
  const QCommandLineOption& tls_fingerprint =
      add({"tls-fingerprint",
           "With --agent wss://…: trust only the agent certificate with this SHA-256 fingerprint "
           "(as openssl x509 -fingerprint -sha256 prints it).",
           "sha256"});
  const QCommandLineOption& agent_topics =
      add({"agent-topics",
           "With --agent: the robot's topics when not Waymark's, e.g. "
           "odom=/wheel/odom,scan=/base_scan,ceiling=/up_camera/image_raw,front=/front_camera/"
           "image_raw/compressed,cmd_vel=/cmd_vel.",
           "spec"});
  const QCommandLineOption& fleet =
      add({"fleet",
           "Also watch every VDA 5050 vehicle on this MQTT broker (mqtt://HOST[:PORT], mqtts:// "
           "for TLS): on the map with its order, in the Fleet panel with its state; pause, "
           "resume, cancel, and orders through points clicked on the map.",
           "url"});
  const QCommandLineOption& fleet_ca = add(
      {"fleet-ca", "With --fleet mqtts://…: the CA of the broker's certificate (PEM).", "file"});
  const QCommandLineOption& fleet_interface =
      add({"fleet-interface",
           "With --fleet: the VDA 5050 interface name, the topics' first level "
           "(default uagv).",
           "name", "uagv"});
};

/// The hardware options, given or remembered: one row each for where it is read from and saved
/// to (QSettings "hardware/KEY").
struct HardwareRow {
  const QCommandLineOption& option;
  const char* key;
  std::string& value;
};

std::vector<HardwareRow> hardwareRows(const ConsoleCli& o, console::ConsoleOptions& opt) {
  return {{o.robot, "robot", opt.robot_port},
          {o.laser, "laser", opt.laser_port},
          {o.camera, "camera", opt.camera},
          {o.info, "camera_info", opt.camera_info_path},
          {o.mount, "mount", opt.mount},
          {o.laser_mount, "laser_mount", opt.laser_mount},
          {o.landmarks, "landmarks", opt.landmarks_path},
          {o.ceiling_cam, "ceiling_camera", opt.ceiling_camera.source},
          {o.ceiling_info, "ceiling_camera_info", opt.ceiling_camera.info_path},
          {o.ceiling_mount, "ceiling_mount", opt.ceiling_camera.mount},
          {o.ceiling_controls, "ceiling_camera_controls", opt.ceiling_camera.controls},
          {o.front_cam, "front_camera", opt.front_camera.source},
          {o.front_info, "front_camera_info", opt.front_camera.info_path},
          {o.front_mount, "front_mount", opt.front_camera.mount},
          {o.front_controls, "front_camera_controls", opt.front_camera.controls}};
}

/// Hardware: what was given, else (with --last) what was remembered, else the default; what was
/// given is remembered for the next start. On the simulator, the robot model and parameters only.
void pickHardware(const QCommandLineParser& cli, const ConsoleCli& o, QSettings& settings,
                  bool hw_given, console::ConsoleOptions& opt) {
  const bool last = cli.isSet(o.last);
  auto pick = [&](const QCommandLineOption& op, const char* key, const QString& def = {}) {
    if (cli.isSet(op)) return cli.value(op);
    return last ? settings.value(QString("hardware/") + key, def).toString() : def;
  };
  const bool hardware = !opt.simulate && opt.replay_path.empty() && opt.agent_url.empty();
  if (hardware) {
    for (const HardwareRow& r : hardwareRows(o, opt))
      r.value = pick(r.option, r.key, QString::fromStdString(r.value)).toStdString();
    opt.baud = pick(o.baud, "baud", "9600").toInt();
  }
  // On the simulator these make the simulated robot that model, too.
  opt.robot_model = pick(o.robot_model, "robot_model").toStdString();
  opt.robot_params = pick(o.robot_params, "robot_params").toStdString();
  if (!hardware || !hw_given) return;
  settings.setValue("hardware/remember", true);
  settings.setValue("hardware/baud", opt.baud);
  settings.setValue("hardware/robot_model", QString::fromStdString(opt.robot_model));
  settings.setValue("hardware/robot_params", QString::fromStdString(opt.robot_params));
  for (const HardwareRow& r : hardwareRows(o, opt))
    settings.setValue(QString("hardware/") + r.key, QString::fromStdString(r.value));
}

/// Every numeric option read strictly: the whole text a number inside its range (Qt's toDouble()
/// would make "fast" 0 and "30fps" 0). 0, or 2 after saying which option cannot be read.
int refuseBadNumbers(const QCommandLineParser& cli, const ConsoleCli& o) {
  struct Range {
    const QCommandLineOption& op;
    double lo, hi;
    bool whole;
  };
  const Range ranges[] = {{o.baud, 300, 4000000, true},       {o.ceiling, 0.5, 20, false},
                          {o.speed, 0.01, 100, false},        {o.fps, 1, 240, true},
                          {o.record_min_free, 0, 1e7, false}, {o.measure, 0.1, 1e6, false},
                          {o.soak, 0.01, 1e5, false},         {o.soak_seed, 0, 1e18, true}};
  for (const Range& r : ranges) {
    if (!cli.isSet(r.op)) continue;
    const std::string v = cli.value(r.op).toStdString();
    double d = 0;
    if (parseDouble(v, r.lo, r.hi, d) && (!r.whole || d == std::floor(d))) continue;
    std::fprintf(stderr, "waymark: --%s takes %s%g to %g, not '%s'\n",
                 r.op.names().front().toStdString().c_str(), r.whole ? "a whole number " : "", r.lo,
                 r.hi, v.c_str());
    return 2;
  }
  return 0;
}

/// The mounts and the agents' URLs read strictly; 0, or 2 after saying which cannot be read.
int refuseBadSpecs(const QCommandLineParser& cli, const ConsoleCli& o) {
  for (const QCommandLineOption* op :
       {&o.mount, &o.ceiling_mount, &o.front_mount, &o.laser_mount}) {
    if (!cli.isSet(*op)) continue;
    loc::Mount m;
    if (const Status st = loc::parseMount(cli.value(*op).toStdString(), m); !st) {
      std::fprintf(stderr, "waymark: --%s: %s\n", op->names().front().toStdString().c_str(),
                   st.text().c_str());
      return 2;
    }
  }
  for (const QString& url : cli.values(o.agent))
    if (!url.startsWith("ws://") && !url.startsWith("wss://")) {
      std::fprintf(stderr, "waymark: --agent takes ws://HOST:PORT or wss://HOST:PORT, not '%s'\n",
                   url.toStdString().c_str());
      return 2;
    }
  if (cli.isSet(o.fleet)) {
    std::string host;
    uint16_t port = 0;
    bool tls = false;
    if (const std::string why =
            dev::parseMqttUrl(cli.value(o.fleet).toStdString(), host, port, tls);
        !why.empty()) {
      std::fprintf(stderr, "waymark: --fleet %s\n", why.c_str());
      return 2;
    }
  }
  return 0;
}

/// The remembered hardware, in a line for the log ("" when none is).
std::string rememberedHardware(QSettings& settings) {
  if (!settings.value("hardware/remember", false).toBool()) return {};
  std::string what;
  for (const char* key : {"robot", "laser", "camera", "ceiling_camera", "front_camera"}) {
    const QString v = settings.value(QString("hardware/") + key).toString();
    if (!v.isEmpty()) what += (what.empty() ? "" : ", ") + std::string(key) + " " + v.toStdString();
  }
  return what;
}

/// The console's options from its command line (and, with --last, the remembered hardware); 0,
/// or the exit code for an option that cannot be used (said on stderr). `offered`: the
/// remembered hardware not used, for the log.
int readOptions(const QCommandLineParser& cli, const ConsoleCli& o, console::ConsoleOptions& opt,
                std::string& offered) {
  if (const int rc = refuseBadNumbers(cli, o); rc != 0) return rc;
  if (const int rc = refuseBadSpecs(cli, o); rc != 0) return rc;
  QSettings settings;
  if (cli.isSet(o.forget)) settings.remove("hardware");
  const bool hw_given = cli.isSet(o.robot) || cli.isSet(o.laser) || cli.isSet(o.camera) ||
                        cli.isSet(o.ceiling_cam) || cli.isSet(o.front_cam);
  const std::string remembered = rememberedHardware(settings);
  if (cli.isSet(o.last) && remembered.empty()) {
    std::fprintf(stderr,
                 "waymark: --last: no hardware is remembered (a run with --robot, --laser or a "
                 "camera option remembers it)\n");
    return 2;
  }
  opt.replay_path = cli.value(o.replay).toStdString();
  const QStringList agents = cli.values(o.agent);
  for (int i = 0; i < agents.size(); ++i)
    (i == 0 ? opt.agent_url : opt.other_agents.emplace_back()) = agents[i].toStdString();
  opt.agent_token = cli.value(o.token).toStdString();
  if (cli.isSet(o.token_file)) {
    std::string why;
    if (!console::readTokenFile(cli.value(o.token_file).toStdString(), opt.agent_token, why)) {
      std::fprintf(stderr, "waymark: --token-file: %s\n", why.c_str());
      return 2;
    }
  }
  opt.agent_tls_ca = cli.value(o.tls_ca).toStdString();
  opt.agent_tls_fingerprint = cli.value(o.tls_fingerprint).toStdString();
  opt.agent_topics = cli.value(o.agent_topics).toStdString();
  opt.fleet_url = cli.value(o.fleet).toStdString();
  opt.fleet_ca = cli.value(o.fleet_ca).toStdString();
  opt.fleet_interface = cli.value(o.fleet_interface).toStdString();
  opt.simulate = opt.replay_path.empty() && opt.agent_url.empty() &&
                 (cli.isSet(o.simulate) || (!hw_given && !cli.isSet(o.last)));
  if (opt.simulate && !remembered.empty()) offered = remembered;
  pickHardware(cli, o, settings, hw_given, opt);
  if (cli.isSet(o.ceiling)) opt.ceiling_height_m = cli.value(o.ceiling).toDouble();
  opt.world_path = cli.value(o.world).toStdString();
  opt.sim_ceiling_size = cli.value(o.sim_ceiling).toStdString();
  opt.last_good_dir =
      (QStandardPaths::writableLocation(QStandardPaths::AppDataLocation) + "/last-good")
          .toStdString();
  opt.record_dir = cli.isSet(o.record_dir)
                       ? cli.value(o.record_dir).toStdString()
                       : (QDir::homePath() + "/waymark-recordings").toStdString();
  opt.record_images = cli.value(o.record_images).toStdString();
  opt.record_min_free_mb = cli.value(o.record_min_free).toDouble();
  if (rec::ImageRecording ir; !rec::parseImageRecording(opt.record_images, ir)) {
    std::fprintf(stderr,
                 "waymark: --record-images takes raw, png, jpeg or jpeg:Q (Q 1-100), not '%s'\n",
                 opt.record_images.c_str());
    return 2;
  }
  opt.sim_speed = cli.value(o.speed).toDouble();
  opt.camera_fps = cli.value(o.fps).toInt();
  if (cli.isSet(o.soak) && !opt.simulate) {
    std::cerr << "waymark: --soak runs on the simulator only (add --simulator)\n";
    return 2;
  }
  return 0;
}

/// --soak's options (its minutes were read with the other numbers); 0, or 2 after saying why.
int readSoakOptions(const QCommandLineParser& cli, const ConsoleCli& o, gui::SoakOptions& so) {
  so.minutes = cli.value(o.soak).toDouble();
  so.out_dir = cli.value(o.soak_out).toStdString();
  so.seed = cli.value(o.soak_seed).toULongLong();
  const QString script = cli.value(o.soak_script);
  if (script != "faults" && script != "calm") {
    std::fprintf(stderr, "waymark: --soak-script takes faults or calm, not '%s'\n",
                 script.toStdString().c_str());
    return 2;
  }
  so.script =
      script == "calm" ? gui::SoakOptions::Script::kCalm : gui::SoakOptions::Script::kFaults;
  return 0;
}

/// The command line read into `cli`: -1 to go on, or the status to exit with (0 after --help,
/// --version or --help-options; 2 after a usage error, said on stderr).
int parseCommandLine(QCommandLineParser& cli, const ConsoleCli& o, const QCoreApplication& app) {
  cli.setApplicationDescription(
      "Waymark operator console for QR-guided mobile robots. With no hardware option it runs on "
      "the built-in simulator (ARCOS robot and SCIP 2.0 laser over pseudo-terminals).");
  cli.addHelpOption();
  cli.addVersionOption();
  for (const QCommandLineOption& op : o.all) cli.addOption(op);
  // The table as the man page and the README list it (scripts/gen-option-docs).
  QCommandLineOption doc_format("help-options", "The options as roff or markdown.", "format");
  doc_format.setFlags(QCommandLineOption::HiddenFromHelp);
  cli.addOption(doc_format);
  // Parsed here rather than by process(), which exits with 1 on an unknown option: a value the
  // console cannot read is a usage error, 2, as in every other tool.
  if (!cli.parse(app.arguments())) {
    std::fprintf(stderr, "waymark: %s (waymark --help lists the options)\n",
                 cli.errorText().toStdString().c_str());
    return 2;
  }
  if (cli.isSet("help") || cli.isSet("help-all")) cli.showHelp(0);
  if (cli.isSet("version")) cli.showVersion();
  if (!cli.positionalArguments().isEmpty()) {
    std::fprintf(stderr, "waymark: unexpected argument '%s' (waymark --help lists the options)\n",
                 cli.positionalArguments().front().toStdString().c_str());
    return 2;
  }
  if (cli.isSet(doc_format))
    return printRows(o.rows(), cli.value(doc_format).toStdString(), "waymark", std::cout,
                     std::cerr);
  return -1;
}

}  // namespace

int main(int argc, char** argv) {
  // --help and --version need no display: answer them from a core application, before the
  // GUI's platform plugin would refuse to start without one.
  bool info_only = false;
  for (int i = 1; i < argc; ++i) {
    for (const char* o : {"-h", "--help", "-?", "--help-all", "-v", "--version", "--help-options"})
      info_only = info_only || std::strcmp(argv[i], o) == 0;
    info_only = info_only || std::strncmp(argv[i], "--help-options=", 15) == 0;
  }
  if (!info_only) {
    if (const std::string why = displayProblem(); !why.empty()) {
      std::fprintf(stderr,
                   "waymark: %s. Run it in a desktop session, over ssh -X, under xvfb-run, or with "
                   "QT_QPA_PLATFORM=offscreen; waymark-cli works without a display.\n",
                   why.c_str());
      return 2;
    }
  }
  std::unique_ptr<QCoreApplication> core;
  if (info_only)
    core = std::make_unique<QCoreApplication>(argc, argv);
  else
    core = std::make_unique<QApplication>(argc, argv);
  QCoreApplication& app = *core;
  Q_INIT_RESOURCE(waymark);  // the resources live in a static library
  QApplication::setApplicationName("waymark");
  QApplication::setOrganizationName("waymark");
  QApplication::setApplicationVersion("0.1.0");
  if (!info_only) QApplication::setWindowIcon(QIcon(":/waymark.svg"));

  QCommandLineParser cli;
  const ConsoleCli o;
  if (const int rc = parseCommandLine(cli, o, app); rc >= 0) return rc;
  console::ConsoleOptions opt;
  std::string offered;
  if (const int rc = readOptions(cli, o, opt, offered); rc != 0) return rc;
  gui::SoakOptions soak;
  if (const int rc = readSoakOptions(cli, o, soak); rc != 0) return rc;

  console::ConsoleController controller(opt);
  const Status st = controller.start();
  if (!st) {
    std::cerr << "waymark: " << st.text() << "\n";
    return 1;
  }
  if (!offered.empty()) {
    const std::string line = "on the simulator; the last hardware (" + offered +
                             ") is remembered: waymark --last starts on it";
    std::fprintf(stderr, "waymark: %s\n", line.c_str());
    controller.log(console::LogLine::kInfo, line);
  }
  gui::MainWindow window(controller);
  const QScreen* primary = QGuiApplication::primaryScreen();
  const QRect screen = primary ? primary->availableGeometry() : QRect(0, 0, 1600, 1000);
  const QSize fit(std::min(1600, screen.width()), std::min(1000, screen.height()));
  window.resize(fit);
  window.show();
  // Before it is shown the window's layout still holds its panels' full heights, and the resize
  // above may be refused in part; once shown, the panels' docks scroll, and the window fits.
  QTimer::singleShot(0, &window, [&window, fit] {
    if (window.height() > fit.height() || window.width() > fit.width())
      window.resize(std::min(window.width(), fit.width()), std::min(window.height(), fit.height()));
  });
  if (cli.isSet(o.measure))
    gui::scheduleMeasure(window, controller, cli.value(o.measure).toDouble(),
                         cli.isSet(o.record_measure));
  std::unique_ptr<gui::SoakDriver> soak_driver;
  if (cli.isSet(o.soak)) {
    soak_driver = std::make_unique<gui::SoakDriver>(window, controller, soak);
    soak_driver->start();
  }
  const int rc = app.exec();
  soak_driver.reset();
  controller.shutdown();
  return rc;
}
