#include "io/spec/parameter_sweep_spec.hpp"

#include "engine/errors.hpp"
#include "engine/validate.hpp"

namespace attain::spec {

namespace {

// One axis may hold at most this many values whatever the flags: a range is
// expanded before the grid's size is checked.
constexpr int kMaxAxisValues = 10'000'000;

// The axis of `key` (its name, quantity, index and unit given): a list, or a range.
SweptAxis read_axis(TableReader& t, const std::string& key, SweptAxis a) {
  if (!t.is_table(key)) {
    a.spacing = AxisSpacing::kListed;
    a.values = t.numbers(key);
    if (a.values.empty()) throw InputError(t.where(key) + ": lists no values");
    return a;
  }
  TableReader r = *t.table(key);
  const double from = r.number("from"), to = r.number("to");
  const int points = r.integer("points");
  const std::string spacing = r.choice("spacing", {"linear", "log"}, "linear");
  r.reject_unknown_keys({"from", "to", "points", "spacing"});
  if (points < 2)
    throw InputError(r.where("points") + ": " + std::to_string(points) +
                     " must be at least 2 (list a single value as [" + format_number(from) + "])");
  if (points > kMaxAxisValues)
    throw InputError(r.where("points") + ": " + std::to_string(points) + " is more than " +
                     std::to_string(kMaxAxisValues) + " values on one axis");
  if (!(from < to))
    throw InputError(r.where("to") + ": the range from " + format_number(from) + " to " + format_number(to) +
                     (from == to ? " is empty" : " runs backwards") + ": 'from' must be below 'to'");
  if (spacing == "log") {
    if (from <= 0.0)
      throw InputError(r.where("from") + ": a log range must lie above zero; from = " + format_number(from) +
                       (to > 0.0 && from < 0.0 ? " to " + format_number(to) + " passes through zero" : ""));
    a.spacing = AxisSpacing::kLog;
    a.values = log_range(from, to, points);
    return a;
  }
  a.spacing = AxisSpacing::kLinear;
  a.values = linear_range(from, to, points);
  return a;
}

// The states under [parameter_sweep.x0] or [parameter_sweep.target].
void read_state_axes(TableReader& table, const ModelInfo& info, SweptQuantity quantity, std::vector<SweptAxis>& axes) {
  std::vector<std::string> states;
  for (const auto& s : info.states) states.push_back(s.name);
  for (const std::string& key : table.keys()) {
    int index = -1;
    for (int i = 0; i < info.num_states(); ++i)
      if (info.states[i].name == key) index = i;
    if (index < 0) continue;  // reject_unknown_keys names it, with the states
    axes.push_back(read_axis(table, key,
                             {std::string(to_string(quantity)) + "." + key,
                              quantity,
                              index,
                              AxisSpacing::kListed,
                              {},
                              info.states[index].unit}));
  }
  table.reject_unknown_keys(states);
}

}  // namespace

std::optional<ParameterSweepSection> read_parameter_sweep(TableReader& root, const ModelInfo& info) {
  auto t = root.table("parameter_sweep");
  if (!t) return std::nullopt;
  ParameterSweepSection s;
  std::vector<std::string> known{"x0", "target", "concurrent_points"};
  for (const auto& p : info.parameters) known.push_back(p.name);
  for (const std::string& key : t->keys()) {
    if (key == "concurrent_points") {
      s.concurrent_points = t->integer(key);
    } else if (key == "x0" || key == "target") {
      if (!t->is_table(key))
        throw InputError(t->where(key) + ": expected a table of states, e.g. [parameter_sweep." + key + "] " +
                         (info.states.empty() ? "" : info.states[0].name) + " = [...]");
      TableReader states = *t->table(key);
      read_state_axes(states, info, key == "x0" ? SweptQuantity::kInitialState : SweptQuantity::kTarget, s.grid.axes);
    } else if (const int idx = info.parameter_index(key); idx >= 0) {
      s.grid.axes.push_back(read_axis(
          *t, key, {key, SweptQuantity::kParameter, idx, AxisSpacing::kListed, {}, info.parameters[idx].unit}));
    }
  }
  // A name the model lacks: the message lists its parameters (and x0, target).
  try {
    t->reject_unknown_keys(known);
  } catch (const InputError& e) {
    throw InputError(std::string(e.what()) + " (model '" + info.name + "' parameters, or x0 / target states)");
  }
  return s;
}

}  // namespace attain::spec
