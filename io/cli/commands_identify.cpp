// `attain identify`: multi-start parameter identification.
#include <omp.h>

#include <chrono>
#include <filesystem>
#include <cmath>
#include <iostream>
#include <memory>
#include <sstream>

#include "engine/errors.hpp"
#include "engine/validate.hpp"
#include "io/cli/commands.hpp"
#include "io/cli/identify_report.hpp"
#include "io/cli/journaled_run.hpp"
#include "io/cli/memory_guard.hpp"
#include "io/cli/model_libraries.hpp"
#include "io/cli/parse_util.hpp"
#include "io/cli/petab_study.hpp"
#include "io/petab/petab_identify.hpp"
#include "io/data/observations.hpp"
#include "io/spec/identify_spec.hpp"
#include "io/store/result_rows.hpp"
#include "io/store/kinds/identify.hpp"
#include "io/store/output_file.hpp"

namespace attain::cli {

namespace {

struct IdentifyOptions {
  std::string spec, method;
  RunOptions run;  // -o, --threads, --overwrite, --resume, --progress, --no-trace, --models
  bool pypesto_history = false;
  bool allow_large = false;
  int starts = 0;  // a PEtab problem's (0: 100)
  int seed = 1;
};

}  // namespace

bool is_petab_problem(const std::string& path) {
  const auto ends_with = [&](const std::string& suffix) {
    return path.size() > suffix.size() && path.compare(path.size() - suffix.size(), suffix.size(), suffix) == 0;
  };
  return ends_with(".yaml") || ends_with(".yml");
}

spec::IdentifySpec petab_identify_spec(const std::string& path, const ModelRegistry& registry, int starts, int seed) {
  const petab::PetabProblem problem = petab::read_petab(path);
  const petab::PetabModel compiled = petab::compile_petab_model(
      problem, [&](const std::string& source, const std::string& name) { return registry.build_inline(source, name); });
  petab::PetabIdentification identification = petab::petab_identification(problem, compiled);
  spec::IdentifySpec s;
  s.path = path;
  s.text = petab::petab_text(problem);
  s.model = problem.sbml.model.name;
  s.data_source = identification.words;
  // The files it reads besides the YAML: no output of the run may be one of them.
  s.data_paths = problem.table_paths;
  s.data_paths.push_back(problem.sbml_path);
  s.config.problem = std::move(identification.problem);
  if (starts < 0) throw InputError("--starts", std::to_string(starts) + " must be at least 1");
  s.config.starts = starts == 0 ? 100 : starts;
  s.config.seed = static_cast<std::uint64_t>(seed);
  // Not refined at rtol 1e-12: for Boehm_JProteomeRes2014 (stiff, BDF) the re-solve took 57 s against
  // 1.4 s for four starts, to move its flattest direction only.
  s.config.refine_rtol = 0.0;
  s.config.validate();
  (void)IdentificationProblem(s.config.problem);  // every check of the problem, before anything runs
  return s;
}

namespace {

void run_identify(const IdentifyOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::string> inputs = command_model_libraries(opt.run.models);
  inputs.push_back(opt.spec);
  store::refuse_output_over_inputs(opt.run.output, inputs);
  const bool petab_problem = is_petab_problem(opt.spec);
  if (!petab_problem && (opt.starts != 0 || opt.seed != 1))
    throw InputError(opt.starts != 0 ? "--starts" : "--seed",
                     "is a PEtab problem's (a spec gives them in [multistart])");
  spec::IdentifySpec s = petab_problem
                             ? petab_identify_spec(opt.spec, command_registry(opt.run.models), opt.starts, opt.seed)
                             : spec::read_identify_spec(opt.spec, command_registry(opt.run.models));
  // Before the data are read or made.
  std::vector<std::string> read_later = s.data_paths;
  read_later.push_back(s.model_library);
  store::refuse_output_over_inputs(opt.run.output, read_later);
  // An experiment's `write` may be neither a file the run reads nor another one's `write`.
  std::vector<std::string> written;
  for (const spec::DataSource& source : s.data) {
    if (source.write.empty()) continue;
    std::vector<std::string> taken = read_later;
    taken.insert(taken.end(), written.begin(), written.end());
    taken.push_back(opt.spec);
    taken.push_back(opt.run.output);
    store::refuse_output_over_inputs(source.write, taken, "[data] write");
    written.push_back(source.write);
  }
  if (!petab_problem) data::load_data(s);
  if (!opt.method.empty()) s.config.method = parse_optimizer_method(opt.method, "--method");
  s.config.optimizer.record_trace = !opt.run.no_trace;
  if (opt.pypesto_history && opt.run.no_trace)
    throw InputError("--pypesto-history", "writes the starts' traces, which --no-trace turns off");
  s.config.threads = resolve_threads(opt.run.threads);
  const int q = static_cast<int>(s.config.problem.estimated.size());
  {
    // Kept per start: its parameters, gradient, Hessian and trace (about 60 iterates);
    // per thread: the residuals and their sensitivities, twice (r, S and the optimiser's copy).
    double K = 0.0;
    for (const Experiment& x : s.config.problem.experiments) K += static_cast<double>(x.data.t.size());
    const double n = s.config.problem.model->num_states();
    const double per_start = (q * (q + 4.0) + 60.0 * (7.0 + q) + 32.0) * 8.0;
    const double per_thread = 2.0 * K * n * (1.0 + q) * 8.0;
    MemoryEstimate e;
    e.bytes = s.config.starts * per_start + s.config.threads * per_thread + K * (n + 1.0) * 8.0;
    e.made_of = std::to_string(s.config.starts) + " starts × " + format_bytes(per_start) + ", and " +
                format_bytes(per_thread) + " per thread for " + format_number(K) + " samples";
    e.lower = "[multistart] starts or [data] samples";
    check_memory(e, opt.allow_large);
  }
  JournaledKind<StartResult> kind{
      store::identify_journal_header(s.text, s.model, std::string(to_string(s.config.method)), q,
                                     s.config.optimizer.record_trace),
      store::start_result_schema(q), store::read_identify_journal, "best cost"};
  // Across ranks, every rank has read and checked the same spec; all but rank 0 serve starts.
  kind.header.source = opt.spec;
  JournaledCommand<StartResult, StartServer> run(opt.run, std::move(kind), s.config, s.config.threads);
  if (run.nothing_to_do()) return;
  for (std::size_t e = 0; e < s.data.size(); ++e)
    if (!s.data[e].write.empty())
      data::write_observations_csv(s.data[e].write, s.config.problem.experiments[e].data,
                                   s.config.problem.observables());
  const MultiStartOutcome o = run.solve(
      s.config.starts, [](const StartResult& r) { return r.cost; },
      [](const MultiStartOutcome& o) { return o.starts.size(); },
      [&](const StartSink& sink, const std::vector<StartResult>* previous, const std::function<bool()>& stop,
          campaign::RemoteSolver<StartResult>* remote) {
        return run_multistart(s.config, sink, previous, stop, remote);
      });
  const auto t1 = std::chrono::steady_clock::now();
  const double seconds = std::chrono::duration<double>(t1 - t0).count();
  const IdentificationFit fit = compute_fit(s.config.problem, o);
  const RefinedEstimate refined = refine_best_estimate(s.config, o);
  const SearchScaleView search_scale = search_scale_view(s.config.problem, o);
  run.stamp(s.config.threads, t0, t1);
  store::write_identify_file(run.temporary_path(), s.config, {s.path, s.text}, s.data_source, run.info(), o, fit,
                             refined, search_scale, opt.pypesto_history);

  int failed = 0;
  for (const auto& r : o.starts) failed += r.status.failed();
  std::ostringstream report;
  std::ostream& std_cout = report;
  std_cout << s.model << ": " << o.starts.size() << " starts (" << failed << " failed) in "
           << format_number(std::round(seconds * 1000) / 1000) << " s on " << s.config.threads << " thread(s)\n";
  if (o.best_start >= 0) {
    std_cout << "  best cost " << format_number(o.best_cost);
    if (is_likelihood(s.config.problem.noise_kind()))
      std_cout << " (negative log-likelihood "
               << format_number(o.best_cost + IdentificationProblem(s.config.problem).cost_offset()) << ", "
               << (s.config.problem.noise_kind() == NoiseKind::kLaplace ? "Laplace" : "Gaussian") << " noise)";
    std_cout << ", reached by " << o.starts_at_best << " start(s); " << o.optima
             << " distinct optima\n  best estimate:";
    const auto& e = s.config.problem.estimated;
    for (std::size_t j = 0; j < e.size(); ++j)
      std_cout << ' ' << e[j].name << " = " << format_number(o.starts[o.best_start].alpha[j]);
    std_cout << '\n';
    std::vector<std::string> names;
    for (const auto& p : e) names.push_back(p.name);
    std_cout << "  " << refined_estimate_line(store::refined_attributes(refined), refined.alpha, names) << '\n';
    std::istringstream lines(o.identifiability.summary);
    std::string line;
    while (std::getline(lines, line)) std_cout << "  " << line << '\n';
    std::vector<store::IdentifyFile::ExperimentIdentifiability> experiments;
    for (std::size_t e = 0; e < o.experiment_identifiability.size(); ++e) {
      auto& x = experiments.emplace_back();
      x.name = s.config.problem.experiments[e].name;
      for (int c : o.experiment_columns[e]) x.parameter_names.push_back(names[c]);
      x.rank = o.experiment_identifiability[e].rank;
      x.summary = o.experiment_identifiability[e].summary;
    }
    std_cout << experiments_identifiability_report(experiments, o.design_rank);
  }
  {
    std::vector<std::string> names, formulas;
    if (s.config.problem.observation)
      for (const NamedQuantity& y : s.config.problem.observables()) {
        names.push_back(y.name);
        formulas.push_back(y.description);
      }
    std_cout << observables_line(names, formulas);
  }
  std_cout << "  data: " << s.data_source << "\n  results: " << opt.run.output << '\n';
  run.commit();
  run.print(report.str());
  // A file of failures is kept (it says why), but the run produced no estimate.
  if (failed == static_cast<int>(o.starts.size()))
    throw EveryTaskFailed("every start failed; the first: " + o.starts.front().status.text());
}

}  // namespace

void add_identify_command(CLI::App& app) {
  auto o = std::make_shared<IdentifyOptions>();
  auto* cmd =
      app.add_subcommand("identify",
                         "Estimate model parameters from observed trajectories from many starting points at once; "
                         "group the optima and report which parameters the data determine.");
  cmd->add_option("spec", o->spec,
                  "Identification spec (TOML), e.g. specs/identify_cylindrical_robot.toml, or a PEtab problem (YAML)")
      ->required();
  cmd->add_option("--starts", o->starts, "A PEtab problem's number of starts (default 100)");
  cmd->add_option("--seed", o->seed, "A PEtab problem's seed of the starts (default 1)");
  add_run_options(cmd, o->run, "Results file (HDF5)", "starts");
  cmd->add_option("--method", o->method, "Override [solver] method: lm (default), lbfgs or cg");
  add_allow_large_option(cmd, o->allow_large, "an identification");
  cmd->add_flag("--pypesto-history", o->pypesto_history,
                "Also write every start's trace as pyPESTO's /history, for pypesto.visualize.optimizer_history "
                "(about 1.7 kB per iteration)");
  cmd->footer("Example:\n  attain identify specs/identify_cylindrical_robot.toml -o robot_id.h5 --threads 2");
  cmd->callback([o] { run_identify(*o); });
}

}  // namespace attain::cli
