// The two kinds of result row and everything made from their schemas: a
// sweep's terminal problem (TauResult) and an identification's start
// (StartResult). Their columns are listed once, here; docs/results.md describes
// them and every file carries them in its `columns` dataset.
#pragma once

#include <string>

#include "io/store/journal.hpp"
#include "io/store/row_schema.hpp"
#include "sweeps/identification/multistart.hpp"
#include "sweeps/time_sweep.hpp"

namespace attain::store {

// The columns every task's row has: its status (failed, stop_reason, status text,
// set in that order) and its timing.
inline constexpr std::size_t kStatusWidth = kMaxStatusLength + 12;

// The status is three columns (failed, stop_reason, status text), set in that order.
template <class Row>
void add_status_columns(Schema<Row>& s) {
  s.push_back(int_column<Row>(
      "failed", "1: no finite result (the row's status says why)",
      [](const Row& r) { return r.status.failed() ? 1 : 0; },
      [](Row& r, int v) { r.status.kind = v != 0 ? TaskKind::kFailed : TaskKind::kOk; }));
  s.push_back(int_column<Row>(
      "stop_reason",
      "the optimiser's stop: 0 cost change, 1 projected gradient, 2 cost floor (converged); 3 iteration limit, "
      "4 evaluation limit, 5 line-search failure (stopped); 6 numerical failure",
      [](const Row& r) { return static_cast<int>(r.status.reason); },
      [](Row& r, int v) { r.status.reason = static_cast<StopReason>(v); }));
  s.push_back(string_column<Row>(
      "status", "ok: <reason>, stopped: <limit> or failed: <why>", kStatusWidth,
      [](const Row& r) { return r.status.text(); },
      [](Row& r, const std::string& text) {
        r.status = TaskStatus::from_record(r.status.failed(), static_cast<int>(r.status.reason), text);
      }));
}

template <class Row>
void add_timing_columns(Schema<Row>& s) {
  s.push_back(double_column<Row>(
      "wall_seconds", "wall time of the task (summed over its parts)", [](const Row& r) { return r.wall_seconds; },
      [](Row& r, double v) { r.wall_seconds = v; }));
  s.push_back(double_column<Row>(
      "cpu_seconds", "thread CPU time of the task", [](const Row& r) { return r.cpu_seconds; },
      [](Row& r, double v) { r.cpu_seconds = v; }));
}

// The task's per-iteration trace (sweeps/campaign/task_trace.hpp): TaskTrace's
// fields, then `parameters` values alpha_1 .. alpha_q (an identification's
// estimates at each iterate, natural units, in the order of its parameters).
template <class Row>
void add_trace_column(Schema<Row>& s, int parameters) {
  std::vector<std::string> fields(TaskTrace::kFields.begin(), TaskTrace::kFields.end());
  for (int j = 1; j <= parameters; ++j) fields.push_back("alpha_" + std::to_string(j));
  s.push_back(ragged_column<Row>(
      "trace",
      "per accepted iterate of every solve the task counts, its start included: the solve (the starting "
      "controls in order, then the polish), iteration, cost J, projected-gradient inf-norm and step 2-norm in the "
      "optimiser's variables, cumulative evaluations and thread CPU seconds" +
          std::string(parameters > 0 ? ", the parameters" : ""),
      std::move(fields), [](const Row& r) -> const std::vector<double>& { return r.trace.values; },
      [parameters](Row& r, std::vector<double> v) {
        r.trace.parameters = parameters;
        r.trace.values = std::move(v);
      }));
}

// What a sweep row's widths are made of.
struct SweepDims {
  int num_states = 0;
  int num_controls = 0;
  int full_intervals = 0;  // every row's control is stored resampled to this N
};

Schema<TauResult> tau_result_schema(const SweepDims& dims);
Schema<StartResult> start_result_schema(int num_parameters);

using SweepJournal = Journal<TauResult>;
using IdentifyJournal = Journal<StartResult>;

// trace: whether the run keeps per-iteration traces (`--no-trace`), a setting a resume repeats.
JournalHeader sweep_journal_header(const std::string& spec_text, const std::string& model, const std::string& strategy,
                                   const std::string& method, const SweepDims& dims, bool trace = true);
JournalHeader identify_journal_header(const std::string& spec_text, const std::string& model, const std::string& method,
                                      int num_parameters, bool trace = true);
// The journal setting (and results-file attribute) that says whether traces are kept: "on" or "off".
inline std::pair<std::string, std::string> trace_setting(bool trace) { return {"trace", trace ? "on" : "off"}; }

SweepJournal::Contents read_sweep_journal(const std::string& path);
IdentifyJournal::Contents read_identify_journal(const std::string& path);

}  // namespace attain::store
