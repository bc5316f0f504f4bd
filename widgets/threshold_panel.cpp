#include "threshold_panel.h"

#include <algorithm>

#include <QCheckBox>
#include <QComboBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QSlider>
#include <QVBoxLayout>
#include <QtCharts/QAreaSeries>
#include <QtCharts/QChart>
#include <QtCharts/QChartView>
#include <QtCharts/QLineSeries>
#include <QtCharts/QValueAxis>

namespace waymark::widgets {

using namespace QtCharts;

ThresholdPanel::ThresholdPanel(QWidget* parent) : QWidget(parent) {
  auto* lay = new QVBoxLayout(this);
  auto* row = new QHBoxLayout;
  method_ = new QComboBox;
  method_->addItem(tr("Mean (paper)"), int(vision::ThresholdMethod::kMean));
  method_->addItem(tr("Otsu"), int(vision::ThresholdMethod::kOtsu));
  method_->addItem(tr("Adaptive"), int(vision::ThresholdMethod::kAdaptive));
  method_->setToolTip(tr("Binarization method; applies from the next frame"));
  manual_ = new QCheckBox(tr("Manual"));
  slider_ = new QSlider(Qt::Horizontal);
  slider_->setRange(0, 255);
  slider_->setValue(128);
  value_ = new QLabel("128");
  value_->setMinimumWidth(30);
  row->addWidget(new QLabel(tr("Method")));
  row->addWidget(method_);
  row->addWidget(manual_);
  row->addWidget(slider_, 1);
  row->addWidget(value_);
  lay->addLayout(row);

  auto* chart = new QChart;
  chart->legend()->hide();
  chart->setMargins(QMargins(2, 2, 2, 2));
  hist_ = new QLineSeries;
  auto* lower = new QLineSeries;
  lower->append(0, 0);
  lower->append(255, 0);
  auto* area = new QAreaSeries(hist_, lower);
  area->setColor(QColor(90, 120, 170));
  area->setBorderColor(QColor(60, 80, 130));
  line_ = new QLineSeries;
  QPen pen(QColor(220, 30, 30));
  pen.setWidth(2);
  line_->setPen(pen);
  chart->addSeries(area);
  chart->addSeries(line_);
  auto* ax = new QValueAxis;
  ax->setRange(0, 255);
  ax->setLabelFormat("%d");
  ax->setTickCount(6);
  ay_ = new QValueAxis;
  ay_->setRange(0, 1);
  ay_->setLabelsVisible(false);  // counts: the shape matters, and the labels crowd a short chart
  chart->addAxis(ax, Qt::AlignBottom);
  chart->addAxis(ay_, Qt::AlignLeft);
  for (QAbstractSeries* s :
       {static_cast<QAbstractSeries*>(area), static_cast<QAbstractSeries*>(line_)}) {
    s->attachAxis(ax);
    s->attachAxis(ay_);
  }
  view_ = new QChartView(chart);
  view_->setRenderHint(QPainter::Antialiasing);
  view_->setMinimumHeight(110);
  lay->addWidget(view_, 1);
  info_ = new QLabel;
  info_->setObjectName("threshold_info");
  lay->addWidget(info_);
  showManual(false);

  connect(method_, qOverload<int>(&QComboBox::currentIndexChanged), this, [this] { emitEdited(); });
  connect(manual_, &QCheckBox::toggled, this, [this](bool on) {
    showManual(on);
    emitEdited();
  });
  connect(slider_, &QSlider::valueChanged, this, [this](int v) {
    value_->setText(QString::number(v));
    if (manual_->isChecked()) emitEdited();
  });
}

void ThresholdPanel::showManual(bool on) {
  // A manual threshold replaces the method: one threshold on show, never two.
  slider_->setEnabled(on);
  value_->setEnabled(on);
  method_->setEnabled(!on);
  method_->setToolTip(on ? tr("Not used while Manual is ticked: the slider's threshold is")
                         : tr("Binarization method; applies from the next frame"));
}

void ThresholdPanel::emitEdited() {
  if (updating_) return;
  emit paramsEdited(static_cast<vision::ThresholdMethod>(method_->currentData().toInt()),
                    manual_->isChecked() ? slider_->value() : -1);
}

void ThresholdPanel::setParams(const vision::BinarizeParams& p) {
  updating_ = true;
  method_->setCurrentIndex(method_->findData(int(p.method)));
  manual_->setChecked(p.manual_threshold >= 0);
  showManual(p.manual_threshold >= 0);
  if (p.manual_threshold >= 0) slider_->setValue(p.manual_threshold);
  updating_ = false;
}

void ThresholdPanel::setBinarization(const vision::BinarizeOutput& out,
                                     vision::ThresholdMethod used, double copy_scale) {
  if (!out.has_histogram) {
    info_->setText(tr("no histogram for this frame"));
    return;
  }
  QVector<QPointF> pts;
  pts.reserve(256);
  uint32_t peak = 1;
  uint64_t total = 0;
  for (int i = 0; i < 256; ++i) {
    pts.append(QPointF(i, out.histogram[i]));
    peak = std::max(peak, out.histogram[i]);
    total += out.histogram[i];
  }
  hist_->replace(pts);
  ay_->setRange(0, peak * 1.05);
  line_->replace(QVector<QPointF>{QPointF(out.threshold, 0), QPointF(out.threshold, peak * 1.05)});
  shown_threshold_ = out.threshold;
  shown_peak_ = peak;
  const char* names[] = {"mean", "Otsu", "adaptive (image mean shown)"};
  info_->setText(tr("threshold %1 — %2 — %3 px%4")
                     .arg(out.threshold)
                     .arg(manual_->isChecked() ? "manual" : names[std::clamp(int(used), 0, 2)])
                     .arg(qulonglong(total))
                     .arg(copy_scale == 2   ? tr(" (the frame's half-size copy, read first)")
                          : copy_scale == 4 ? tr(" (the frame's quarter-size copy, read first)")
                                            : QString()));
}

}  // namespace waymark::widgets
