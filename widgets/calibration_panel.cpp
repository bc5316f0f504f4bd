#include "calibration_panel.h"

#include "file_chooser.h"

#include <QCheckBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QListWidget>
#include <QPainter>
#include <QProgressBar>
#include <QPushButton>
#include <QSpinBox>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>

#include "qt_image.h"

namespace waymark::widgets {

CalibrationPanel::CalibrationPanel(QWidget* parent) : QWidget(parent) {
  auto* lay = new QVBoxLayout(this);
  auto* form = new QFormLayout;
  cols_ = new QSpinBox;
  cols_->setRange(3, 30);
  cols_->setValue(9);
  rows_ = new QSpinBox;
  rows_->setRange(3, 30);
  rows_->setValue(6);
  square_ = new QDoubleSpinBox;
  square_->setDecimals(4);
  square_->setRange(0.001, 0.5);
  square_->setSingleStep(0.001);
  square_->setValue(0.025);
  square_->setSuffix(" m");
  auto* brow = new QHBoxLayout;
  brow->addWidget(cols_);
  brow->addWidget(new QLabel("×"));
  brow->addWidget(rows_);
  brow->addWidget(new QLabel(tr("inner corners")));
  form->addRow(tr("Board"), brow);
  form->addRow(tr("Square"), square_);
  simulated_ = new QCheckBox(tr("Simulated board (renders a board through the simulated camera)"));
  simulated_->hide();
  form->addRow(QString(), simulated_);
  lay->addLayout(form);
  auto* buttons = new QHBoxLayout;
  auto* capture = new QPushButton(tr("Capture view"));
  auto* compute = compute_ = new QPushButton(tr("Calibrate"));
  compute->setEnabled(false);
  auto* save = new QPushButton(tr("Save YAML…"));
  save->setObjectName("calibration_save");
  auto* clear = new QPushButton(tr("Clear"));
  for (auto* b : {capture, compute, save, clear}) buttons->addWidget(b);
  lay->addLayout(buttons);
  // Coverage, as the ROS calibration tool shows it: where the board has been across and down the
  // image, at which sizes and tilts.
  auto* bars = new QGridLayout;  // two bars a row: the dock shares its height with the others
  const char* names[4] = {"X", "Y", "Size", "Skew"};
  for (int i = 0; i < 4; ++i) {
    bars_[i] = new QProgressBar;
    bars_[i]->setRange(0, 100);
    bars_[i]->setValue(0);
    bars_[i]->setMaximumHeight(12);
    bars_[i]->setTextVisible(false);
    bars->addWidget(new QLabel(tr(names[i])), i / 2, 2 * (i % 2));
    bars->addWidget(bars_[i], i / 2, 2 * (i % 2) + 1);
  }
  lay->addLayout(bars);
  missing_ = new QLabel;
  missing_->setWordWrap(true);
  lay->addWidget(missing_);
  preview_ = new QLabel(tr("no view captured"));
  preview_->setAlignment(Qt::AlignCenter);
  preview_->setMinimumHeight(100);
  lay->addWidget(preview_, 2);
  list_ = new QListWidget;
  list_->setMinimumHeight(40);
  lay->addWidget(list_, 1);
  result_ = new QLabel;
  result_->setWordWrap(true);
  result_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  lay->addWidget(result_);
  auto board = [this] { emit boardChanged(cols_->value(), rows_->value(), square_->value()); };
  connect(cols_, qOverload<int>(&QSpinBox::valueChanged), this, board);
  connect(rows_, qOverload<int>(&QSpinBox::valueChanged), this, board);
  connect(square_, qOverload<double>(&QDoubleSpinBox::valueChanged), this, board);
  connect(capture, &QPushButton::clicked, this,
          [this] { emit captureRequested(simulatedBoard()); });
  connect(compute, &QPushButton::clicked, this, &CalibrationPanel::computeRequested);
  connect(clear, &QPushButton::clicked, this, &CalibrationPanel::clearRequested);
  connect(save, &QPushButton::clicked, this, [this] {
    openFileChooser(this,
                    {"chooser_save_calibration", tr("Save camera_info"), "camera.yaml",
                     tr("YAML (*.yaml *.yml)"), true},
                    [this](const QString& f) { emit saveRequested(f); });
  });
}

void CalibrationPanel::setSimulatedBoardAvailable(bool on) {
  simulated_->setVisible(on);
  simulated_->setChecked(on);
}

bool CalibrationPanel::simulatedBoard() const {
  return simulated_->isVisible() && simulated_->isChecked();
}
int CalibrationPanel::boardCols() const {
  return cols_->value();
}
int CalibrationPanel::boardRows() const {
  return rows_->value();
}
double CalibrationPanel::squareM() const {
  return square_->value();
}
int CalibrationPanel::shownViews() const {
  return list_->count();
}

void CalibrationPanel::setViews(const std::vector<CalibrationViewDisplay>& views, int cols,
                                int rows) {
  list_->clear();
  for (size_t i = 0; i < views.size(); ++i) {
    const auto& v = views[i];
    QString s = tr("view %1: %2")
                    .arg(i + 1)
                    .arg(v.found ? tr("board found (%1 corners)").arg(v.corners.size())
                                 : tr("no board found"));
    if (v.rms_px >= 0) s += tr(" — %1 px").arg(v.rms_px, 0, 'f', 3);
    list_->addItem(s);
  }
  if (views.empty()) {
    preview_->setText(tr("no view captured"));
    return;
  }
  const auto& last = views.back();
  QImage img = toQImage(last.gray).convertToFormat(QImage::Format_RGB32);
  QPainter p(&img);
  p.setRenderHint(QPainter::Antialiasing);
  for (size_t i = 0; i < last.corners.size(); ++i) {
    const float hue = cols > 0 ? float((i / cols) % std::max(1, rows)) / std::max(1, rows) : 0.f;
    p.setPen(QPen(QColor::fromHsvF(hue, 1, 0.9), 2));
    // Corners are pixel-centre coordinates (OpenCV); QPainter's pixel i spans [i, i+1).
    p.drawEllipse(QPointF(last.corners[i].x + 0.5, last.corners[i].y + 0.5), 4, 4);
    if (i > 0)
      p.drawLine(QPointF(last.corners[i - 1].x + 0.5, last.corners[i - 1].y + 0.5),
                 QPointF(last.corners[i].x + 0.5, last.corners[i].y + 0.5));
  }
  p.end();
  preview_->setPixmap(QPixmap::fromImage(img.scaled(
      preview_->width(), preview_->height(), Qt::KeepAspectRatio, Qt::SmoothTransformation)));
}

void CalibrationPanel::setResult(const QString& text, bool trusted) {
  result_->setText(text);
  result_->setStyleSheet(trusted ? QString() : "QLabel { color: #c0131b; font-weight: bold; }");
}

void CalibrationPanel::setCoverage(const CoverageDisplay& c) {
  const double v[4] = {c.x, c.y, c.size, c.skew};
  for (int i = 0; i < 4; ++i) {
    bars_[i]->setValue(static_cast<int>(std::lround(100 * std::clamp(v[i], 0.0, 1.0))));
    bars_[i]->setStyleSheet(v[i] >= 1 ? "QProgressBar::chunk { background: #138a36; }"
                                      : "QProgressBar::chunk { background: #b06d00; }");
  }
  missing_->setText(c.complete ? tr("Coverage complete: calibrate.")
                               : tr("To calibrate, %1.").arg(c.missing));
  compute_->setEnabled(c.complete);
  compute_->setToolTip(c.complete ? tr("Fit the camera model")
                                  : tr("Enabled once every coverage bar is full"));
}

bool CalibrationPanel::calibrateEnabled() const {
  return compute_->isEnabled();
}

}  // namespace waymark::widgets
