// The soak: a scripted operator that runs the console on the simulator for a set time, through
// the same paths an operator's hands use (key events into the window, the controller's commands
// behind its buttons), and measures what an operator would feel. It sends random goals, runs
// wall missions, teleops in bursts, presses E-STOP at random moments (from another thread, the
// way a key press arrives while the window may be busy), pulls and spoils the cables and edits
// the pipeline's parameters. Every second it samples the process's RSS and the UI thread's
// worst stall; at the end it writes report.json, report.md, samples.csv and soak.png to its
// folder. `scripts/waymark-dev soak MINUTES` runs it under Xvfb and adds whether it crashed.
#pragma once

#include <atomic>
#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <QObject>
#include <QTimer>

#include "console/console_controller.h"

namespace waymark::gui {

class MainWindow;

struct SoakOptions {
  double minutes = 30;
  std::string out_dir = "soak";
  uint64_t seed = 1;
  /// kFaults: every kind of action, faults and E-STOP presses among them. kCalm: an ordinary
  /// run, no fault injected and no E-STOP: it drives (goals, missions, teleop) and records for
  /// the first half, then the robot stands still; the log must then hold no error and no
  /// warning, since nothing went wrong.
  enum class Script { kFaults, kCalm } script = Script::kFaults;
};

class SoakDriver : public QObject {
  Q_OBJECT
 public:
  SoakDriver(MainWindow& window, console::ConsoleController& controller, SoakOptions options);
  ~SoakDriver() override;
  /// Starts the scripted operator; the window is closed when the time is up and the report written.
  void start();

 private:
  enum Kind { kGoal, kMission, kTeleop, kRobotCable, kLaserCable, kNoise, kParams, kKinds };
  static const char* kindName(int k);
  struct Action {
    Kind kind = kGoal;
    double start = 0, deadline = 0, end_at = 0;
    bool seen_active = false, started = false;
    int collisions_at_start = 0;
    int key = 0;                                      // teleop: the key held
    std::optional<vision::QrPipelineParams> restore;  // params: what to put back
  };
  struct Press {
    double t0 = 0;         // steady s, just before the key event was posted
    bool link_up = false;  // the robot link was connected when the key went down
    double wire_ms = -1;   // key → ESTOP bytes written to the link; -1: not seen
    int source = 0;        // 0 Escape, 1 Space, 2 a click on the E-STOP button
  };
  void step();    // every 100 ms on the UI thread
  void sample();  // every second
  void begin(Kind k);
  void finish(const std::string& outcome);  // the current action is over
  void postKey(int key, bool press);
  void estopLoop();  // its own thread: presses at random moments
  void matchPresses();
  void endSoak();
  void cutAction(const std::string& why);  // ends the current action now (cancel, abort, release)
  bool calm() const { return opt_.script == SoakOptions::Script::kCalm; }
  /// Whether this kind of action is in the script (the calm one injects no fault).
  bool scripted(Kind k) const { return !calm() || k == kGoal || k == kMission || k == kTeleop; }
  void readLog();  // the console's log off the bus: each warning and error, with what ran
  struct Figures;  // the summary the report's three files are written from
  Figures figures() const;
  void writeReport();
  std::string reportJson(const Figures& f) const;
  void plot(const Figures& f) const;
  void writeMarkdown(const Figures& f) const;
  double elapsed() const;
  double limitS(double normal) const;  // an action's time limit, scaled for a short soak

  MainWindow& w_;
  console::ConsoleController& c_;
  SoakOptions opt_;
  std::mt19937_64 rng_;
  QTimer step_timer_, sample_timer_;
  double t0_ = 0;
  bool ended_ = false;
  std::optional<Action> cur_;
  double next_action_at_ = 0;
  int first_cycle_ = 0;  // the first cycle runs every kind once, in order
  std::map<std::string, int> outcomes_[kKinds];
  int started_[kKinds] = {};
  std::vector<std::string> mission_endings_;  // "STATE: reason" of each mission
  int nav_collisions_ = 0;
  int collisions_seen_ = 0;
  std::vector<std::string> collision_notes_;  // when, in what and where each collision happened
  double motors_on_at_ = -1;
  // The log, as the window reads it (/rosout): every warning and error with when, and during what.
  std::shared_ptr<bus::Subscription> log_sub_;
  struct Logged {
    double t;
    bool error;
    std::string during, text;
  };
  std::vector<Logged> logged_;
  int log_lines_ = 0;
  double still_since_ = -1;  // calm: when the robot was left standing (the last action over)
  int relocalized_while_still_ = 0;  // "relocalized" lines after still_since_
  std::string recording_;            // calm: the file recorded in the first half

  // Measurements
  static constexpr double kWarmupS = 5;
  std::vector<double> stalls_;  // every refresh tick's lateness after the warm-up, ms
  double startup_stall_ = 0;
  double second_stall_ = 0;
  std::vector<double> latencies_;  // pipeline latency of the displayed frames sampled
  uint64_t last_frame_seq_ = 0;
  struct Sample {
    double t, rss_mb, stall_ms;
  };
  std::vector<Sample> samples_;
  FILE* csv_ = nullptr;

  std::thread estop_thread_;
  std::atomic<bool> stop_{false};
  std::mutex press_mu_;
  std::vector<Press> pending_, presses_;
  uint64_t estop_seed_ = 0;
  std::atomic<bool> x_keys_{false};  // E-STOP presses through the X server (XTest)
  QWidget* estop_button_ = nullptr;
  std::atomic<uint64_t> estop_button_at_{0};  // the E-STOP button's centre on the screen: x, y
};

}  // namespace waymark::gui
