// `attain sweep` on a spec with [parameter_sweep]: the time-optimal sweep at every
// grid point, pooled; the policy table written and summarised.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "engine/errors.hpp"
#include "engine/validate.hpp"
#include "io/cli/commands.hpp"
#include "io/cli/journaled_run.hpp"
#include "io/cli/parse_util.hpp"
#include "io/cli/policy_report.hpp"
#include "io/cli/progress.hpp"
#include "io/cli/quiet_stdout.hpp"
#include "io/cli/sweep_command.hpp"
#ifdef ATTAIN_WITH_MPI
#include "io/mpi/mpi_coordinator.hpp"
#endif
#include "io/store/output_file.hpp"
#include "io/store/parameter_sweep_store.hpp"

namespace attain::cli {

void run_parameter_sweep_command(const SweepOptions& opt, const spec::SweepSpec& s,
                                 std::chrono::steady_clock::time_point t0) {
  const ParameterSweepConfig config = spec::parameter_sweep_config(s, opt.allow_large_grid);
  config.validate();  // the grid's size, now that --allow-large-grid is known
  const ModelInfo& info = s.config.problem.model->info();
  const store::SweepDims dims{info.num_states(), info.num_controls(), s.config.problem.grid.intervals};
  const int axes = static_cast<int>(config.grid.axes.size());
  const store::Schema<PointTauResult> schema = store::point_tau_result_schema(dims, axes);
#ifdef ATTAIN_WITH_MPI
  if (mpi::RankedRun<PointTauResult, PointTaskServer>::serve_if_worker(schema, config, config.base.threads)) return;
#endif
  const store::JournalHeader header = store::parameter_sweep_journal_header(
      s.text, info.name, std::string(to_string(s.config.strategy)), std::string(to_string(s.config.solve.method)),
      dims, axes, s.config.solve.optimizer.record_trace);
  const store::OutputLock lock(opt.output);  // one run per output at a time
  const auto previous_or_done = previous_run<PointTauResult>(opt.output, opt.resume, opt.overwrite, header,
                                                             store::read_parameter_sweep_journal);
  if (!previous_or_done) return;
  const store::ParameterSweepJournal::Contents& previous = *previous_or_done;
  store::OutputFile out(opt.output, opt.overwrite || opt.resume);  // refuse before computing

  const QuietFortranStdout quiet;
  const std::string journal_path = opt.output + ".partial";
  store::ParameterSweepJournal journal(journal_path, header, schema, previous.rows);
  const std::int64_t expected = config.grid.size() * expected_sweep_tasks(s.config);
  ProgressLine progress(static_cast<int>(std::min<std::int64_t>(expected, INT32_MAX)) -
                            static_cast<int>(previous.rows.size()),
                        "best phi", opt.progress);
  store::RunInfo run;
#ifdef ATTAIN_WITH_MPI
  mpi::RankedRun<PointTauResult, PointTaskServer> ranks(schema, config, config.base.threads);
#endif
  const ParameterSweepOutcome outcome = run_journaled(
      journal, progress, [](const PointTauResult& r) { return r.phi; },
      [&](const PointSink& sink, const StopRequest& stop) {
#ifdef ATTAIN_WITH_MPI
        return run_parameter_sweep(config, sink, &previous.rows, stop, ranks.remote());
#else
        return run_parameter_sweep(config, sink, &previous.rows, stop);
#endif
      });
#ifdef ATTAIN_WITH_MPI
  ranks.record(run, static_cast<std::size_t>(outcome.tasks));
#endif
  progress.finish();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  run.command = command_line();
  run.created_utc = store::utc_now_iso8601();
  run.threads = config.base.threads;
  run.wall_seconds = seconds;
  store::write_parameter_sweep_file(out.temporary_path(), s, run, outcome);
  out.commit();
  std::error_code ec;
  std::filesystem::remove(journal_path, ec);

  // The summary is read back from the file, as `attain show` reads it.
  const store::PolicyFile written = store::read_policy_file(opt.output);
  std::ostringstream summary;
  print_policy_table(summary, info.name, written.table, 20);
  summary << "  " << outcome.tasks << " terminal problems in " << format_number(std::round(seconds * 1000) / 1000)
          << " s on " << config.base.threads << " thread(s), " << outcome.rounds << " pooled rounds\n";
  summary << "  results: " << opt.output << '\n';
  quiet.print(summary.str());
  if (std::all_of(written.table.entries.begin(), written.table.entries.end(),
                  [](const PolicyEntry& e) { return e.failed; })) {
    std::cerr << "attain: every terminal problem of every grid point failed; the first: "
              << written.table.entries.front().message << '\n';
    throw ExitCode{kExitNumericalError};
  }
}

}  // namespace attain::cli
