// The tuning panel: a form per pipeline stage, built from the parameter tables (labels, units,
// ranges, steps, choices and documentation all come from core), with load/save of profiles, reset
// to defaults and the paper's settings as a preset.
#pragma once

#include <functional>
#include <vector>

#include <QWidget>

#include "vision/pipeline_profile.h"

class QLabel;

namespace waymark::widgets {

class ParamForm;

class TuningPanel : public QWidget {
  Q_OBJECT
 public:
  explicit TuningPanel(QWidget* parent = nullptr);
  void setParams(const vision::QrPipelineParams& p);  // shows them; emits nothing
  vision::QrPipelineParams params() const { return params_; }
  /// Profile I/O (the buttons call these through file dialogs); errors are shown and returned.
  Status loadProfileFrom(const std::string& path);
  Status saveProfileTo(const std::string& path);
  void resetToDefaults();
  void applyPaperPreset();
  /// Sets one row by key ("group.key") as the operator would, emitting paramsEdited.
  bool editValue(const std::string& group_key, double v);

 signals:
  void paramsEdited(const vision::QrPipelineParams& p);

 private:
  ParamForm* form_;
  vision::QrPipelineParams params_;
  QLabel* status_;
};

}  // namespace waymark::widgets
