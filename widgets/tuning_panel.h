// The tuning panel: the pipeline's table (vision/pipeline_profile.h) as a ParamPanel, with its
// profiles, the defaults and the paper's settings as presets.
#pragma once

#include <string>

#include <QWidget>

#include "vision/pipeline_profile.h"

namespace waymark::widgets {

class ParamPanel;

class TuningPanel : public QWidget {
  Q_OBJECT
 public:
  explicit TuningPanel(QWidget* parent = nullptr);
  void setParams(const vision::QrPipelineParams& p);  // shows them; emits nothing
  vision::QrPipelineParams params() const { return params_; }
  /// Profile I/O (the buttons call these through file choosers); errors are shown and returned.
  Status loadProfileFrom(const std::string& path);
  Status saveProfileTo(const std::string& path);
  void resetToDefaults();
  void applyPaperPreset();
  /// Sets one row by key ("group.key") as the operator would, emitting paramsEdited.
  bool editValue(const std::string& group_key, double v);
  /// The panel itself (its undo stack, its buttons).
  ParamPanel* panel() const { return panel_; }

 signals:
  void paramsEdited(const vision::QrPipelineParams& p);

 private:
  vision::QrPipelineParams params_;
  ParamPanel* panel_;
};

}  // namespace waymark::widgets
