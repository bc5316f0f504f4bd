// The soak's report (soak.h): its figures computed once from what the run kept, then written as
// report.json, report.md and soak.png.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include <QImage>
#include <QPainter>

#include "common/json.h"
#include "common/stats.h"
#include "gui/main_window.h"
#include "gui/soak.h"

namespace waymark::gui {

struct SoakDriver::Figures {
  std::vector<double> wire;  // E-STOP key or button to wire, ms
  int missed_with_link = 0, missed_without_link = 0;
  int by_source[3] = {};
  double rss_at_1min = 0, rss_max_after = 0, rss_last = 0, growth = 0;
  double stall_p99 = 0, stall_max = 0, lat_p99 = 0, lat_med = 0;
  double w_med = 0, w_p99 = 0, w_max = 0;
  bool every_mission_said = true;
  int log_errors = 0, log_warnings = 0;
  double still_s = 0;  // calm: how long the robot stood at the end
};

SoakDriver::Figures SoakDriver::figures() const {
  Figures f;
  std::vector<double>& wire = f.wire;
  for (const auto& p : presses_) {
    ++f.by_source[p.source];
    if (p.wire_ms >= 0)
      wire.push_back(p.wire_ms);
    else
      (p.link_up ? f.missed_with_link : f.missed_without_link)++;
  }
  for (const auto& s : samples_) {
    if (s.t <= 60)
      f.rss_at_1min = s.rss_mb;
    else
      f.rss_max_after = std::max(f.rss_max_after, s.rss_mb);
    f.rss_last = s.rss_mb;
  }
  if (f.rss_at_1min == 0 && !samples_.empty()) f.rss_at_1min = samples_.front().rss_mb;
  f.growth = f.rss_max_after > 0 ? f.rss_max_after - f.rss_at_1min : 0;
  f.stall_p99 = percentile(stalls_, 99);
  f.stall_max = stalls_.empty() ? 0 : *std::max_element(stalls_.begin(), stalls_.end());
  f.lat_p99 = percentile(latencies_, 99);
  f.lat_med = median(latencies_);
  f.w_med = median(wire);
  f.w_p99 = percentile(wire, 99);
  f.w_max = wire.empty() ? 0 : *std::max_element(wire.begin(), wire.end());
  for (const auto& e : mission_endings_) {
    const bool ended = e.rfind("DONE:", 0) == 0 || e.rfind("FAILED:", 0) == 0;
    const bool reason = e.find(": ") + 2 < e.size();
    f.every_mission_said = f.every_mission_said && ended && reason;  // DONE says what it did
  }
  for (const auto& l : logged_) (l.error ? f.log_errors : f.log_warnings)++;
  if (still_since_ >= 0) f.still_s = elapsed() - still_since_;
  return f;
}

std::string SoakDriver::reportJson(const Figures& f) const {
  std::ostringstream js;
  js << "{\"minutes\": " << jsonNumber(opt_.minutes, 2) << ", \"seed\": " << opt_.seed
     << ", \"samples\": " << samples_.size() << ", \"ui_ticks\": " << stalls_.size()
     << ", \"rss_mb_at_1min\": " << jsonNumber(f.rss_at_1min, 1)
     << ", \"rss_mb_max_after_1min\": " << jsonNumber(f.rss_max_after, 1)
     << ", \"rss_mb_last\": " << jsonNumber(f.rss_last, 1)
     << ", \"rss_growth_mb\": " << jsonNumber(f.growth, 1)
     << ", \"ui_stall_startup_ms\": " << jsonNumber(startup_stall_, 1)
     << ", \"ui_stall_p99_ms\": " << jsonNumber(f.stall_p99, 1)
     << ", \"ui_stall_max_ms\": " << jsonNumber(f.stall_max, 1)
     << ", \"ui_max_refresh_ms\": " << jsonNumber(w_.uiStats().max_refresh_ms, 1)
     << ", \"ui_max_camera_ms\": " << jsonNumber(w_.uiStats().max_camera_ms, 1)
     << ", \"ui_max_devices_ms\": " << jsonNumber(w_.uiStats().max_devices_ms, 1)
     << ", \"ui_max_map_ms\": " << jsonNumber(w_.uiStats().max_map_ms, 1)
     << ", \"pipeline_latency_median_ms\": " << jsonNumber(f.lat_med, 2)
     << ", \"pipeline_latency_p99_ms\": " << jsonNumber(f.lat_p99, 2)
     << ", \"latency_samples\": " << latencies_.size()
     << ", \"estop_keys\": " << jsonString(x_keys_ ? "X server (XTest)" : "posted to the window")
     << ", \"estop_keys_direct\": " << (w_.estopKeysDirect() ? "true" : "false")
     << ", \"estop_presses\": " << presses_.size()
     << ", \"estop_button_clicks\": " << f.by_source[2] << ", \"estop_on_wire\": " << f.wire.size()
     << ", \"estop_missed_link_up\": " << f.missed_with_link
     << ", \"estop_missed_link_down\": " << f.missed_without_link
     << ", \"estop_wire_median_ms\": " << jsonNumber(f.w_med, 2)
     << ", \"estop_wire_p99_ms\": " << jsonNumber(f.w_p99, 2)
     << ", \"estop_wire_max_ms\": " << jsonNumber(f.w_max, 2)
     << ", \"nav_collisions\": " << nav_collisions_
     << ", \"collisions_total\": " << c_.sim().simCollisions()
     << ", \"every_mission_ended_with_reason\": " << (f.every_mission_said ? "true" : "false")
     << ", \"script\": " << jsonString(calm() ? "calm" : "faults")
     << ", \"log_lines\": " << log_lines_ << ", \"log_errors\": " << f.log_errors
     << ", \"log_warnings\": " << f.log_warnings << ", \"still_s\": " << jsonNumber(f.still_s, 1)
     << ", \"relocalized_while_still\": " << relocalized_while_still_;
  if (calm()) {
    const rec::RecorderStats r = c_.recorder().recording();
    js << ", \"recording\": {\"path\": " << jsonString(recording_)
       << ", \"messages\": " << (recording_.empty() ? 0 : r.messages)
       << ", \"mb\": " << jsonNumber(recording_.empty() ? 0 : r.bytes / 1e6, 1)
       << ", \"dropped\": " << (recording_.empty() ? 0 : r.dropped)
       << ", \"error\": " << jsonString(recording_.empty() ? "not started" : r.error) << "}";
  }
  js << ", \"logged\": [";
  for (size_t i = 0; i < logged_.size(); ++i) {
    char at[32];
    std::snprintf(at, sizeof at, "%.1f", logged_[i].t);
    js << (i ? ", " : "") << "{\"t\": " << at
       << ", \"level\": " << jsonString(logged_[i].error ? "error" : "warning")
       << ", \"during\": " << jsonString(logged_[i].during)
       << ", \"text\": " << jsonString(logged_[i].text) << "}";
  }
  js << "]";
  js << ", \"actions\": {";
  for (int k = 0; k < kKinds; ++k) {
    js << (k ? ", " : "") << jsonString(kindName(k)) << ": {\"started\": " << started_[k];
    for (const auto& [o, n] : outcomes_[k]) js << ", " << jsonString(o) << ": " << n;
    js << "}";
  }
  js << "}, \"missions\": [";
  for (size_t i = 0; i < mission_endings_.size(); ++i)
    js << (i ? ", " : "") << jsonString(mission_endings_[i]);
  js << "], \"collisions\": [";
  for (size_t i = 0; i < collision_notes_.size(); ++i)
    js << (i ? ", " : "") << jsonString(collision_notes_[i]);
  js << "]}\n";
  return js.str();
}

/// The plot: RSS and the worst UI stall of each second, over time.
void SoakDriver::plot(const Figures& f) const {
  QImage img(1200, 700, QImage::Format_RGB32);
  img.fill(Qt::white);
  {
    QPainter p(&img);
    p.setRenderHint(QPainter::Antialiasing);
    const double tmax = samples_.empty() ? 1 : std::max(1.0, samples_.back().t);
    auto panel = [&](int top, int height, const QString& title, double ymax, auto value,
                     const std::vector<double>& marks) {
      const QRect r(80, top, 1080, height);
      p.setPen(Qt::black);
      p.drawRect(r);
      p.drawText(r.left(), top - 8, title);
      for (int i = 0; i <= 4; ++i) {
        const int y = r.bottom() - i * r.height() / 4;
        p.setPen(QColor(220, 220, 220));
        p.drawLine(r.left(), y, r.right(), y);
        p.setPen(Qt::black);
        p.drawText(10, y + 4, QString::number(ymax * i / 4, 'f', 0));
      }
      p.setPen(QPen(QColor(200, 0, 0), 1, Qt::DashLine));
      for (double m : marks) {
        const int y = r.bottom() - int(m / ymax * r.height());
        p.drawLine(r.left(), y, r.right(), y);
      }
      p.setPen(QPen(QColor(0, 70, 160), 1.5));
      QPointF last;
      for (size_t i = 0; i < samples_.size(); ++i) {
        const QPointF q(r.left() + samples_[i].t / tmax * r.width(),
                        r.bottom() - std::min(1.0, value(samples_[i]) / ymax) * r.height());
        if (i) p.drawLine(last, q);
        last = q;
      }
    };
    double rss_top = 0, stall_top = 100;
    for (const auto& s : samples_)
      rss_top = std::max(rss_top, s.rss_mb), stall_top = std::max(stall_top, s.stall_ms);
    rss_top = std::ceil(rss_top * 1.1 / 50) * 50;
    stall_top = std::ceil(stall_top * 1.1 / 100) * 100;
    panel(40, 260,
          QString("RSS, MB (growth after the first minute %1 MB)").arg(f.growth, 0, 'f', 1),
          std::max(50.0, rss_top), [](const Sample& s) { return s.rss_mb; }, {});
    panel(360, 260,
          QString("worst UI-thread stall of each second, ms (p99 %1, max %2; dashed: 33 and 100)")
              .arg(f.stall_p99, 0, 'f', 1)
              .arg(f.stall_max, 0, 'f', 0),
          stall_top, [](const Sample& s) { return s.stall_ms; }, {33.0, 100.0});
    p.setPen(Qt::black);
    p.drawText(80, 660,
               QString("minutes 0 … %1; E-STOP key or button to wire: median %2 ms, p99 %3 ms, max "
                       "%4 ms over %5 presses")
                   .arg(tmax / 60, 0, 'f', 1)
                   .arg(f.w_med, 0, 'f', 1)
                   .arg(f.w_p99, 0, 'f', 1)
                   .arg(f.w_max, 0, 'f', 1)
                   .arg(f.wire.size()));
  }
  img.save(QString::fromStdString(opt_.out_dir + "/soak.png"));
}

void SoakDriver::writeMarkdown(const Figures& f) const {
  std::ofstream md(opt_.out_dir + "/report.md");
  char line[256];
  md << "# Soak: " << opt_.minutes << " minutes on the simulator (seed " << opt_.seed << ", "
     << (calm() ? "calm: no fault injected, no E-STOP; the robot stands still in the second half"
                : "faults and E-STOPs injected")
     << ")\n\n";
  md << "| figure | measured | target |\n|---|---|---|\n";
  auto row = [&](const char* what, double v, const char* unit, double target) {
    std::snprintf(line, sizeof line, "| %s | %.1f %s | ≤ %.0f %s%s |\n", what, v, unit, target,
                  unit, v <= target ? "" : " **missed**");
    md << line;
  };
  row("RSS growth after the first minute", f.growth, "MB", 20);
  row("UI stall p99", f.stall_p99, "ms", 33);
  row("UI stall maximum", f.stall_max, "ms", 100);
  if (!calm()) {  // (the calm script presses no E-STOP)
    row("E-STOP key or button to wire, p99", f.w_p99, "ms", 20);
    row("E-STOP key or button to wire, maximum", f.w_max, "ms", 50);
  }
  row("collisions under navigation and missions", nav_collisions_, "", 0);
  std::snprintf(line, sizeof line,
                "\nE-STOP key or button to wire median %.2f ms over %zu presses (%d Escape, %d "
                "Space, %d button clicks; "
                "%d not seen with the link up, %d with it down); %s, %s.\n",
                f.w_med, f.wire.size(), f.by_source[0], f.by_source[1], f.by_source[2],
                f.missed_with_link, f.missed_without_link,
                x_keys_ ? "pressed through the X server (XTest)" : "keys posted to the window",
                w_.estopKeysDirect() ? "read by the E-STOP thread" : "read by the window only");
  md << line;
  std::snprintf(line, sizeof line,
                "UI stalls from %.0f s on (%zu refresh ticks); the worst in the first %.0f s "
                "(start-up): %.0f ms.\n",
                kWarmupS, stalls_.size(), kWarmupS, startup_stall_);
  md << line;
  std::snprintf(
      line, sizeof line,
      "Pipeline latency (displayed frames sampled, n=%zu): median %.2f ms, p99 %.2f ms.\n",
      latencies_.size(), f.lat_med, f.lat_p99);
  md << line;
  std::snprintf(line, sizeof line,
                "RSS %.1f MB at one minute, at most %.1f MB after, %.1f MB at the end.\n\n",
                f.rss_at_1min, f.rss_max_after, f.rss_last);
  md << line << "Actions (started, then outcomes):\n\n";
  for (int k = 0; k < kKinds; ++k) {
    md << "- " << kindName(k) << ": " << started_[k];
    for (const auto& [o, n] : outcomes_[k]) md << ", " << o << " " << n;
    md << "\n";
  }
  md << "\nMissions, each with how it ended"
     << (f.every_mission_said ? "" : " (**one ended without a reason**)") << ":\n\n";
  for (const auto& e : mission_endings_) md << "- " << e << "\n";
  std::snprintf(line, sizeof line,
                "\nThe log: %d lines, %d errors, %d warnings%s; %d \"relocalized\" lines while the "
                "robot stood still (%.0f s).\n",
                log_lines_, f.log_errors, f.log_warnings,
                logged_.empty() ? "" : " (each below, with what the operator was doing)",
                relocalized_while_still_, f.still_s);
  md << line;
  if (calm()) {
    const rec::RecorderStats r = c_.recorder().recording();
    std::snprintf(line, sizeof line,
                  "The recording of the first minute: %llu messages, %.1f MB, %llu dropped%s%s.\n",
                  static_cast<unsigned long long>(recording_.empty() ? 0 : r.messages),
                  recording_.empty() ? 0 : r.bytes / 1e6,
                  static_cast<unsigned long long>(recording_.empty() ? 0 : r.dropped),
                  recording_.empty() ? " (not started)" : "",
                  r.error.empty() ? "" : (" — " + r.error).c_str());
    md << line;
  }
  if (!logged_.empty()) md << "\n";
  for (const auto& l : logged_) {
    std::snprintf(line, sizeof line, "- %.1f s, %s, %s: ", l.t, l.during.c_str(),
                  l.error ? "error" : "warning");
    md << line << l.text << "\n";
  }
  if (!collision_notes_.empty()) {
    md << "\nCollisions:\n\n";
    for (const auto& e : collision_notes_) md << "- " << e << "\n";
  }
  md << "\n![RSS and UI stalls over time](soak.png)\n";
}

void SoakDriver::writeReport() {
  const Figures f = figures();
  const std::string js = reportJson(f);
  std::ofstream(opt_.out_dir + "/report.json") << js;
  plot(f);
  writeMarkdown(f);
  std::printf("%s", js.c_str());
  std::fflush(stdout);
}

}  // namespace waymark::gui
