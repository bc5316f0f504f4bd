#include "survey_panel.h"

#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>
#include <cmath>

#include "file_chooser.h"
#include "map/map_scene.h"

namespace waymark::widgets {

SurveyPanel::SurveyPanel(QWidget* parent) : QWidget(parent) {
  auto* lay = new QVBoxLayout(this);
  auto* buttons = new QHBoxLayout;
  start_ = new QPushButton(tr("Start survey"));
  start_->setObjectName("survey_start");
  start_->setToolTip(
      tr("Map the ceiling's codes from the robot's views while it drives: every "
         "ceiling frame and the odometry, solved again every 2 s"));
  save_ = new QPushButton(tr("Save…"));
  save_->setObjectName("survey_save");
  save_->setToolTip(tr("Write the surveyed landmark map (YAML, each code's sigma)"));
  use_ = new QPushButton(tr("Use"));
  use_->setObjectName("survey_use");
  use_->setToolTip(tr("Localize on the surveyed map from now on (the map check starts again)"));
  buttons->addWidget(start_);
  buttons->addWidget(save_);
  buttons->addWidget(use_);
  lay->addLayout(buttons);
  status_ = new QLabel;
  status_->setObjectName("survey_status");
  status_->setWordWrap(true);
  lay->addWidget(status_);
  advice_ = new QLabel;
  advice_->setObjectName("survey_advice");
  advice_->setWordWrap(true);
  lay->addWidget(advice_);
  table_ = new QTableWidget(0, 5);
  table_->setObjectName("survey_codes");
  table_->setHorizontalHeaderLabels(
      {tr("code"), tr("σ mm"), tr("σ yaw °"), tr("views"), tr("sides")});
  table_->verticalHeader()->hide();
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->setMinimumHeight(120);
  lay->addWidget(table_, 1);
  auto* legend = new QLabel(tr("On the map: surveyed codes in orange (red while they want views), "
                               "their 2σ ellipses drawn %1× larger.")
                                .arg(static_cast<int>(map::kSurveyEllipseScale)));
  legend->setWordWrap(true);
  lay->addWidget(legend);
  connect(start_, &QPushButton::clicked, this,
          [this] { active_ ? emit stopRequested() : emit startRequested(); });
  connect(save_, &QPushButton::clicked, this, [this] {
    openFileChooser(this,
                    {"chooser_save_survey", tr("Save the surveyed landmark map"), "landmarks.yaml",
                     tr("YAML (*.yaml *.yml)"), true},
                    [this](const QString& f) { emit saveRequested(f); });
  });
  connect(use_, &QPushButton::clicked, this, &SurveyPanel::useRequested);
  setState(true, false, tr("Drive under the codes with the survey on."), nullptr);
}

void SurveyPanel::setState(bool available, bool active, const QString& status,
                           const survey::SurveyResult* result) {
  active_ = active;
  start_->setEnabled(available);
  start_->setText(active ? tr("Stop survey") : tr("Start survey"));
  const bool solved = result && result->status;
  save_->setEnabled(available);  // with nothing solved yet, saving says so
  use_->setEnabled(solved);
  status_->setText(status);
  const int n = solved ? static_cast<int>(result->codes.size()) : 0;
  table_->setRowCount(n);
  QStringList wanted;
  for (int i = 0; i < n; ++i) {
    const survey::SurveyedCode& c = result->codes[i];
    const double s = 1000 * std::max(c.landmark.sigma_x, c.landmark.sigma_y);
    const QString cells[5] = {
        QString::number(c.id) + (c.anchored ? tr(" (anchor)") : QString()),
        c.anchored ? tr("given") : QString::number(s, 'f', 1),
        c.anchored ? tr("given") : QString::number(c.landmark.sigma_yaw_rad * 180 / M_PI, 'f', 2),
        QString::number(c.views), QString::number(c.sides)};
    for (int k = 0; k < 5; ++k) {
      auto* item = table_->item(i, k);
      if (!item) table_->setItem(i, k, item = new QTableWidgetItem);
      item->setText(cells[k]);
      item->setForeground(c.advice.empty() ? palette().text() : QBrush(QColor(200, 30, 30)));
    }
    if (!c.advice.empty()) wanted << QString::fromStdString(c.advice);
  }
  advice_->setText(
      solved ? (wanted.isEmpty() ? tr("Every code has the views it needs.") : wanted.join("\n"))
             : QString());
}

int SurveyPanel::rows() const {
  return table_->rowCount();
}

QString SurveyPanel::cell(int row, int column) const {
  const auto* item = table_->item(row, column);
  return item ? item->text() : QString();
}

QString SurveyPanel::advice() const {
  return advice_->text();
}

}  // namespace waymark::widgets
