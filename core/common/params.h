// One source of truth for tunable parameters. Every …Params struct publishes a table of ParamSpec
// rows; the GUI builds its forms from them, profiles load and save through them, and a test checks
// that every default lies inside its range. Values travel as double and are cast to the field type.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace waymark {

struct ParamInfo {
  std::string key;    // stable identifier used in profiles, e.g. "block_px"
  std::string label;  // short label for a form
  std::string unit;   // "px", "ms", "" for pure numbers, "enum" for choices, "bool"
  double min = 0;
  double max = 1;
  double step = 1;
  std::string doc;                   // what it does, when to change it, typical value
  std::vector<std::string> choices;  // names of enum values 0..n-1 when unit == "enum"
};

template <class P>
struct ParamSpec {
  ParamInfo info;
  std::function<double(const P&)> get;
  std::function<void(P&, double)> set;
};

/// Builds a table row bound to a data member of P (arithmetic, bool or enum type).
template <class P, class T>
ParamSpec<P> paramField(T P::*member, ParamInfo info) {
  return {std::move(info), [member](const P& p) { return static_cast<double>(p.*member); },
          [member](P& p, double v) { p.*member = static_cast<T>(v); }};
}

/// A parameter group: a key ("binarize"), a title, and the rows of one Params struct.
template <class P>
struct ParamGroup {
  std::string key;
  std::string title;
  std::vector<ParamSpec<P>> specs;
};

/// Clamps v into the row's range and rounds integer-stepped rows to their step.
double clampToSpec(const ParamInfo& info, double v);

/// A row bound to a value somewhere (a form's, a remote console's): type-erased get and set.
struct ParamRow {
  std::string group, group_title;
  ParamInfo info;
  std::function<double()> get;
  std::function<void(double)> set;  // receives a value already clamped to the row's range
};

/// Rows for every spec of a ParamGroup, bound to `target` (which must outlive the rows).
template <class P>
std::vector<ParamRow> rowsFor(const ParamGroup<P>& g, P& target) {
  std::vector<ParamRow> rows;
  for (const auto& spec : g.specs)
    rows.push_back({g.key, g.title, spec.info, [&target, get = spec.get] { return get(target); },
                    [&target, set = spec.set](double v) { set(target, v); }});
  return rows;
}

}  // namespace waymark
