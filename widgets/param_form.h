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

struct ParamRow {
  std::string group, group_title;
  ParamInfo info;
  std::function<double()> get;
  std::function<void(double)> set;  // receives a value already clamped to the row's range
};

/// Rows for every spec of a ParamGroup, bound to `target` (which must outlive the form).
template <class P>
std::vector<ParamRow> rowsFor(const ParamGroup<P>& g, P& target) {
  std::vector<ParamRow> rows;
  for (const auto& spec : g.specs)
    rows.push_back({g.key, g.title, spec.info, [&target, get = spec.get] { return get(target); },
                    [&target, set = spec.set](double v) { set(target, v); }});
  return rows;
}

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
