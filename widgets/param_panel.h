// A parameter table's panel: its form (param_form.h), Load… and Save… of its profile
// (common/param_profile.h), Defaults and any presets, and a status line that says what the last
// action did. The rows are bound to the owner's values; the panel says when they changed. Every
// change (an edit, a profile, a preset) goes on the panel's undo stack: Undo puts the values back
// as they were before it.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <QString>
#include <QWidget>

#include "common/params.h"
#include "common/status.h"

class QLabel;
class QPushButton;

namespace waymark::widgets {

class ParamForm;

class ParamPanel : public QWidget {
  Q_OBJECT
 public:
  /// How the console's list of windows and the tests find the buttons and their choosers:
  /// "<name>_load", "<name>_save", "chooser_load_<chooser>", "chooser_save_<chooser>".
  struct Names {
    QString name;     // "tuning"
    QString chooser;  // "profile"
    QString file;     // the file a save starts at: "profile.yaml"
  };
  /// A button that sets every value at once (the defaults, the paper's settings).
  struct Preset {
    QString label, tooltip;
    QString said;               // the status line after it: "defaults"
    std::function<void()> set;  // sets the bound values
  };

  ParamPanel(std::vector<ParamRow> rows, Names names, std::vector<Preset> presets,
             QWidget* parent = nullptr);
  /// Shows every row's current value; emits nothing.
  void refresh();
  /// Profile I/O (the buttons call these through file choosers); the outcome is shown and returned.
  Status loadProfileFrom(const std::string& path);
  Status saveProfileTo(const std::string& path);
  /// Applies preset `i` as its button would.
  void applyPreset(size_t i);
  /// Sets one row ("group.key") through its editor, as the operator would.
  bool editValue(const std::string& group_key, double v);
  /// Puts the values back as they were before the last change (emits edited); false with
  /// nothing to undo. The stack keeps the last kUndoDepth changes.
  bool undo();
  size_t undoDepth() const { return undo_.size(); }
  static constexpr size_t kUndoDepth = 100;

 signals:
  /// The bound values changed (an edit, a profile, a preset); `what` says which.
  void edited(const QString& what);

 private:
  std::vector<double> values() const;
  /// After a change: what was shown before it goes on the undo stack.
  void changed(const QString& what);

  std::vector<ParamRow> rows_;
  std::vector<Preset> presets_;
  std::vector<double> shown_;  // the values after the last change
  std::vector<std::vector<double>> undo_;
  QPushButton* undo_button_;
  ParamForm* form_;
  QLabel* status_;
};

}  // namespace waymark::widgets
