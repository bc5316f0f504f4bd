#include "param_form.h"

#include <cmath>
#include <map>

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QLabel>
#include <QScrollArea>
#include <QSpinBox>
#include <QVBoxLayout>

namespace waymark::widgets {

ParamForm::ParamForm(std::vector<ParamRow> rows, QWidget* parent) : QWidget(parent) {
  auto* outer = new QVBoxLayout(this);
  outer->setContentsMargins(0, 0, 0, 0);
  auto* scroll = new QScrollArea;
  scroll->setWidgetResizable(true);
  auto* body = new QWidget;
  auto* lay = new QVBoxLayout(body);
  std::map<std::string, QFormLayout*> forms;
  editors_.reserve(rows.size());
  for (auto& row : rows) {
    QFormLayout*& form = forms[row.group];
    if (!form) {
      auto* box = new QGroupBox(QString::fromStdString(row.group_title));
      form = new QFormLayout(box);
      form->setFieldGrowthPolicy(QFormLayout::AllNonFixedFieldsGrow);
      lay->addWidget(box);
    }
    const ParamInfo info = row.info;
    const size_t index = editors_.size();
    auto changed = [this, index](double v) {
      if (updating_) return;
      Editor& e = editors_[index];
      e.row.set(clampToSpec(e.row.info, v));
      emit edited(QString::fromStdString(e.row.key()), e.row.get());
    };
    QWidget* editor = nullptr;
    std::function<void(double)> show;
    if (info.unit == "bool") {
      auto* cb = new QCheckBox;
      connect(cb, &QCheckBox::toggled, this, [changed](bool on) { changed(on ? 1 : 0); });
      show = [cb](double v) { cb->setChecked(v != 0); };
      editor = cb;
    } else if (info.unit == "enum") {
      auto* combo = new QComboBox;
      for (const auto& c : info.choices) combo->addItem(QString::fromStdString(c));
      connect(combo, qOverload<int>(&QComboBox::currentIndexChanged), this,
              [changed](int i) { changed(i); });
      show = [combo](double v) { combo->setCurrentIndex(static_cast<int>(v)); };
      editor = combo;
    } else if (info.step >= 1 && std::floor(info.step) == info.step) {
      auto* sb = new QSpinBox;
      sb->setRange(static_cast<int>(info.min), static_cast<int>(info.max));
      sb->setSingleStep(static_cast<int>(info.step));
      if (!info.unit.empty()) sb->setSuffix(" " + QString::fromStdString(info.unit));
      connect(sb, qOverload<int>(&QSpinBox::valueChanged), this, [changed](int v) { changed(v); });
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
      connect(sb, qOverload<double>(&QDoubleSpinBox::valueChanged), this,
              [changed](double v) { changed(v); });
      show = [sb](double v) { sb->setValue(v); };
      editor = sb;
    }
    editor->setToolTip(QString::fromStdString(info.doc));
    editor->setObjectName(QString::fromStdString(row.key()));
    auto* label = new QLabel(QString::fromStdString(info.label));
    label->setToolTip(QString::fromStdString(info.doc));
    form->addRow(label, editor);
    editors_.push_back({std::move(row), show});
  }
  lay->addStretch(1);
  scroll->setWidget(body);
  outer->addWidget(scroll);
  refresh();
}

void ParamForm::refresh() {
  updating_ = true;
  for (auto& e : editors_) e.show(e.row.get());
  updating_ = false;
}

bool ParamForm::editValue(const std::string& group_key, double v) {
  for (auto& e : editors_)
    if (e.row.key() == group_key) {
      e.show(v);
      return true;
    }
  return false;
}

}  // namespace waymark::widgets
