// waymark --measure S: the window's own figures over S seconds, printed as one JSON line.
#include "gui/measure.h"

#include <cstdio>
#include <string>

#include <QTimer>

#include "common/stats.h"
#include "gui/main_window.h"

namespace waymark::gui {
namespace {

/// --measure --record's figures, as JSON fields to append.
std::string recordingFields(const rec::RecorderStats& before, const rec::RecorderStats& r,
                            double seconds) {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                ", \"record_messages\": %llu, \"record_mb\": %.1f, \"record_mb_per_min\": %.1f, "
                "\"record_dropped\": %llu, \"record_cpu_percent\": %.1f, \"record_images\": "
                "\"%s\", \"record_error\": \"%s\"",
                static_cast<unsigned long long>(r.messages), r.bytes / 1e6,
                r.bytes / 1e6 * 60 / seconds, static_cast<unsigned long long>(before.dropped),
                100 * before.cpu_s / seconds, r.images.c_str(), r.error.c_str());
  return buf;
}

/// A remote console's figures (--measure with --agent), as JSON fields to append.
std::string remoteFields(console::ConsoleController& controller) {
  const console::RemoteStatus rs = controller.drive().remoteStatus();
  size_t live = 0;
  for (const auto& o : controller.map().others) live += o.live;
  char buf[320];
  std::snprintf(buf, sizeof buf,
                ", \"robots\": %zu, \"other_robots_live_on_map\": %zu, \"remote_frames\": %llu, "
                "\"remote_frames_dropped\": %llu, \"remote_rtt_ms\": %.2f, "
                "\"remote_messages_per_s\": %.0f",
                controller.drive().robots().size(), live,
                static_cast<unsigned long long>(rs.frames),
                static_cast<unsigned long long>(rs.frames_dropped), rs.rtt_ms, rs.message_rate);
  return buf;
}

/// The fleet's figures (--measure with --fleet), as JSON fields to append.
std::string fleetFields(console::FleetLink& fleet, double seconds) {
  console::FleetLink::Stats s = fleet.takeStats();
  auto pct = [&](double p) {
    return s.state_latency_ms.empty() ? -1.0 : percentile(s.state_latency_ms, p);
  };
  char buf[320];
  std::snprintf(buf, sizeof buf,
                ", \"fleet_vehicles\": %zu, \"fleet_messages_per_s\": %.1f, \"fleet_states\": %zu, "
                "\"fleet_state_latency_p50_ms\": %.1f, \"fleet_state_latency_p99_ms\": %.1f",
                fleet.vehicles().size(), s.messages / seconds, s.state_latency_ms.size(), pct(50),
                pct(99));
  return buf;
}

}  // namespace

/// --measure S: after the first second (start-up, handshake, first layout, not the steady
/// state), S seconds of the window's own figures printed as one JSON line; then the window closes.
void scheduleMeasure(MainWindow& window, console::ConsoleController& controller, double seconds,
                     bool record) {
  QTimer::singleShot(1000, &window, [&window, &controller, record] {
    window.resetUiStats();
    if (controller.fleet()) controller.fleet()->takeStats();  // from here on
    if (!record) return;
    controller.recorder().startRecording();
  });
  QTimer::singleShot(
      static_cast<int>(1000 + seconds * 1000), &window, [&window, &controller, seconds, record] {
        const auto cam = controller.cameras().camera();
        const auto& ui = window.uiStats();
        std::string extra;
        if (record) {
          const rec::RecorderStats before = controller.recorder().recording();
          controller.recorder().stopRecording();
          extra = recordingFields(before, controller.recorder().recording(), seconds);
        }
        if (controller.remote()) extra += remoteFields(controller);
        if (controller.fleet()) extra += fleetFields(*controller.fleet(), seconds);
        std::printf(
            "{\"seconds\": %.1f, \"camera\": \"%s\", \"width\": %d, \"height\": %d, "
            "\"camera_fps\": %.2f, \"shown_fps\": %.2f, \"pipeline_median_ms\": %.3f, "
            "\"pipeline_max_ms\": %.2f, "
            "\"latency_median_ms\": %.2f, \"latency_max_ms\": %.2f, "
            "\"ui_max_stall_ms\": %.1f, \"ui_stall_p99_ms\": %.0f, \"ui_max_refresh_ms\": %.1f, "
            "\"ui_max_camera_ms\": %.1f, "
            "\"ui_max_devices_ms\": %.1f, \"ui_max_map_ms\": %.1f, \"frames_shown\": %llu, "
            "\"ui_ticks\": %llu, \"simulator\": %s%s}\n",
            seconds, cam.camera.c_str(), cam.image.cols, cam.image.rows, cam.fps,
            ui.frames_shown_per_s, cam.pipeline_median_ms, cam.pipeline_max_ms,
            cam.latency_median_ms, cam.latency_max_ms, ui.max_stall_ms, ui.stallPercentile(99),
            ui.max_refresh_ms, ui.max_camera_ms, ui.max_devices_ms, ui.max_map_ms,
            static_cast<unsigned long long>(ui.frames_shown),
            static_cast<unsigned long long>(ui.ticks),
            controller.options().simulate ? "true" : "false", extra.c_str());
        std::fflush(stdout);
        window.close();
      });
}

}  // namespace waymark::gui
