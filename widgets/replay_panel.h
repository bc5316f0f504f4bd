// The replay panel: the timeline of a recording (play and pause, speed, seek by dragging,
// one-frame steps, a loop over a range, markers at the mission's events and at the frames where
// the recording lost its codes) and the running score of the settings of now against the
// recording's: codes gained and lost (a click on a lost one jumps there), pose against the truth
// and against the recorded poses, and the codes of the frame shown, then and now side by side.
// It draws what it is given and says what the operator asked for; it drives nothing itself.
#pragma once

#include <vector>

#include <QWidget>

#include "record/player.h"
#include "record/replay.h"

class QCheckBox;
class QComboBox;
class QLabel;
class QListWidget;
class QPushButton;

namespace waymark::widgets {

/// The timeline bar: the recording's span, the loop range, the markers and the playhead.
class TimelineBar : public QWidget {
  Q_OBJECT
 public:
  explicit TimelineBar(QWidget* parent = nullptr);
  void setSpan(double end_s) {
    end_s_ = end_s;
    update();
  }
  void setMarkers(std::vector<double> events_s, std::vector<double> lost_then_s);
  void setLostNow(std::vector<double> lost_now_s);
  void setPosition(double s, bool loop, double a_s, double b_s);
  QSize sizeHint() const override { return {600, 34}; }
  QSize minimumSizeHint() const override { return {200, 30}; }

 signals:
  void seekRequested(double s);  // pressed or dragged

 protected:
  void paintEvent(QPaintEvent*) override;
  void mousePressEvent(QMouseEvent* e) override;
  void mouseMoveEvent(QMouseEvent* e) override;

 private:
  double toSeconds(int x) const;
  int toX(double s) const;
  double end_s_ = 1, pos_s_ = 0, a_s_ = 0, b_s_ = 0;
  bool loop_ = false;
  std::vector<double> events_, lost_then_, lost_now_;
};

class ReplayPanel : public QWidget {
  Q_OBJECT
 public:
  explicit ReplayPanel(QWidget* parent = nullptr);
  /// Once: the recording's span, its markers and its name.
  void setRecording(const QString& name, const rec::PlayerState& s,
                    const std::vector<rec::TimelineMarker>& markers);
  /// Each refresh: the player, the score, the codes of the frame shown then and now.
  void setState(const rec::PlayerState& s, const rec::ReplayScore::Summary& score,
                const std::vector<std::string>& then, const std::vector<std::string>& now);
  QString scoreText() const;
  TimelineBar* timeline() const { return bar_; }

 signals:
  void playRequested(bool play);
  void stepRequested(int direction);
  void speedRequested(double speed);
  void loopRequested(bool on, double a_s, double b_s);
  void seekRequested(double s);  // seconds from the recording's start

 private:
  double sec(uint64_t ns) const { return ns > start_ns_ ? (ns - start_ns_) * 1e-9 : 0; }
  uint64_t start_ns_ = 0;
  double pos_s_ = 0, a_s_ = 0, b_s_ = 0;
  bool playing_ = false;
  size_t lost_shown_ = ~size_t(0);
  QLabel* name_;
  QPushButton* play_;
  QComboBox* speed_;
  QCheckBox* loop_;
  QLabel* time_;
  TimelineBar* bar_;
  QLabel* score_;
  QLabel* frame_;
  QListWidget* lost_;
};

}  // namespace waymark::widgets
