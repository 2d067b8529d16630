#include "io/spec/sweep_spec.hpp"

#include "engine/errors.hpp"
#include "engine/validate.hpp"
#include "io/spec/spec_common.hpp"
#include "io/spec/toml_reader.hpp"
#include "sweeps/starting_controls.hpp"

namespace attain::spec {

SweepSpec read_sweep_spec(const std::string& path, const ModelRegistry& registry) {
  SpecFile file(path);
  TableReader root = file.root();
  SweepSpec s;
  s.path = path;
  s.text = file.text();
  const ModelPtr model = read_model(root, registry);
  s.model = model->name();
  (void)root.string_or("description", "");
  const ModelInfo& info = model->info();
  const int n = info.num_states(), m = info.num_controls();
  const std::string of_model = "model '" + info.name + "'";

  TimeSweepConfig& c = s.config;
  TerminalProblemData& d = c.problem;
  d.model = model;
  d.parameters = info.default_parameters();
  if (auto params = root.table("parameters")) read_parameter_overrides(*params, info, d.parameters);

  auto problem = root.table("problem");
  if (!problem) throw InputError(path + ": the spec has no [problem] table (x0, target)");
  d.x0 = problem->numbers("x0");
  require_length(*problem, "x0", d.x0, n, of_model + " states");
  d.target = problem->numbers("target");
  require_length(*problem, "target", d.target, n, of_model + " states");
  d.weights = problem->numbers_or("weights", std::vector<double>(n, 1.0));
  require_length(*problem, "weights", d.weights, n, of_model + " states");
  for (double w : d.weights)
    if (w < 0.0) throw InputError(problem->where("weights") + ": weights must not be negative");
  problem->reject_unknown_keys({"x0", "target", "weights"});

  d.lower = info.default_lower();
  d.upper = info.default_upper();
  d.grid.intervals = 1000;
  d.grid.steps_per_interval = 1;
  if (auto controls = root.table("controls")) {
    d.lower = controls->numbers_or("lower", d.lower);
    require_length(*controls, "lower", d.lower, m, of_model + " controls");
    d.upper = controls->numbers_or("upper", d.upper);
    require_length(*controls, "upper", d.upper, m, of_model + " controls");
    for (int k = 0; k < m; ++k)
      if (d.lower[k] > d.upper[k])
        throw InputError(controls->where(controls->has("lower") ? "lower" : "upper") + ": control '" +
                         info.controls[k].name + "' has lower bound " + format_number(d.lower[k]) +
                         " above its upper bound " + format_number(d.upper[k]));
    d.grid.intervals = controls->integer_or("intervals", d.grid.intervals);
    if (d.grid.intervals < 1)
      throw InputError(controls->where("intervals") + ": must be at least 1");
    d.grid.steps_per_interval = controls->integer_or("steps_per_interval", 1);
    if (d.grid.steps_per_interval < 1)
      throw InputError(controls->where("steps_per_interval") + ": must be at least 1");
    controls->reject_unknown_keys({"lower", "upper", "intervals", "steps_per_interval"});
  }

  if (auto solver = root.table("solver")) {
    try {
      c.solve.method = parse_optimizer_method(solver->string_or("method", "lm"));
    } catch (const InputError& e) {
      throw InputError(solver->where("method") + ": " + e.what());
    }
    OptimizerOptions& o = c.solve.optimizer;
    o.max_iterations = solver->integer_or("max_iterations", o.max_iterations);
    o.max_evaluations = solver->integer_or("max_evaluations", o.max_evaluations);
    o.cost_change_tolerance = solver->number_or("cost_change_tolerance", o.cost_change_tolerance);
    o.projected_gradient_tolerance =
        solver->number_or("projected_gradient_tolerance", o.projected_gradient_tolerance);
    o.cost_floor = solver->number_or("cost_floor", o.cost_floor);
    o.lbfgs_memory = solver->integer_or("lbfgs_memory", o.lbfgs_memory);
    if (o.max_iterations < 1) throw InputError(solver->where("max_iterations") + ": must be at least 1");
    if (o.max_evaluations < 1) throw InputError(solver->where("max_evaluations") + ": must be at least 1");
    if (o.lbfgs_memory < 1) throw InputError(solver->where("lbfgs_memory") + ": must be at least 1");
    if (o.cost_change_tolerance < 0 || o.projected_gradient_tolerance < 0 || o.cost_floor < 0)
      throw InputError(path + ": [solver] tolerances must not be negative");
    c.grid_starts = solver->strings_or("starts", c.grid_starts);
    validate_start_kinds(c.grid_starts, solver->where("starts"));
    c.refine_starts = solver->strings_or("refine_starts", c.refine_starts);
    validate_start_kinds(c.refine_starts, solver->where("refine_starts"));
    solver->reject_unknown_keys({"method", "max_iterations", "max_evaluations", "cost_change_tolerance",
                                 "projected_gradient_tolerance", "cost_floor", "lbfgs_memory", "starts",
                                 "refine_starts"});
  }

  auto sweep = root.table("sweep");
  if (!sweep) throw InputError(path + ": the spec has no [sweep] table (tau_min, tau_max, ...)");
  c.tau_min = sweep->number("tau_min");
  c.tau_max = sweep->number("tau_max");
  if (c.tau_min <= 0.0) throw InputError(sweep->where("tau_min") + ": must be positive");
  if (c.tau_min >= c.tau_max)
    throw InputError(sweep->where("tau_min") + " = " + format_number(c.tau_min) +
                     " must be below tau_max = " + format_number(c.tau_max));
  c.points = sweep->integer_or("points", 64);
  if (c.points < 2) throw InputError(sweep->where("points") + ": must be at least 2");
  c.phi_tolerance = sweep->number_or("phi_tolerance", 1e-4);
  if (c.phi_tolerance <= 0.0) throw InputError(sweep->where("phi_tolerance") + ": must be positive");
  c.refine_to = sweep->number_or("refine_to", 1e-4);
  if (c.refine_to <= 0.0) throw InputError(sweep->where("refine_to") + ": must be positive");
  c.refine_points = sweep->integer_or("refine_points", c.refine_points);
  if (c.refine_points < 1) throw InputError(sweep->where("refine_points") + ": must be at least 1");
  // The grid round at a tenth of the resolution (the final bracket is solved at full N).
  c.coarse_intervals = sweep->integer_or("coarse_intervals", default_coarse_intervals(d.grid.intervals));
  if (c.coarse_intervals < 0 || c.coarse_intervals > d.grid.intervals)
    throw InputError(sweep->where("coarse_intervals") + ": must be between 0 (off) and [controls] intervals");
  if (c.coarse_intervals > 0 && d.grid.intervals % c.coarse_intervals != 0)
    throw InputError(sweep->where("coarse_intervals") + ": must divide [controls] intervals = " +
                     std::to_string(d.grid.intervals));
  try {
    c.strategy = parse_sweep_strategy(sweep->string_or("strategy", "grid"));
  } catch (const InputError& e) {
    throw InputError(sweep->where("strategy") + ": " + e.what());
  }
  sweep->reject_unknown_keys({"tau_min", "tau_max", "points", "phi_tolerance", "refine_to",
                              "refine_points", "coarse_intervals", "strategy"});

  root.reject_unknown_keys({"model", "description", "parameters", "problem", "controls", "solver", "sweep"});
  d.grid.tau = c.tau_max;
  c.validate();                     // a last net: every field, named
  (void)TerminalProblem(c.problem);  // and the problem itself
  return s;
}

}  // namespace attain::spec
