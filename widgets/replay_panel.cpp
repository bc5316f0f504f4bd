#include "replay_panel.h"

#include <algorithm>

#include <QCheckBox>
#include <QComboBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QListWidget>
#include <QMouseEvent>
#include <QPainter>
#include <QPushButton>
#include <QVBoxLayout>

namespace waymark::widgets {

TimelineBar::TimelineBar(QWidget* parent) : QWidget(parent) {
  setObjectName("replayTimeline");
  setMouseTracking(false);
  setToolTip(
      tr("Click or drag to seek. Blue: mission events; red: frames where the recording lost its "
         "codes; "
         "orange: codes the settings of now lose"));
}

void TimelineBar::setMarkers(std::vector<double> events_s, std::vector<double> lost_then_s) {
  events_ = std::move(events_s);
  lost_then_ = std::move(lost_then_s);
  update();
}

void TimelineBar::setLostNow(std::vector<double> lost_now_s) {
  lost_now_ = std::move(lost_now_s);
  update();
}

void TimelineBar::setPosition(double s, bool loop, double a_s, double b_s) {
  if (s == pos_s_ && loop == loop_ && a_s == a_s_ && b_s == b_s_) return;
  pos_s_ = s;
  loop_ = loop;
  a_s_ = a_s;
  b_s_ = b_s;
  update();
}

int TimelineBar::toX(double s) const {
  const int w = std::max(1, width() - 8);
  return 4 + static_cast<int>(std::clamp(s / std::max(1e-9, end_s_), 0.0, 1.0) * w);
}

double TimelineBar::toSeconds(int x) const {
  const int w = std::max(1, width() - 8);
  return std::clamp((x - 4) / static_cast<double>(w), 0.0, 1.0) * end_s_;
}

void TimelineBar::paintEvent(QPaintEvent*) {
  QPainter p(this);
  const int h = height();
  p.fillRect(rect(), palette().base());
  p.fillRect(QRect(4, h / 2 - 3, width() - 8, 6), QColor(200, 200, 200));
  if (loop_)
    p.fillRect(QRect(QPoint(toX(a_s_), 2), QPoint(toX(b_s_), h - 3)), QColor(120, 180, 255, 70));
  auto ticks = [&](const std::vector<double>& ts, const QColor& c, int y0, int y1) {
    p.setPen(QPen(c, 1));
    for (double t : ts) p.drawLine(toX(t), y0, toX(t), y1);
  };
  ticks(lost_then_, QColor(200, 40, 40), h / 2, h - 2);
  ticks(lost_now_, QColor(255, 140, 0), h / 2 - 6, h / 2 + 6);
  ticks(events_, QColor(30, 90, 220), 1, h / 2);
  const int x = toX(pos_s_);
  p.setPen(QPen(Qt::black, 2));
  p.drawLine(x, 0, x, h);
}

void TimelineBar::mousePressEvent(QMouseEvent* e) {
  emit seekRequested(toSeconds(e->pos().x()));
}

void TimelineBar::mouseMoveEvent(QMouseEvent* e) {
  if (e->buttons() & Qt::LeftButton) emit seekRequested(toSeconds(e->pos().x()));
}

ReplayPanel::ReplayPanel(QWidget* parent) : QWidget(parent) {
  auto* v = new QVBoxLayout(this);
  v->setContentsMargins(4, 2, 4, 2);
  v->setSpacing(2);
  // The file's name on a line of its own, wrapped: in the controls' row a long path made the
  // panel as wide as itself and squeezed the Log beside it to a column a word wide.
  name_ = new QLabel;
  name_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  name_->setWordWrap(true);
  name_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
  v->addWidget(name_);
  auto* row = new QHBoxLayout;
  auto* back = new QPushButton(tr("◀|"));
  back->setToolTip(tr("One frame back"));
  play_ = new QPushButton(tr("Play"));
  play_->setObjectName("replayPlay");
  auto* fwd = new QPushButton(tr("|▶"));
  fwd->setToolTip(tr("One frame forward"));
  speed_ = new QComboBox;
  for (double s : {0.1, 0.25, 0.5, 1.0, 2.0, 5.0, 10.0}) speed_->addItem(QString("%1×").arg(s), s);
  speed_->setCurrentIndex(3);
  loop_ = new QCheckBox(tr("Loop"));
  auto* set_a = new QPushButton(tr("A"));
  set_a->setToolTip(tr("The loop starts here"));
  auto* set_b = new QPushButton(tr("B"));
  set_b->setToolTip(tr("The loop ends here"));
  time_ = new QLabel;
  for (QWidget* w : std::initializer_list<QWidget*>{back, play_, fwd, speed_, loop_, set_a, set_b})
    row->addWidget(w);
  row->addWidget(time_, 1);
  v->addLayout(row);
  bar_ = new TimelineBar;
  v->addWidget(bar_);
  score_ = new QLabel;
  score_->setObjectName("replayScore");
  score_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  score_->setWordWrap(true);
  frame_ = new QLabel;
  frame_->setWordWrap(true);
  auto* results = new QVBoxLayout;
  results->addWidget(score_);
  results->addWidget(frame_);
  lost_ = new QListWidget;
  lost_->setObjectName("replayLost");
  lost_->setToolTip(
      tr("Codes the recording decoded and the settings of now do not: click to go there"));
  lost_->setMaximumHeight(72);
  lost_->setMaximumWidth(340);
  auto* bottom = new QHBoxLayout;
  bottom->addLayout(results, 1);
  bottom->addWidget(lost_);
  v->addLayout(bottom);

  connect(play_, &QPushButton::clicked, this, [this] { emit playRequested(!playing_); });
  connect(back, &QPushButton::clicked, this, [this] { emit stepRequested(-1); });
  connect(fwd, &QPushButton::clicked, this, [this] { emit stepRequested(+1); });
  connect(speed_, QOverload<int>::of(&QComboBox::currentIndexChanged), this,
          [this](int i) { emit speedRequested(speed_->itemData(i).toDouble()); });
  connect(loop_, &QCheckBox::toggled, this,
          [this](bool on) { emit loopRequested(on, a_s_, b_s_); });
  connect(set_a, &QPushButton::clicked, this, [this] {
    a_s_ = pos_s_;
    if (b_s_ < a_s_) b_s_ = a_s_;
    emit loopRequested(loop_->isChecked(), a_s_, b_s_);
  });
  connect(set_b, &QPushButton::clicked, this, [this] {
    b_s_ = pos_s_;
    if (a_s_ > b_s_) a_s_ = b_s_;
    emit loopRequested(loop_->isChecked(), a_s_, b_s_);
  });
  connect(bar_, &TimelineBar::seekRequested, this, &ReplayPanel::seekRequested);
  connect(lost_, &QListWidget::itemClicked, this,
          [this](QListWidgetItem* it) { emit seekRequested(it->data(Qt::UserRole).toDouble()); });
}

void ReplayPanel::setRecording(const QString& name, const rec::PlayerState& s,
                               const std::vector<rec::TimelineMarker>& markers) {
  start_ns_ = s.start_ns;
  name_->setText(tr("<b>%1</b> — robot commands are disabled").arg(name));
  bar_->setSpan(sec(s.end_ns));
  a_s_ = sec(s.loop_a_ns);
  b_s_ = sec(s.loop_b_ns);
  std::vector<double> events, lost;
  for (const auto& m : markers)
    (m.kind == rec::TimelineMarker::kMissionEvent ? events : lost).push_back(sec(m.t_ns));
  bar_->setMarkers(std::move(events), std::move(lost));
}

void ReplayPanel::setState(const rec::PlayerState& s, const rec::ReplayScore::Summary& sc,
                           const std::vector<std::string>& then,
                           const std::vector<std::string>& now) {
  playing_ = s.playing;
  play_->setText(s.playing ? tr("Pause") : tr("Play"));
  pos_s_ = sec(s.position_ns);
  a_s_ = sec(s.loop_a_ns);
  b_s_ = sec(s.loop_b_ns);
  time_->setText(tr("%1 / %2 s · %3 frames · %4 skipped%5")
                     .arg(pos_s_, 0, 'f', 2)
                     .arg(sec(s.end_ns), 0, 'f', 2)
                     .arg(s.frames)
                     .arg(s.skipped)
                     .arg(s.at_end ? tr(" · end") : QString()));
  bar_->setPosition(pos_s_, s.loop, a_s_, b_s_);
  // A figure over no frames is no figure.
  auto cm = [](double v, long n) {
    return n > 0 ? QString::number(v, 'f', 2) : QStringLiteral("—");
  };
  score_->setText(tr("<b>Score</b> over %1 frames: codes then <b>%2</b>, now <b>%3</b> — gained %4 "
                     "(in %5 frames), "
                     "<b>lost %6</b> (in %7 frames)<br>localized then %8, now %9 · error vs truth "
                     "then %10 cm, now %11 cm "
                     "(max %12) · now vs recorded code pose %13 cm, vs recorded fused pose %14 cm "
                     "· %15 ms per frame")
                      .arg(sc.frames)
                      .arg(sc.codes_then)
                      .arg(sc.codes_now)
                      .arg(sc.gained)
                      .arg(sc.frames_gained)
                      .arg(sc.lost)
                      .arg(sc.frames_lost)
                      .arg(sc.localized_then)
                      .arg(sc.localized_now)
                      .arg(cm(sc.mean_cm_then, sc.localized_then))
                      .arg(cm(sc.mean_cm_now, sc.localized_now))
                      .arg(cm(sc.max_cm_now, sc.localized_now))
                      .arg(cm(sc.disagree_cm_mean, sc.disagree_n))
                      .arg(cm(sc.fused_cm_mean, sc.fused_n))
                      .arg(sc.median_ms, 0, 'f', 2));
  auto join = [](const std::vector<std::string>& v) {
    QStringList l;
    for (const auto& s : v) l << QString::fromStdString(s);
    return l.isEmpty() ? QStringLiteral("—") : l.join(", ");
  };
  frame_->setText(tr("This frame — then: %1   |   now: %2").arg(join(then), join(now)));
  if (sc.lost_at.size() != lost_shown_) {
    lost_shown_ = sc.lost_at.size();
    lost_->clear();
    std::vector<double> marks;
    for (const auto& [t, text] : sc.lost_at) {
      marks.push_back(sec(t));
      if (lost_->count() < 500) {
        auto* it = new QListWidgetItem(
            QString("%1 s  %2").arg(sec(t), 0, 'f', 2).arg(QString::fromStdString(text)));
        it->setData(Qt::UserRole, sec(t));
        lost_->addItem(it);
      }
    }
    bar_->setLostNow(std::move(marks));
  }
}

QString ReplayPanel::scoreText() const {
  return score_->text();
}

}  // namespace waymark::widgets
