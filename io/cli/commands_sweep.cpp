// `attain sweep`: φ(τ) over a grid of final times, τ* located and refined.
#include <fcntl.h>
#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <sstream>
#include <iostream>
#include <memory>
#include <exception>
#include <optional>

#include "engine/errors.hpp"
#include "engine/validate.hpp"
#include "io/cli/commands.hpp"
#include "io/cli/sweep_answer.hpp"
#include "io/cli/journaled_run.hpp"
#include "io/cli/memory_guard.hpp"
#include "io/cli/model_libraries.hpp"
#include "io/cli/parse_util.hpp"
#include "io/cli/sweep_command.hpp"
#include "io/spec/sweep_spec.hpp"
#include "io/store/output_file.hpp"
#include "io/store/result_rows.hpp"
#include "io/store/kinds/sweep.hpp"
#include "sweeps/time_sweep/optimal_trajectory.hpp"
#include "sweeps/time_sweep/polish.hpp"

namespace attain::cli {

int expected_sweep_tasks(const TimeSweepConfig& c) {
  const double spacing = (c.tau_max - c.tau_min) / (c.points - 1);
  const int rounds =
      static_cast<int>(std::ceil(std::log(std::max(spacing / c.refine_to, 1.0)) / std::log(c.refine_points + 1.0)));
  return c.points + 2 + rounds * c.refine_points;
}

MemoryEstimate sweep_memory(const TimeSweepConfig& c) {
  const ModelInfo& info = c.problem.model->info();
  const double n = info.num_states(), m = info.num_controls(), N = c.problem.grid.intervals;
  const double steps = N * c.problem.grid.steps_per_interval;
  const double tasks = expected_sweep_tasks(c);
  // Kept per task: its controls, twice (the outcome and the journal's queue); per
  // thread: the RK4 workspace (nodes, slopes, stage Jacobians, costates) and the
  // optimiser's n × N·m sensitivities, three copies.
  const double per_task = 2.0 * N * m * 8.0;
  const double per_thread = steps * n * (6.0 + 4.0 * (n + m + 1.0)) * 8.0 + 3.0 * n * N * m * 8.0;
  MemoryEstimate e;
  e.bytes = tasks * per_task + c.threads * per_thread;
  e.made_of = format_number(tasks) + " terminal problems × " + format_number(N) + " intervals × " + format_number(m) +
              " control(s) × 16 bytes, and " + format_bytes(per_thread) + " per thread";
  e.lower = c.problem.grid.steps_per_interval > 1 ? "[controls] intervals or steps_per_interval, or [sweep] points"
                                                  : "[controls] intervals or [sweep] points";
  return e;
}

namespace {

// Nine decimals: what the polish resolves (the grid's τ* is good to about four).
std::string nine_digits(double v) {
  std::ostringstream os;
  os << std::fixed << std::setprecision(9) << v;
  return os.str();
}

void print_polished(std::ostream& os, const ModelInfo& info, const PolishResult& p) {
  if (!p.polished) {
    os << "  polish: " << p.status << '\n';
    return;
  }
  os << "  polished: tau* = " << nine_digits(p.tau) << " (the grid's " << format_number(p.grid_tau) << "), "
     << p.iterations << " Newton iterations, " << format_number(std::round(p.seconds * 1000) / 1000) << " s\n";
  for (int c = 0; c < info.num_controls(); ++c) {
    const std::vector<double> t = p.control.times_of(c);
    os << "    " << info.controls[c].name << " switches at";
    if (t.empty()) os << " (none)";
    for (double v : t) os << ' ' << nine_digits(v);
    os << '\n';
  }
  os << "  " << p.certificate.verdict << '\n';
}

void print_summary(std::ostream& os, const spec::SweepSpec& s, const SweepOutcome& o, const OptimalTrajectory* opt,
                   const OptimalTrajectory* below, const PolishResult& polished, double seconds, int threads) {
  const ModelInfo& info = s.config.problem.model->info();
  std::ostream& std_cout = os;
  std_cout << s.model << ": "
           << answer_first(o.message, polished.polished && polished.certificate.certified, polished.tau) << '\n';
  if (opt != nullptr) {
    for (int c = 0; c < info.num_controls(); ++c) {
      std_cout << "  " << info.controls[c].name << ": " << opt->switching_times[c].size() << " switch(es)";
      for (double t : opt->switching_times[c]) std_cout << ' ' << format_number(std::round(t * 1e4) / 1e4);
      std_cout << "; " << std::round(100.0 * opt->bang_fraction[c]) << "% of intervals on a bound";
      // The check needs the terminal problem's costate, which vanishes at τ*: take it
      // from the unreached end of the bracket when there is one.
      const OptimalTrajectory* check = below != nullptr ? below : opt;
      if (std::isfinite(check->sign_agreement[c]))
        std_cout << "; sign check (eq. 3.2-3.3) " << std::round(1000.0 * check->sign_agreement[c]) / 10.0
                 << "% at tau = " << format_number(check->tau);
      std_cout << '\n';
    }
  }
  print_polished(std_cout, info, polished);
  std_cout << "  " << o.tasks.size() << " terminal problems in " << format_number(std::round(seconds * 1000) / 1000)
           << " s on " << threads << " thread(s)\n";
}

void run_sweep(const SweepOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::string> inputs = command_model_libraries(opt.run.models);
  inputs.push_back(opt.spec);
  store::refuse_output_over_inputs(opt.run.output, inputs);
  spec::SweepSpec s = spec::read_sweep_spec(opt.spec, command_registry(opt.run.models));
  store::refuse_output_over_inputs(opt.run.output, {s.model_library});
  if (!opt.strategy.empty()) s.config.strategy = parse_sweep_strategy(opt.strategy, "--strategy");
  if (!opt.method.empty()) s.config.solve.method = parse_optimizer_method(opt.method, "--method");
  s.config.solve.optimizer.record_trace = !opt.run.no_trace;
  s.config.threads = resolve_threads(opt.run.threads);
  s.config.validate();
  if (s.parameter_sweep) {
    run_parameter_sweep_command(opt, s, t0);
    return;
  }
  if (opt.allow_large_grid)
    throw InputError("--allow-large-grid", "is for a spec with [parameter_sweep]; '" + opt.spec + "' has none");
  check_memory(sweep_memory(s.config), opt.allow_large);
  const ModelInfo& info = s.config.problem.model->info();
  const store::SweepDims dims{info.num_states(), info.num_controls(), s.config.problem.grid.intervals};
  JournaledKind<TauResult> kind{
      store::sweep_journal_header(s.text, info.name, std::string(to_string(s.config.strategy)),
                                  std::string(to_string(s.config.solve.method)), dims,
                                  s.config.solve.optimizer.record_trace),
      store::tau_result_schema(dims), store::read_sweep_journal, "best phi"};
  // Across ranks, every rank has read and checked the same spec; all but rank 0 serve tasks.
  kind.header.source = opt.spec;
  JournaledCommand<TauResult, TauTaskServer> run(opt.run, std::move(kind), s.config, s.config.threads);
  if (run.nothing_to_do()) return;
  const SweepOutcome outcome = run.solve(
      expected_sweep_tasks(s.config), [](const TauResult& r) { return r.phi; },
      [](const SweepOutcome& o) { return o.tasks.size(); },
      [&](const TaskSink& sink, const std::vector<TauResult>* previous, const StopRequest& stop,
          campaign::RemoteSolver<TauResult>* remote) {
        return run_time_sweep(s.config, sink, previous, stop, remote);
      });
  auto trajectory_of = [&](int task) -> std::optional<OptimalTrajectory> {
    if (task < 0 || outcome.tasks[task].status.failed()) return std::nullopt;
    const TauResult& r = outcome.tasks[task];
    TerminalProblemData d = s.config.problem;
    d.grid.tau = r.tau;
    d.grid.intervals = r.intervals;
    return compute_optimal_trajectory(TerminalProblem(d), r.u);
  };
  const std::optional<OptimalTrajectory> optimal = trajectory_of(outcome.optimal_task);
  const std::optional<OptimalTrajectory> below = trajectory_of(outcome.bracket_lo_task);
  // What the summary's "terminal problems in" line counts: the polish prints its own time.
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // The polish runs beside the writing of the file's tables and trajectories, which do
  // not need it: the robot's 4 ms of polish hide behind the file's 7. It is a task for
  // OpenMP's team, whose threads are still awake from the sweep (a new thread would wait
  // for a core they spin on); the other threads help compress the tables' chunks. With
  // one thread the polish comes first. The polish is deterministic, so the file does not
  // depend on this; the run's wall time ends with it, as it would without the overlap.
  PolishResult polished;
  std::chrono::steady_clock::time_point polish_end;
  const auto polish = [&] {
    if (opt.no_polish) {
      polished.outcome = PolishOutcome::kSkipped;
      polished.status = "skipped: --no-polish";
    } else {
      polished = polish_keeping_the_sweep(s.config, outcome);
    }
    polish_end = std::chrono::steady_clock::now();
  };
  std::exception_ptr write_failure;
#pragma omp parallel num_threads(opt.no_polish ? 1 : s.config.threads)
#pragma omp single
  {
    if (omp_get_num_threads() > 1) {
#pragma omp task default(shared)
      polish();
    } else {
      polish();
    }
    try {  // nothing may leave an OpenMP region
      store::write_sweep_file(run.temporary_path(), s.config, {s.path, s.text}, outcome, optimal ? &*optimal : nullptr,
                              below ? &*below : nullptr, [&] {
#pragma omp taskwait
                                run.stamp(s.config.threads, t0, polish_end);
                                return store::SweepFileEnd{run.info(), &polished};
                              });
    } catch (...) {
      write_failure = std::current_exception();
    }
  }  // the region's barrier: the polish has finished, also when the writing failed
  if (write_failure) std::rethrow_exception(write_failure);
  std::ostringstream summary;
  print_summary(summary, s, outcome, optimal ? &*optimal : nullptr, below ? &*below : nullptr, polished, seconds,
                s.config.threads);
  summary << "  results: " << opt.run.output << '\n';
  run.commit();
  run.print(summary.str());
  if (std::all_of(outcome.tasks.begin(), outcome.tasks.end(), [](const TauResult& r) { return r.status.failed(); }))
    throw EveryTaskFailed("every terminal problem failed; the first: " + outcome.tasks.front().status.text());
}

}  // namespace

void add_sweep_command(CLI::App& app) {
  auto o = std::make_shared<SweepOptions>();
  auto* cmd = app.add_subcommand("sweep",
                                 "Solve the terminal problems min ½‖W(x(τ) − x_d)‖² over a grid of final times τ "
                                 "concurrently, map φ(τ), locate the minimum time τ* and refine it.");
  cmd->add_option("spec", o->spec, "Sweep spec (TOML), e.g. specs/cylindrical_robot.toml")->required();
  add_run_options(cmd, o->run, "Results file (HDF5)", "terminal problems");
  cmd->add_option("--strategy", o->strategy,
                  "grid (concurrent grid + k-section, default) or thesis (sequential Step 7 search)");
  cmd->add_option("--method", o->method, "Override [solver] method: lm (default), lbfgs or cg");
  cmd->add_flag("--no-polish", o->no_polish,
                "Keep the grid's tau*: do not polish it by switching times (polished and certified by default, "
                "at every point of a parameter sweep too)");
  add_allow_large_option(cmd, o->allow_large, "a sweep");
  cmd->add_flag("--allow-large-grid", o->allow_large_grid,
                "Run a [parameter_sweep] of more than a million grid points (each is a whole sweep)");
  cmd->footer(
      "Every finished task is appended to OUTPUT.partial at once; OUTPUT appears when the\n"
      "run completes. A killed run continues with --resume.\n"
      "A spec with [parameter_sweep] runs the sweep at every point of its grid and stores the\n"
      "policy table (recall a policy with `attain policy`).\n"
      "Example:\n  attain sweep specs/cylindrical_robot.toml -o robot.h5 --threads 2\n"
      "  attain sweep specs/cylindrical_robot.toml -o robot.h5 --resume");
  cmd->callback([o] { run_sweep(*o); });
}

}  // namespace attain::cli
