// One source of truth for tunable parameters. Every …Params struct publishes a table of ParamSpec
// rows; the GUI builds its forms from them, profiles load and save through them, and a test checks
// that every default lies inside its range. Values travel as double and are cast to the field type.
#pragma once

#include <functional>
#include <string>
#include <utility>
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

/// A row bound to a value somewhere (a form's, a profile's, the agent's): type-erased get and set.
struct ParamRow {
  std::string table;  // "pipeline", "mission", "localization", "navigation"
  std::string group, group_title;
  ParamInfo info;
  std::function<double()> get;
  std::function<void(double)> set;  // receives a value already clamped to the row's range

  /// "<group>.<key>": the row's name in its table, its profile and /parameters.
  std::string key() const { return group + "." + info.key; }
};

/// One settings struct's whole table: its name, then each group's rows bound to the part of Root
/// the group tunes. This is the one route a parameter takes: bind() gives the rows that the
/// window's forms, the profiles (common/param_profile.h) and the agent's parameters all take, and
/// values() what /parameters carries.
template <class Root>
class ParamTable {
 public:
  struct Row {
    std::string group, group_title;
    ParamSpec<Root> spec;
  };

  explicit ParamTable(std::string name) : name_(std::move(name)) {}

  /// Adds a group's rows. `part` returns the part of Root the group tunes, from a Root& and a
  /// const Root& alike: `[](auto& r) -> auto& { return r.nav.dwa; }`.
  template <class Sub, class Part>
  ParamTable& add(const ParamGroup<Sub>& g, Part part) {
    for (const ParamSpec<Sub>& s : g.specs)
      rows_.push_back({g.key,
                       g.title,
                       {s.info, [get = s.get, part](const Root& r) { return get(part(r)); },
                        [set = s.set, part](Root& r, double v) { set(part(r), v); }}});
    return *this;
  }

  const std::string& name() const { return name_; }
  const std::vector<Row>& rows() const { return rows_; }

  /// Every row bound to `target`, which must outlive the rows.
  std::vector<ParamRow> bind(Root& target) const {
    std::vector<ParamRow> out;
    for (const Row& r : rows_)
      out.push_back({name_, r.group, r.group_title, r.spec.info,
                     [&target, get = r.spec.get] { return get(target); },
                     [&target, set = r.spec.set](double v) { set(target, v); }});
    return out;
  }

  /// Every row's "<group>.<key>" and its value in p.
  std::vector<std::pair<std::string, double>> values(const Root& p) const {
    std::vector<std::pair<std::string, double>> out;
    for (const Row& r : rows_) out.emplace_back(r.group + "." + r.spec.info.key, r.spec.get(p));
    return out;
  }

 private:
  std::string name_;
  std::vector<Row> rows_;
};

}  // namespace waymark
