#include "param_panel.h"

#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QStringList>
#include <QVBoxLayout>

#include "common/param_profile.h"
#include "file_chooser.h"
#include "param_form.h"

namespace waymark::widgets {

ParamPanel::ParamPanel(std::vector<ParamRow> rows, Names names, std::vector<Preset> presets,
                       QWidget* parent)
    : QWidget(parent), rows_(rows), presets_(std::move(presets)) {
  auto* outer = new QVBoxLayout(this);
  auto* buttons = new QHBoxLayout;
  auto* load = new QPushButton(tr("Load…"));
  load->setObjectName(names.name + "_load");
  load->setToolTip(tr("Read a profile of these parameters (YAML or JSON)"));
  auto* save = new QPushButton(tr("Save…"));
  save->setObjectName(names.name + "_save");
  save->setToolTip(tr("Write these parameters as a profile (YAML, or JSON by extension)"));
  undo_button_ = new QPushButton(tr("Undo"));
  undo_button_->setObjectName(names.name + "_undo");
  undo_button_->setToolTip(tr("Put the values back as they were before the last change (Ctrl+Z)"));
  undo_button_->setEnabled(false);
  buttons->addWidget(load);
  buttons->addWidget(save);
  buttons->addWidget(undo_button_);
  for (size_t i = 0; i < presets_.size(); ++i) {
    auto* b = new QPushButton(presets_[i].label);
    b->setToolTip(presets_[i].tooltip);
    buttons->addWidget(b);
    connect(b, &QPushButton::clicked, this, [this, i] { applyPreset(i); });
  }
  buttons->addStretch(1);
  outer->addLayout(buttons);
  status_ = new QLabel;
  status_->setWordWrap(true);
  outer->addWidget(status_);
  form_ = new ParamForm(std::move(rows));
  outer->addWidget(form_, 1);
  shown_ = values();
  connect(undo_button_, &QPushButton::clicked, this, [this] { undo(); });
  connect(form_, &ParamForm::edited, this, [this](const QString& key, double v) {
    const QString what = tr("%1 = %2").arg(key).arg(v);
    status_->setText(tr("%1 (applies from the next cycle)").arg(what));
    changed(what);
  });

  const QString filter = tr("Profiles (*.yaml *.yml *.json)");
  connect(load, &QPushButton::clicked, this, [this, names, filter] {
    openFileChooser(
        this, {"chooser_load_" + names.chooser, tr("Load profile"), {}, filter, false},
        // The outcome is on the panel's status line.
        [this](const QString& f) { static_cast<void>(loadProfileFrom(f.toStdString())); });
  });
  connect(save, &QPushButton::clicked, this, [this, names, filter] {
    openFileChooser(
        this, {"chooser_save_" + names.chooser, tr("Save profile"), names.file, filter, true},
        [this](const QString& f) { static_cast<void>(saveProfileTo(f.toStdString())); });
  });
}

void ParamPanel::refresh() {
  form_->refresh();
  shown_ = values();  // (the owner's values: not a change of the operator's to undo)
}

std::vector<double> ParamPanel::values() const {
  std::vector<double> v;
  for (const ParamRow& r : rows_) v.push_back(r.get());
  return v;
}

void ParamPanel::changed(const QString& what) {
  const std::vector<double> now = values();
  if (now != shown_) {
    undo_.push_back(shown_);
    if (undo_.size() > kUndoDepth) undo_.erase(undo_.begin());
    shown_ = now;
  }
  undo_button_->setEnabled(!undo_.empty());
  emit edited(what);
}

bool ParamPanel::undo() {
  if (undo_.empty()) return false;
  const std::vector<double> back = undo_.back();
  undo_.pop_back();
  QStringList undone;
  for (size_t i = 0; i < rows_.size() && i < back.size(); ++i) {
    if (rows_[i].get() == back[i]) continue;
    undone << QString::fromStdString(rows_[i].key());
    rows_[i].set(back[i]);
  }
  form_->refresh();
  shown_ = values();
  undo_button_->setEnabled(!undo_.empty());
  const QString what = tr("undone: %1").arg(undone.join(", "));
  status_->setText(what);
  emit edited(what);
  return true;
}

Status ParamPanel::loadProfileFrom(const std::string& path) {
  const Status st = loadParamProfile(path, rows_);
  const QString file = QString::fromStdString(path);
  if (!st) {
    status_->setText(tr("profile not loaded: %1").arg(QString::fromStdString(st.text())));
    return st;
  }
  form_->refresh();
  status_->setText(tr("loaded %1").arg(file));
  changed(tr("profile %1").arg(file));
  return st;
}

Status ParamPanel::saveProfileTo(const std::string& path) {
  const Status st = saveParamProfile(path, rows_);
  status_->setText(st ? tr("saved %1").arg(QString::fromStdString(path))
                      : tr("not saved: %1").arg(QString::fromStdString(st.text())));
  return st;
}

void ParamPanel::applyPreset(size_t i) {
  if (i >= presets_.size()) return;
  presets_[i].set();
  form_->refresh();
  status_->setText(presets_[i].said);
  changed(presets_[i].said);
}

bool ParamPanel::editValue(const std::string& group_key, double v) {
  return form_->editValue(group_key, v);
}

}  // namespace waymark::widgets
