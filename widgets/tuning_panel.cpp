#include "tuning_panel.h"

#include "file_chooser.h"

#include "param_form.h"

#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QVBoxLayout>

namespace waymark::widgets {

TuningPanel::TuningPanel(QWidget* parent) : QWidget(parent) {
  auto* outer = new QVBoxLayout(this);
  auto* buttons = new QHBoxLayout;
  auto* load = new QPushButton(tr("Load…"));
  load->setObjectName("tuning_load");
  auto* save = new QPushButton(tr("Save…"));
  save->setObjectName("tuning_save");
  auto* defaults = new QPushButton(tr("Defaults"));
  auto* paper = new QPushButton(tr("Paper preset"));
  paper->setToolTip(
      tr("The paper's settings: mean threshold, bilinear correction from the four "
         "corners, linear revision, centre-ninth sampling, a single pass"));
  for (auto* b : {load, save, defaults, paper}) buttons->addWidget(b);
  outer->addLayout(buttons);
  status_ = new QLabel;
  status_->setWordWrap(true);
  outer->addWidget(status_);
  std::vector<ParamRow> rows;
  for (const auto& row : vision::pipelineParamTable()) {
    const auto* r = &row;
    rows.push_back({row.group, row.group_title, row.spec.info,
                    [this, r] { return r->spec.get(params_); },
                    [this, r](double v) { r->spec.set(params_, v); }});
  }
  form_ = new ParamForm(std::move(rows));
  outer->addWidget(form_, 1);
  connect(form_, &ParamForm::edited, this, [this](const QString& key, double v) {
    status_->setText(tr("%1 = %2 (applies from the next frame)").arg(key).arg(v));
    emit paramsEdited(params_);
  });

  connect(load, &QPushButton::clicked, this, [this] {
    openFileChooser(
        this,
        {"chooser_load_profile",
         tr("Load profile"),
         {},
         tr("Profiles (*.yaml *.yml *.json)"),
         false},
        // The outcome is on the panel's status line.
        [this](const QString& f) { static_cast<void>(loadProfileFrom(f.toStdString())); });
  });
  connect(save, &QPushButton::clicked, this, [this] {
    openFileChooser(
        this,
        {"chooser_save_profile", tr("Save profile"), "profile.yaml",
         tr("Profiles (*.yaml *.yml *.json)"), true},
        [this](const QString& f) { static_cast<void>(saveProfileTo(f.toStdString())); });
  });
  connect(defaults, &QPushButton::clicked, this, [this] { resetToDefaults(); });
  connect(paper, &QPushButton::clicked, this, [this] { applyPaperPreset(); });
}

void TuningPanel::setParams(const vision::QrPipelineParams& p) {
  params_ = p;
  form_->refresh();
}

bool TuningPanel::editValue(const std::string& group_key, double v) {
  return form_->editValue(group_key, v);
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
