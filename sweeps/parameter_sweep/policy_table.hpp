// The policy table of a parameter sweep — one entry per grid point: its values,
// τ* (or m0 and τ0), and its policy — and the recall of a policy at any values:
// the grid point itself, the nearest one, or an interpolation of τ* and of the
// switching times between neighbouring grid points whose switching structure is
// the same. Interpolation never crosses a change of structure: the recall says
// where the structure changes and uses the nearest point instead.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "sweeps/parameter_sweep.hpp"

namespace attain {

struct PolicyEntry {
  int point = 0;
  std::vector<double> values;
  bool failed = false;  // no finite result at this point
  bool reached = false;
  double tau_star = std::numeric_limits<double>::quiet_NaN();
  double bracket_lo = std::numeric_limits<double>::quiet_NaN();
  double bracket_hi = std::numeric_limits<double>::quiet_NaN();
  double phi_min = std::numeric_limits<double>::quiet_NaN();         // m0
  double tau_at_phi_min = std::numeric_limits<double>::quiet_NaN();  // τ0
  int tasks = 0;
  std::string message;
  Policy policy;
};

struct PolicyTable {
  ParameterGrid grid;
  std::vector<std::string> control_names;
  std::vector<double> lower, upper;  // control bounds (not swept)
  int intervals = 0;                 // N of every stored control
  double phi_tolerance = 0.0;
  std::vector<PolicyEntry> entries;  // in grid order
};

PolicyEntry make_policy_entry(const ParameterGrid& grid, const PointOutcome& o);

// Neighbouring grid points (one step along one axis), both with a policy, whose
// switching structures differ: where the structure changes.
std::vector<std::pair<int, int>> structure_changes(const PolicyTable& table);

enum class RecallMethod { kGridPoint, kNearest, kInterpolated, kExtrapolated };
std::string_view to_string(RecallMethod m);  // "grid point", "nearest", "interpolated", "extrapolated"

struct RecallOptions {
  bool nearest = false;      // never interpolate
  bool extrapolate = false;  // allow values outside the grid
};

struct RecalledPolicy {
  RecallMethod method = RecallMethod::kNearest;
  std::vector<double> at;             // the values asked for
  std::vector<int> points;            // the grid points used
  std::vector<double> weights;        // their weights (interpolation), or {1}
  bool reached = false;               // the points used reach the target
  bool polished = false;              // their τ* and switching times are all polished and certified
  double tau = 0.0;                   // τ* (or τ0 of the nearest point)
  std::vector<ControlArcs> controls;  // the arcs and switching times
  int intervals = 0;
  std::vector<double> u;  // intervals × m on [0, tau]
  std::string note;       // why the recall is what it is (a change of structure, a failed neighbour)
  // polish_recall: tau, controls and u are the τ* and switching times polished at `at`
  // and certified; what the table gave is kept in recalled_tau and recalled_controls.
  bool polished_here = false;
  std::string polish;  // how the polish at `at` ended ("": not tried)
  double recalled_tau = std::numeric_limits<double>::quiet_NaN();
  std::vector<ControlArcs> recalled_controls;
};

// `at`: one value per axis. InputError (field "--at <axis>") for a wrong count, a
// non-finite value, or a value outside the grid without options.extrapolate; and
// when no grid point near `at` has a policy.
RecalledPolicy recall_policy(const PolicyTable& table, const std::vector<double>& at, const RecallOptions& options);

// The recalled policy polished at its values: the switching-time problem of `problem` (the
// problem at r.at, with the table's N) solved from r's τ and switching times, and certified
// as a sweep's polish is (sweeps/time_sweep/polish.hpp). Interpolating the table's
// switching times is exact only to second order in the grid's step (the robot-load table
// misses by φ = 1.6e-3 at m_l = 0.1 kg); the polish removes that. When certified, r's tau,
// controls and u become the polish's; otherwise r stays as it was and `polish` says why.
// A recall that does not reach the target is returned as it is.
RecalledPolicy polish_recall(RecalledPolicy r, const TerminalProblemData& problem, const PolishOptions& options = {});

}  // namespace attain
