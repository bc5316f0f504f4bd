#include "tuning_panel.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QScrollArea>
#include <QSpinBox>
#include <QVBoxLayout>
#include <cmath>
#include <map>

namespace waymark::widgets {

TuningPanel::TuningPanel(QWidget* parent) : QWidget(parent) {
  auto* outer = new QVBoxLayout(this);
  auto* buttons = new QHBoxLayout;
  auto* load = new QPushButton(tr("Load…"));
  auto* save = new QPushButton(tr("Save…"));
  auto* defaults = new QPushButton(tr("Defaults"));
  auto* paper = new QPushButton(tr("Paper preset"));
  paper->setToolTip(tr("The paper's settings: mean threshold, bilinear correction from the four "
                       "corners, linear revision, centre-ninth sampling, a single pass"));
  for (auto* b : {load, save, defaults, paper}) buttons->addWidget(b);
  outer->addLayout(buttons);
  status_ = new QLabel;
  status_->setWordWrap(true);
  outer->addWidget(status_);
  auto* scroll = new QScrollArea;
  scroll->setWidgetResizable(true);
  auto* body = new QWidget;
  auto* lay = new QVBoxLayout(body);
  std::map<std::string, QFormLayout*> forms;
  for (const auto& row : vision::pipelineParamTable()) {
    QFormLayout*& form = forms[row.group];
    if (!form) {
      auto* box = new QGroupBox(QString::fromStdString(row.group_title));
      form = new QFormLayout(box);
      form->setFieldGrowthPolicy(QFormLayout::AllNonFixedFieldsGrow);
      lay->addWidget(box);
    }
    const ParamInfo& info = row.spec.info;
    QWidget* editor = nullptr;
    std::function<void(double)> show;
    const auto* r = &row;
    if (info.unit == "bool") {
      auto* cb = new QCheckBox;
      connect(cb, &QCheckBox::toggled, this, [this, r](bool on) { changed(*r, on ? 1 : 0); });
      show = [cb](double v) { cb->setChecked(v != 0); };
      editor = cb;
    } else if (info.unit == "enum") {
      auto* combo = new QComboBox;
      for (const auto& c : info.choices) combo->addItem(QString::fromStdString(c));
      connect(combo, qOverload<int>(&QComboBox::currentIndexChanged), this, [this, r](int i) { changed(*r, i); });
      show = [combo](double v) { combo->setCurrentIndex(static_cast<int>(v)); };
      editor = combo;
    } else if (info.step >= 1 && std::floor(info.step) == info.step) {
      auto* sb = new QSpinBox;
      sb->setRange(static_cast<int>(info.min), static_cast<int>(info.max));
      sb->setSingleStep(static_cast<int>(info.step));
      if (!info.unit.empty()) sb->setSuffix(" " + QString::fromStdString(info.unit));
      connect(sb, qOverload<int>(&QSpinBox::valueChanged), this, [this, r](int v) { changed(*r, v); });
      show = [sb](double v) { sb->setValue(static_cast<int>(std::lround(v))); };
      editor = sb;
    } else {
      auto* sb = new QDoubleSpinBox;
      int decimals = 0;
      for (double s = info.step; s < 0.999 && decimals < 6; s *= 10) ++decimals;
      sb->setDecimals(std::max(1, decimals));
      sb->setRange(info.min, info.max);
      sb->setSingleStep(info.step);
      if (!info.unit.empty()) sb->setSuffix(" " + QString::fromStdString(info.unit));
      connect(sb, qOverload<double>(&QDoubleSpinBox::valueChanged), this, [this, r](double v) { changed(*r, v); });
      show = [sb](double v) { sb->setValue(v); };
      editor = sb;
    }
    editor->setToolTip(QString::fromStdString(info.doc));
    editor->setObjectName(QString::fromStdString(row.group + "." + info.key));
    auto* label = new QLabel(QString::fromStdString(info.label));
    label->setToolTip(QString::fromStdString(info.doc));
    form->addRow(label, editor);
    rows_.push_back({r, editor, show});
  }
  lay->addStretch(1);
  scroll->setWidget(body);
  outer->addWidget(scroll, 1);
  showAll();

  connect(load, &QPushButton::clicked, this, [this] {
    const QString f = QFileDialog::getOpenFileName(this, tr("Load profile"), {}, tr("Profiles (*.yaml *.yml *.json)"));
    if (!f.isEmpty()) loadProfileFrom(f.toStdString());
  });
  connect(save, &QPushButton::clicked, this, [this] {
    const QString f = QFileDialog::getSaveFileName(this, tr("Save profile"), "profile.yaml", tr("Profiles (*.yaml *.yml *.json)"));
    if (!f.isEmpty()) saveProfileTo(f.toStdString());
  });
  connect(defaults, &QPushButton::clicked, this, [this] { resetToDefaults(); });
  connect(paper, &QPushButton::clicked, this, [this] { applyPaperPreset(); });
}

void TuningPanel::showAll() {
  updating_ = true;
  for (auto& r : rows_) r.show(r.row->spec.get(params_));
  updating_ = false;
}

void TuningPanel::setParams(const vision::QrPipelineParams& p) {
  params_ = p;
  showAll();
}

void TuningPanel::changed(const vision::PipelineParamRow& row, double v) {
  if (updating_) return;
  row.spec.set(params_, clampToSpec(row.spec.info, v));
  status_->setText(tr("%1 = %2 (applies from the next frame)")
                       .arg(QString::fromStdString(row.group + "." + row.spec.info.key))
                       .arg(row.spec.get(params_)));
  emit paramsEdited(params_);
}

bool TuningPanel::editValue(const std::string& group_key, double v) {
  for (auto& r : rows_)
    if (r.row->group + "." + r.row->spec.info.key == group_key) {
      r.show(v);  // through the editor, as a click would
      return true;
    }
  return false;
}

Status TuningPanel::loadProfileFrom(const std::string& path) {
  vision::QrPipelineParams p = params_;
  const Status st = vision::loadProfile(path, p);
  if (!st) {
    status_->setText(tr("profile not loaded: %1").arg(QString::fromStdString(st.text())));
    return st;
  }
  setParams(p);
  status_->setText(tr("loaded %1").arg(QString::fromStdString(path)));
  emit paramsEdited(params_);
  return st;
}

Status TuningPanel::saveProfileTo(const std::string& path) {
  const Status st = vision::saveProfile(path, params_);
  status_->setText(st ? tr("saved %1").arg(QString::fromStdString(path))
                      : tr("not saved: %1").arg(QString::fromStdString(st.text())));
  return st;
}

void TuningPanel::resetToDefaults() {
  setParams({});
  status_->setText(tr("defaults"));
  emit paramsEdited(params_);
}

void TuningPanel::applyPaperPreset() {
  setParams(vision::paperParams());
  status_->setText(tr("the paper's settings"));
  emit paramsEdited(params_);
}

}  // namespace waymark::widgets
