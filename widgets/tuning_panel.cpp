#include "tuning_panel.h"

#include <QVBoxLayout>

#include "param_panel.h"

namespace waymark::widgets {

namespace {
enum Preset : size_t { kDefaults, kPaper };
}

TuningPanel::TuningPanel(QWidget* parent) : QWidget(parent) {
  auto* outer = new QVBoxLayout(this);
  outer->setContentsMargins(0, 0, 0, 0);
  std::vector<ParamPanel::Preset> presets(2);
  presets[kDefaults] = {tr("Defaults"), tr("Every stage's default settings"), tr("defaults"),
                        [this] { params_ = {}; }};
  presets[kPaper] = {tr("Paper preset"),
                     tr("The paper's settings: mean threshold, bilinear correction from the four "
                        "corners, linear revision, centre-ninth sampling, a single pass"),
                     tr("the paper's settings"), [this] { params_ = vision::paperParams(); }};
  panel_ = new ParamPanel(vision::pipelineParamTable().bind(params_),
                          {"tuning", "profile", "profile.yaml"}, std::move(presets));
  outer->addWidget(panel_);
  connect(panel_, &ParamPanel::edited, this, [this] { emit paramsEdited(params_); });
}

void TuningPanel::setParams(const vision::QrPipelineParams& p) {
  params_ = p;
  panel_->refresh();
}

Status TuningPanel::loadProfileFrom(const std::string& path) {
  return panel_->loadProfileFrom(path);
}

Status TuningPanel::saveProfileTo(const std::string& path) {
  return panel_->saveProfileTo(path);
}

void TuningPanel::resetToDefaults() {
  panel_->applyPreset(kDefaults);
}

void TuningPanel::applyPaperPreset() {
  panel_->applyPreset(kPaper);
}

bool TuningPanel::editValue(const std::string& group_key, double v) {
  return panel_->editValue(group_key, v);
}

}  // namespace waymark::widgets
