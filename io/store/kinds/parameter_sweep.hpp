// A parameter sweep in files: its journal rows (a sweep's row with its grid
// point), and the results file — the policy table under /policy, one row per
// grid point, beside every terminal problem's row (docs/results.md).
#pragma once

#include <string>

#include "io/store/kinds/sweep.hpp"
#include "sweeps/parameter_sweep.hpp"
#include "io/store/journal.hpp"
#include "io/store/result_rows.hpp"
#include "io/store/row_schema.hpp"
#include "io/store/kinds/sweep.hpp"
#include "sweeps/parameter_sweep.hpp"
#include "sweeps/parameter_sweep/policy_table.hpp"

namespace attain::store {

// A terminal problem's row with its grid point: task_id (run-wide), point,
// point_task, values, then the sweep row's columns. with_controls = false leaves
// out the control (the results file keeps one per grid point, in the policy).
Schema<PointTauResult> point_tau_result_schema(const SweepDims& dims, int axes, bool with_controls = true);

using ParameterSweepJournal = Journal<PointTauResult>;

JournalHeader parameter_sweep_journal_header(const std::string& spec_text, const std::string& model,
                                             const std::string& strategy, const std::string& method,
                                             const SweepDims& dims, int axes, bool trace = true);
ParameterSweepJournal::Contents read_parameter_sweep_journal(const std::string& path);

// The policy table's columns; switches[c]: the width of control c's switching times.
Schema<PolicyEntry> policy_schema(const SweepDims& dims, const std::vector<std::string>& control_names, int axes,
                                  const std::vector<int>& switches);

void write_parameter_sweep_file(const std::string& path, const ParameterSweepConfig& config, const SpecCopy& spec,
                                const RunInfo& run, const ParameterSweepOutcome& outcome);

// What `attain policy` needs of a results file: the table and the spec that made it.
struct PolicyFile {
  Provenance provenance;
  PolicyTable table;
  std::string model;
  std::string spec_text;
  std::string spec_path;
};
// InputError when `path` is not a parameter sweep's results file.
PolicyFile read_policy_file(const std::string& path);

}  // namespace attain::store
