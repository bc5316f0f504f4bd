#include "mission_panel.h"

#include <cmath>

#include <QCheckBox>
#include <QComboBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QListWidget>
#include <QPushButton>
#include <QVBoxLayout>

namespace waymark::widgets {

MissionPanel::MissionPanel(QWidget* parent) : QWidget(parent) {
  auto* lay = new QVBoxLayout(this);
  auto* row = new QHBoxLayout;
  controller_ = new QComboBox;
  controller_->addItem(tr("Paper (10 mm/s, 1°/s steps)"), 0);
  controller_->addItem(tr("Proportional"), 1);
  controller_->setCurrentIndex(1);
  auto* start = new QPushButton(tr("Start"));
  auto* abort = new QPushButton(tr("Abort"));
  row->addWidget(controller_, 1);
  row->addWidget(start);
  row->addWidget(abort);
  lay->addLayout(row);
  auto* row2 = new QHBoxLayout;
  pause_ = new QCheckBox(tr("Pause"));
  pause_->setToolTip(tr("Hold the mission (robot stopped); Step runs one control cycle"));
  auto* step = new QPushButton(tr("Step"));
  row2->addWidget(pause_);
  row2->addWidget(step);
  row2->addStretch(1);
  lay->addLayout(row2);
  state_ = new QLabel("IDLE");
  QFont f = state_->font();
  f.setPointSizeF(f.pointSizeF() * 1.6);
  f.setBold(true);
  state_->setFont(f);
  lay->addWidget(state_);
  details_ = new QLabel;
  details_->setWordWrap(true);
  details_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  lay->addWidget(details_);
  history_ = new QListWidget;
  lay->addWidget(history_, 1);
  connect(start, &QPushButton::clicked, this,
          [this] { emit startRequested(controller_->currentData().toInt()); });
  connect(abort, &QPushButton::clicked, this, &MissionPanel::abortRequested);
  connect(pause_, &QCheckBox::toggled, this, &MissionPanel::pauseRequested);
  connect(step, &QPushButton::clicked, this, &MissionPanel::stepRequested);
}

void MissionPanel::setDisplay(const MissionDisplay& d) {
  state_->setText(d.state);
  state_->setStyleSheet(d.failed   ? "color:#c0131b"
                        : d.done   ? "color:#138a36"
                        : d.active ? "color:#1d3f7a"
                                   : "");
  QStringList lines;
  if (!d.controller.isEmpty()) lines << tr("controller: %1").arg(d.controller);
  if (!d.reason.isEmpty()) lines << tr("reason: %1").arg(d.reason);
  if (!d.read_text.isEmpty()) lines << tr("code: %1").arg(d.read_text);
  if (!d.action.isEmpty()) lines << tr("action: %1").arg(d.action);
  if (d.time_to_align_s >= 0) lines << tr("aligned after %1 s").arg(d.time_to_align_s, 0, 'f', 1);
  if (d.active)
    lines << tr("last command: v %1 m/s, ω %2 °/s")
                 .arg(d.last_v, 0, 'f', 3)
                 .arg(d.last_w * 180 / M_PI, 0, 'f', 1);
  details_->setText(lines.join("\n"));
  if (history_->count() != d.history.size()) {
    history_->clear();
    history_->addItems(d.history);
    history_->scrollToBottom();
  }
}

QString MissionPanel::stateText() const {
  return state_->text();
}
int MissionPanel::historySize() const {
  return history_->count();
}

}  // namespace waymark::widgets
