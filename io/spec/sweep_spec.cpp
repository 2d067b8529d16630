#include "io/spec/sweep_spec.hpp"

#include "engine/errors.hpp"
#include "engine/validate.hpp"
#include "io/spec/spec_common.hpp"
#include "io/spec/toml_reader.hpp"
#include "sweeps/time_sweep/starting_controls.hpp"

namespace attain::spec {

ParameterSweepConfig parameter_sweep_config(const SweepSpec& s, bool allow_large_grid) {
  ATTAIN_ASSERT(s.parameter_sweep.has_value(), "a spec with [parameter_sweep]");
  ParameterSweepConfig c;
  c.base = s.config;
  c.grid = s.parameter_sweep->grid;
  c.concurrent_points = s.parameter_sweep->concurrent_points;
  c.allow_large_grid = allow_large_grid;
  return c;
}

namespace {

SweepSpec read(SpecFile& file, const ModelRegistry& registry);

}  // namespace

SweepSpec read_sweep_spec(const std::string& path, const ModelRegistry& registry) {
  SpecFile file(path);
  return read(file, registry);
}

SweepSpec read_sweep_spec_text(const std::string& path, std::string text, const ModelRegistry& registry) {
  SpecFile file(path, std::move(text));
  return read(file, registry);
}

namespace {

SweepSpec read(SpecFile& file, const ModelRegistry& registry) {
  const std::string& path = file.path();
  TableReader root = file.root();
  SweepSpec s;
  s.path = path;
  s.text = file.text();
  const SpecHeader header = read_spec_header(root, registry);
  const ModelPtr& model = header.model;
  s.model = model->name();
  s.model_library = header.model_library;
  const ModelInfo& info = model->info();
  const int n = info.num_states();

  TimeSweepConfig& c = s.config;
  TerminalProblemData& d = c.problem;
  d.model = model;
  d.parameters = header.parameters;

  auto problem = root.table("problem");
  if (!problem) throw InputError(path + ": the spec has no [problem] table (x0, target)");
  // Lengths, signs and bounds are the problem's to check (TerminalProblem, below).
  d.x0 = problem->numbers("x0");
  d.target = problem->numbers("target");
  d.weights = problem->numbers_or("weights", std::vector<double>(n, 1.0));
  problem->reject_unknown_keys({"x0", "target", "weights"});

  d.lower = info.default_lower();
  d.upper = info.default_upper();
  d.grid.intervals = 1000;
  d.grid.steps_per_interval = 1;
  if (auto controls = root.table("controls")) {
    d.lower = controls->numbers_or("lower", d.lower);
    d.upper = controls->numbers_or("upper", d.upper);
    d.grid.intervals = controls->integer_or("intervals", d.grid.intervals);
    d.grid.steps_per_interval = controls->integer_or("steps_per_interval", 1);
    controls->reject_unknown_keys({"lower", "upper", "intervals", "steps_per_interval"});
  }

  if (auto solver = root.table("solver")) {
    std::vector<std::string> keys = read_solver_table(*solver, c.solve.method, c.solve.optimizer);
    c.grid_starts = solver->choices("starts", known_start_kinds(), c.grid_starts);
    c.refine_starts = solver->choices("refine_starts", known_start_kinds(), c.refine_starts);
    keys.insert(keys.end(), {"starts", "refine_starts"});
    solver->reject_unknown_keys(keys);
  }

  auto sweep = root.table("sweep");
  if (!sweep) throw InputError(path + ": the spec has no [sweep] table (tau_min, tau_max, ...)");
  c.tau_min = sweep->number("tau_min");
  c.tau_max = sweep->number("tau_max");
  c.points = sweep->integer_or("points", c.points);
  c.phi_tolerance = sweep->number_or("phi_tolerance", c.phi_tolerance);
  c.refine_to = sweep->number_or("refine_to", c.refine_to);
  c.refine_points = sweep->integer_or("refine_points", c.refine_points);
  // The grid round at a tenth of the resolution (the final bracket is solved at full N).
  c.coarse_intervals = sweep->integer_or("coarse_intervals", default_coarse_intervals(d.grid.intervals));
  c.strategy = parse_sweep_strategy(sweep->choice("strategy", {"grid", "thesis"}, "grid"));
  sweep->reject_unknown_keys(
      {"tau_min", "tau_max", "points", "phi_tolerance", "refine_to", "refine_points", "coarse_intervals", "strategy"});

  s.parameter_sweep = read_parameter_sweep(root, info);
  root.reject_unknown_keys(
      {"model", "description", "parameters", "problem", "controls", "solver", "sweep", "parameter_sweep"});
  d.grid.tau = c.tau_max;
  // Every range in one place: the options' own validate(), located in the file here.
  file.validate([&] {
    c.validate();
    (void)TerminalProblem::validated(c.problem);
    // The grid's size is checked by the command, which knows --allow-large-grid.
    if (s.parameter_sweep) parameter_sweep_config(s, true).validate();
  });
  return s;
}

}  // namespace

}  // namespace attain::spec
