// A form built from parameter-table rows (label, unit, range, step, choices and documentation
// from core): a spin box, check box or choice per row, grouped by stage. Rows are type-erased
// (get/set closures), so any ParamGroup can be shown; the owner keeps the values.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <QWidget>

#include "common/params.h"

namespace waymark::widgets {

using waymark::ParamRow;

class ParamForm : public QWidget {
  Q_OBJECT
 public:
  explicit ParamForm(std::vector<ParamRow> rows, QWidget* parent = nullptr);
  /// Shows every row's current value; emits nothing.
  void refresh();
  /// Sets one row ("group.key") through its editor, as the operator would.
  bool editValue(const std::string& group_key, double v);

 signals:
  void edited(const QString& group_key, double value);

 private:
  struct Editor {
    ParamRow row;
    std::function<void(double)> show;
  };
  std::vector<Editor> editors_;
  bool updating_ = false;
};

}  // namespace waymark::widgets
