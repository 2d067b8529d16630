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
#include "io/cli/sweep_command.hpp"
#include "io/store/kinds/parameter_sweep.hpp"

namespace attain::cli {

void run_parameter_sweep_command(const SweepOptions& opt, const spec::SweepSpec& s,
                                 std::chrono::steady_clock::time_point t0) {
  ParameterSweepConfig config = spec::parameter_sweep_config(s, opt.allow_large_grid);
  config.polish = !opt.no_polish;
  config.validate();  // the grid's size, now that --allow-large-grid is known
  const ModelInfo& info = s.config.problem.model->info();
  const store::SweepDims dims{info.num_states(), info.num_controls(), s.config.problem.grid.intervals};
  const int axes = static_cast<int>(config.grid.axes.size());
  JournaledKind<PointTauResult> kind{
      store::parameter_sweep_journal_header(s.text, info.name, std::string(to_string(s.config.strategy)),
                                            std::string(to_string(s.config.solve.method)), dims, axes,
                                            s.config.solve.optimizer.record_trace),
      store::point_tau_result_schema(dims, axes), store::read_parameter_sweep_journal, "best phi"};
  kind.header.source = opt.spec;
  JournaledCommand<PointTauResult, PointTaskServer> run(opt.run, std::move(kind), config, config.base.threads);
  if (run.nothing_to_do()) return;
  const ParameterSweepOutcome outcome = run.solve(
      config.grid.size() * expected_sweep_tasks(s.config), [](const PointTauResult& r) { return r.phi; },
      [](const ParameterSweepOutcome& o) { return o.tasks; },
      [&](const PointSink& sink, const std::vector<PointTauResult>* previous, const StopRequest& stop,
          campaign::RemoteSolver<PointTauResult>* remote) {
        return run_parameter_sweep(config, sink, previous, stop, remote);
      });
  const auto t1 = std::chrono::steady_clock::now();
  const double seconds = std::chrono::duration<double>(t1 - t0).count();
  run.stamp(config.base.threads, t0, t1);
  store::write_parameter_sweep_file(run.temporary_path(), config, {s.path, s.text}, run.info(), outcome);
  run.commit();

  // The summary is read back from the file, as `attain show` reads it.
  const store::PolicyFile written = store::read_policy_file(opt.run.output);
  std::ostringstream summary;
  print_policy_table(summary, info.name, written.table, 20);
  summary << "  " << outcome.tasks << " terminal problems in " << format_number(std::round(seconds * 1000) / 1000)
          << " s on " << config.base.threads << " thread(s), " << outcome.rounds << " pooled rounds\n";
  summary << "  results: " << opt.run.output << '\n';
  run.print(summary.str());
  if (std::all_of(written.table.entries.begin(), written.table.entries.end(),
                  [](const PolicyEntry& e) { return e.failed; }))
    throw EveryTaskFailed("every terminal problem of every grid point failed; the first: " +
                          written.table.entries.front().message);
}

}  // namespace attain::cli
