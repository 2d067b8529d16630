#include "io/cli/policy_report.hpp"

#include <cmath>
#include <iomanip>
#include <sstream>

#include "engine/validate.hpp"
#include "io/cli/sweep_answer.hpp"

namespace attain::cli {

namespace {

std::string rounded(double v, int digits) {
  std::ostringstream s;
  s << std::setprecision(digits) << v;
  return s.str();
}

nlohmann::ordered_json number(double v) {
  return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json();
}

}  // namespace

std::string structure_words(const PolicyTable& table, const Policy& p) {
  if (!p.available) return "no policy";
  std::string s;
  for (std::size_t c = 0; c < p.controls.size(); ++c)
    s += (c ? ", " : "") + (c < table.control_names.size() ? table.control_names[c] : "u" + std::to_string(c)) + " " +
         p.controls[c].arcs;
  return s;
}

void print_policy_table(std::ostream& os, const std::string& model, const PolicyTable& table, int max_rows) {
  int reached = 0, failed = 0;
  for (const PolicyEntry& e : table.entries) reached += e.reached ? 1 : 0, failed += e.failed ? 1 : 0;
  const auto points = static_cast<int>(table.entries.size());
  std::string over;
  for (const SweptAxis& a : table.grid.axes) over += (over.empty() ? "" : " x ") + a.name;
  os << model << ": parameter sweep over " << over << " (" << points << " grid points): the target is reached at "
     << reached << ", not reached at " << points - reached - failed << ", failed at " << failed << '\n';
  os << "  ";
  for (const SweptAxis& a : table.grid.axes) os << std::left << std::setw(12) << a.name << ' ';
  os << std::setw(13) << "tau*"
     << "structure and switching times\n";
  for (int p = 0; p < points && p < max_rows; ++p) {
    const PolicyEntry& e = table.entries[static_cast<std::size_t>(p)];
    os << "  ";
    for (double v : e.values) os << std::left << std::setw(12) << format_number(v) << ' ';
    if (e.failed) {
      os << std::setw(13) << "failed" << e.message << '\n';
      continue;
    }
    const bool polished = e.policy.available && e.policy.polished;
    os << std::setw(13)
       << (!e.reached ? "not reached"
           : polished ? rounded(e.policy.tau, 10)
                      : rounded(e.tau_star, 7) + " g");
    if (!e.reached) os << "m0 = " << rounded(e.phi_min, 4) << " at tau0 = " << rounded(e.tau_at_phi_min, 6) << "; ";
    for (std::size_t c = 0; c < e.policy.controls.size(); ++c) {
      const ControlArcs& a = e.policy.controls[c];
      os << (c ? "; " : "") << table.control_names[c] << ' ' << a.arcs;
      for (double t : a.switches) os << ' ' << rounded(t, 5);
    }
    os << '\n';
  }
  if (points > max_rows) os << "  ... " << points - max_rows << " more grid points (attain show --json lists all)\n";
  int polished = 0;
  for (const PolicyEntry& e : table.entries) polished += e.policy.available && e.policy.polished ? 1 : 0;
  os << "  tau* and the switching times polished and certified at " << polished << " of " << reached
     << " points that reach the target" << (polished < reached ? " (g: the grid's tau*, where not)" : "") << '\n';
  const auto changes = structure_changes(table);
  if (changes.empty() && reached > 0) {
    os << "  the switching structure is the same at every grid point with a policy\n";
  } else {
    const std::size_t shown = std::min<std::size_t>(changes.size(), 10);
    for (std::size_t k = 0; k < shown; ++k) {
      const auto [a, b] = changes[k];
      os << "  the switching structure changes between " << table.grid.describe(a) << " ("
         << structure_words(table, table.entries[static_cast<std::size_t>(a)].policy) << ") and "
         << table.grid.describe(b) << " (" << structure_words(table, table.entries[static_cast<std::size_t>(b)].policy)
         << ")\n";
    }
    if (changes.size() > shown) os << "  ... and at " << changes.size() - shown << " more pairs of neighbours\n";
  }
}

nlohmann::ordered_json policy_table_json(const PolicyTable& table) {
  using json = nlohmann::ordered_json;
  json j;
  json axes = json::array();
  for (const SweptAxis& a : table.grid.axes)
    axes.push_back({{"name", a.name},
                    {"quantity", to_string(a.quantity)},
                    {"index", a.index},
                    {"spacing", to_string(a.spacing)},
                    {"unit", a.unit},
                    {"values", a.values}});
  j["axes"] = axes;
  j["phi_tolerance"] = table.phi_tolerance;
  j["intervals"] = table.intervals;
  json points = json::array();
  for (const PolicyEntry& e : table.entries) {
    json p;
    p["point"] = e.point;
    p["values"] = e.values;
    p["failed"] = e.failed;
    p["reached"] = e.reached;
    // The answer first, as `show --json` of a sweep gives it: the polished τ* where certified.
    const bool polished = e.policy.available && e.policy.polished;
    p["tau_star"] = number(polished ? e.policy.tau : e.tau_star);
    p["grid_tau_star"] = number(e.tau_star);
    p["tau_star_source"] = !e.reached ? "not reached" : answer_source(polished);
    p["polish"] = e.policy.polish;
    p["bracket"] = {number(e.bracket_lo), number(e.bracket_hi)};
    p["phi_min"] = number(e.phi_min);
    p["tau_at_phi_min"] = number(e.tau_at_phi_min);
    p["tasks"] = e.tasks;
    p["message"] = e.message;
    json controls = json::object();
    if (e.policy.available)
      for (std::size_t c = 0; c < e.policy.controls.size(); ++c)
        controls[table.control_names[c]] = {{"arcs", e.policy.controls[c].arcs},
                                            {"switches", e.policy.controls[c].switches},
                                            {"bang_fraction", e.policy.controls[c].bang_fraction}};
    p["controls"] = controls;
    points.push_back(p);
  }
  j["points"] = points;
  json changes = json::array();
  for (const auto& [a, b] : structure_changes(table))
    changes.push_back({{"between", {table.grid.describe(a), table.grid.describe(b)}},
                       {"points", {a, b}},
                       {"structures",
                        {structure_words(table, table.entries[static_cast<std::size_t>(a)].policy),
                         structure_words(table, table.entries[static_cast<std::size_t>(b)].policy)}}});
  j["structure_changes"] = changes;
  return j;
}

}  // namespace attain::cli
