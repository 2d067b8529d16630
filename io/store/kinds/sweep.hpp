// A sweep's results file (kind "sweep"): its layout, written and read (docs/results.md).
#pragma once

#include <H5Cpp.h>

#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "io/store/attribute_schema.hpp"
#include "io/store/results_file.hpp"
#include "sweeps/time_sweep/optimal_trajectory.hpp"
#include "sweeps/time_sweep/polish.hpp"
#include "sweeps/time_sweep.hpp"

namespace attain::store {

// What a sweep's file ends with, asked for once everything else is written, so that the
// caller can still be computing it meanwhile (the polish runs beside the writing):
// the provenance (the run's wall time counts the polish) and the polish, or null.
struct SweepFileEnd {
  RunInfo run;
  const PolishResult* polished = nullptr;  // τ* polished by switching times (/sweep/polished)
};

// optimal: at τ* (or τ0); below: at the unreached end of the final bracket (or null).
void write_sweep_file(const std::string& path, const TimeSweepConfig& config, const SpecCopy& spec,
                      const SweepOutcome& outcome, const OptimalTrajectory* optimal, const OptimalTrajectory* below,
                      const std::function<SweepFileEnd()>& end);

// A sweep's (and a parameter sweep's base) problem, beside the provenance in the root.
struct SweepProblemAttributes {
  std::vector<std::string> control_names, control_units;
  std::vector<double> control_lower, control_upper, x0, target, weights;
};
const AttributeSchema<SweepProblemAttributes>& sweep_problem_schema();

// The sweep's settings. points_name: "points" for a single sweep; a parameter sweep's
// "points" are its grid points, so it says "tau_points".
struct SweepSettings {
  double tau_min = 0, tau_max = 0;
  int points = 0;
  double phi_tolerance = 0, refine_to = 0;
  std::string strategy, method, trace;
  int full_intervals = 0;
};
AttributeSchema<SweepSettings> sweep_settings_schema(const std::string& points_name);
SweepSettings sweep_settings(const TimeSweepConfig& c);

// What /sweep says of the run besides its rows: how it ended, and its settings.
struct SweepAttributes {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  double tau_star = kNaN;
  bool reached = false;
  double phi_min = kNaN, tau_at_phi_min = kNaN, bracket_lo = kNaN, bracket_hi = kNaN;
  int optimal_task = -1;
  std::string message;
  // The answer: the polished τ* where its certificate holds, else the grid's tau_star.
  double answer_tau_star = kNaN;
  std::string answer;  // "polished and certified", "the grid's" or "not reached" ("": an older file)
  SweepSettings settings;
};
const AttributeSchema<SweepAttributes>& sweep_attributes_schema();

// /sweep/optimal and /sweep/optimal_below in brief: where, the switching times per
// control, the share on a bound and the sign check.
struct TrajectorySummary {
  double tau = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> bang_fraction, sign_agreement;
  std::vector<std::vector<double>> switching_times;  // per control
};

// A sweep's results file, read back (attain show; the plots read it from Python).
struct SweepFile {
  Provenance provenance;
  SweepProblemAttributes problem;
  SweepAttributes sweep;
  std::vector<TauResult> tasks;
  std::optional<TrajectorySummary> optimal;
  std::optional<PolishResult> polished;  // absent in files from before the polish
};
// The file's own kind must be "sweep" (InputError otherwise); f is open.
SweepFile read_sweep_file(const H5::H5File& f);
SweepFile read_sweep_file(const std::string& path, bool ignore_checksum = false);
// Beside the provenance, the root attributes of every sweep's file: the controls'
// names, units and bounds, and the (base) problem's x0, target and weights.
SweepProblemAttributes sweep_problem_attributes(const TerminalProblemData& problem);

}  // namespace attain::store
