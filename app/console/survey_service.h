// The console's Survey mode: while the robot drives, every ceiling frame's codes and the odometry
// at its exposure go into a survey (core/survey), solved again every two seconds on a thread of
// its own. The window shows each code with its uncertainty and says what still needs views; Save
// writes the landmark map, Use makes localization run on it (and the map check starts again).
#pragma once

#include <condition_variable>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "common/status.h"
#include "console/localization.h"
#include "console/robot_link.h"
#include "survey/survey.h"

namespace waymark::console {

class SurveyService {
 public:
  SurveyService(Localization& loc, std::function<void(LogLine::Level, const std::string&)> log);
  ~SurveyService();
  SurveyService(const SurveyService&) = delete;
  SurveyService& operator=(const SurveyService&) = delete;

  /// A new survey: the frames so far are dropped.
  void start();
  /// No more frames; the last result stays (to save or use).
  void stop();
  bool active() const;
  /// An odometry reading: kept ten times a second, so that the survey follows the path between
  /// the codes' frames (a U-turn's half turn is not its chord's).
  void odometry(double t, const loc::Pose2D& odom);
  /// A ceiling frame's codes (from a camera's thread), at exposure time t.
  void frame(double t, const std::vector<loc::CodeObservation>& codes, const loc::CameraInfo& cam,
             const loc::Mount& mount, double ceiling_height_m);

  struct View {
    bool active = false;
    int frames = 0;  // code frames kept (at most ten a second)
    int frames_without_odometry = 0;
    double span_s = 0;         // from the first frame kept to the last
    double solved_ago_s = -1;  // < 0: not solved yet
    bool settled = false;      // stopped, and the result holds every frame kept
    std::optional<survey::SurveyResult> result;
    std::string anchor;  // what fixes the frame
  };
  View view() const;
  /// Writes the surveyed map (YAML, with each code's σ).
  Status save(const std::string& path) const;
  /// Localization runs on the surveyed map from now on.
  Status use();

 private:
  void run();
  Localization& loc_;
  std::function<void(LogLine::Level, const std::string&)> log_;
  mutable std::mutex mu_;
  std::condition_variable cv_;
  bool active_ = false, dirty_ = false, quit_ = false;
  std::vector<survey::Frame> frames_;  // code frames and odometry frames, as they came
  double last_odometry_t_ = -1e300, last_code_t_ = -1e300;
  int code_frames_ = 0;
  int no_odometry_ = 0;
  survey::SurveyParams params_;
  std::string anchor_;
  std::optional<survey::SurveyResult> result_;
  double solved_at_ = -1;
  size_t solved_frames_ = 0;  // frames_.size() the result was solved from
  uint64_t generation_ = 0;   // bumped by start(): a solve of older frames is dropped
  std::thread thread_;
};

}  // namespace waymark::console
