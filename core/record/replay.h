// Re-tuning on a recording: what the recording says a camera decoded and where its codes put the
// robot (then), against what the pipeline decodes on the same frames with other settings (now).
// One score for `waymark-cli replay --bench` and the console's replay.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "bus/topics.h"
#include "record/mcap_reader.h"
#include "record/ros_msgs.h"

namespace waymark::rec {

/// What a recording holds about one camera's results, and the session's poses and events.
struct RecordedResults {
  std::map<uint64_t, std::set<std::string>> codes;  // per frame stamp: the texts decoded then
  std::map<uint64_t, Pose2D> code_pose;             // per frame stamp: the pose its codes gave
  std::map<uint64_t, Pose2D> fused, truth;          // /pose and /sim/ground_truth
  std::vector<std::pair<uint64_t, bus::MissionEvent>> events;
  std::string settings = "unknown";  // the pipeline settings' name then
  long undecodable = 0;              // messages that would not decode
};

/// Reads the results of `camera` ("ceiling_camera") and the poses and events.
Status loadRecordedResults(McapReader& r, const std::string& camera, RecordedResults& out);

/// A camera's channels in a recording: its frames, raw (image_raw) or compressed
/// (image_raw/compressed, by image_transport's convention), and its camera_info.
struct CameraChannels {
  uint16_t image = 0, info = 0;  // 0: not in the recording
  bool raw = false;
  bool ok() const { return image != 0 && info != 0; }
  /// A message of `image` as a frame; false when it would not decode.
  bool decode(const McapMessage& m, Header& h, cv::Mat& frame) const;
};
CameraChannels cameraChannels(const McapReader& r, const std::string& camera);

/// The pose at t, interpolated between the poses around it (none across a gap over 0.5 s).
bool poseAt(const std::map<uint64_t, Pose2D>& poses, uint64_t t, Pose2D& out);

class ReplayScore {
 public:
  explicit ReplayScore(const RecordedResults& then) : then_(then) {}

  /// One frame decoded and localized again: the texts decoded now, the pose they give (if any),
  /// and the time it took. A frame seen again (after a seek) replaces its earlier result.
  void frame(uint64_t stamp, const std::set<std::string>& now,
             const std::optional<Pose2D>& now_pose, double ms);
  /// New settings: the score starts again.
  void clear() { frames_.clear(); }

  struct Summary {
    long frames = 0, codes_then = 0, codes_now = 0, gained = 0, lost = 0, frames_gained = 0,
         frames_lost = 0;
    long localized_then = 0, localized_now = 0;
    double mean_cm_then = 0, max_cm_then = 0, mean_cm_now = 0, max_cm_now = 0;  // against the truth
    double disagree_cm_mean = 0;  // now against the codes' pose then, same frames
    long disagree_n = 0;
    double fused_cm_mean = 0;  // now against the recorded fused pose
    long fused_n = 0;
    double median_ms = 0;
    std::vector<std::pair<uint64_t, std::string>> lost_at;  // frame stamp, code text; in time order
  };
  Summary summary() const;

 private:
  struct FrameScore {
    int then = 0, now = 0, gained = 0;
    std::vector<std::string> lost;
    bool loc_then = false, loc_now = false;
    std::optional<double> err_then, err_now, disagree, fused;  // cm
    double ms = 0;
  };
  const RecordedResults& then_;
  std::map<uint64_t, FrameScore> frames_;
};

}  // namespace waymark::rec
