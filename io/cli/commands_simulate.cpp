// `attain simulate`: one forward RK4 integration of a model under a given control.
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include "engine/errors.hpp"
#include "engine/integrators/rk4.hpp"
#include "engine/validate.hpp"
#include "io/cli/commands.hpp"
#include "io/cli/memory_guard.hpp"
#include "io/cli/model_libraries.hpp"
#include "io/store/output_file.hpp"
#include "io/cli/parse_util.hpp"
#include "models/registry.hpp"

namespace attain::cli {

namespace {

struct SimulateOptions {
  std::string model;
  std::optional<double> tau;  // unset: the model's example
  int intervals = 1000;
  int steps_per_interval = 1;
  std::vector<double> x0;
  std::vector<double> control;
  std::string controls_file;
  std::vector<std::string> params;
  std::string output = "-";
  std::vector<std::string> models;  // libraries to load
  bool allow_large = false;
};

void run_simulate(const SimulateOptions& o) {
  if (o.output != "-") {
    std::vector<std::string> inputs = command_model_libraries(o.models);
    inputs.push_back(o.controls_file);
    store::refuse_output_over_inputs(o.output, inputs);
  }
  const ModelPtr model = command_registry(o.models).create(o.model);
  const ModelInfo& info = model->info();
  const int n = info.num_states();
  const int m = info.num_controls();

  const TimeGrid grid{o.tau.value_or(info.example.tau), o.intervals, o.steps_per_interval};
  if (grid.intervals < 1) throw InputError("--intervals", std::to_string(grid.intervals) + " must be at least 1");
  if (grid.steps_per_interval < 1)
    throw InputError("--steps-per-interval", std::to_string(grid.steps_per_interval) + " must be at least 1");
  validate_grid(grid);
  {
    // The trajectory at every RK4 step (states and the four stages' slopes) and its
    // text, before anything is allocated.
    const double steps = static_cast<double>(grid.intervals) * grid.steps_per_interval + 1.0;
    MemoryEstimate e;
    e.bytes = steps * (n * 5.0 + m) * 8.0 + steps * (n + 1.0) * 25.0;
    e.made_of = format_number(steps) + " RK4 steps × " + std::to_string(n) + " states (with their stages and text)";
    e.lower = "--intervals or --steps-per-interval";
    check_memory(e, o.allow_large);
  }

  std::vector<double> x0 = o.x0.empty() ? info.example.x0 : o.x0;
  require_size("--x0", x0, n, "model '" + info.name + "' states");
  require_finite("--x0", x0);
  const std::vector<double> p = parameters_with_overrides(info, o.params);

  std::vector<double> u;
  if (!o.controls_file.empty()) {
    if (!o.control.empty()) throw InputError("give either --control or --controls, not both");
    u = read_controls_csv(o.controls_file, grid.intervals, m);
  } else {
    std::vector<double> c = o.control.empty() ? std::vector<double>(m, 0.0) : o.control;
    require_size("--control", c, m, "model '" + info.name + "' controls");
    require_finite("--control", c);
    for (int j = 0; j < grid.intervals; ++j) u.insert(u.end(), c.begin(), c.end());
  }
  for (int c = 0; c < m; ++c) {
    int outside = 0, first = -1;
    for (int j = 0; j < grid.intervals; ++j) {
      const double v = u[static_cast<std::size_t>(j) * m + c];
      if (v < info.controls[c].lower || v > info.controls[c].upper) {
        if (outside++ == 0) first = j;
      }
    }
    if (outside > 0)
      std::cerr << "attain: warning: control '" << info.controls[c].name << "' is outside the model's bounds ["
                << format_number(info.controls[c].lower) << ", " << format_number(info.controls[c].upper) << "] on "
                << outside << " interval(s), the first being interval " << first << "\n";
  }
  Rk4Workspace ws;
  const Rk4Result r = model.rk4().simulate(p.data(), x0.data(), grid, u.data(), ws, false);

  std::ostringstream file;
  std::ostream* os = o.output != "-" ? static_cast<std::ostream*>(&file) : &std::cout;
  *os << "t";
  for (const auto& s : info.states) *os << ',' << s.name;
  for (const auto& c : info.controls) *os << ',' << c.name;
  *os << '\n';
  const int steps = grid.steps();
  for (int k = 0; k <= steps; ++k) {
    *os << format_number(k * grid.step());
    for (int i = 0; i < n; ++i) *os << ',' << format_number(ws.nodes[static_cast<std::size_t>(k) * n + i]);
    const int j = std::min(k / grid.steps_per_interval, grid.intervals - 1);
    for (int c = 0; c < m; ++c) *os << ',' << format_number(u[static_cast<std::size_t>(j) * m + c]);
    *os << '\n';
  }
  if (o.output != "-") store::write_text_output(o.output, file.str(), "-o");
  std::cerr << "simulated " << info.name << " over [0, " << format_number(grid.tau) << "] with " << grid.intervals
            << " control intervals × " << grid.steps_per_interval << " RK4 steps";
  if (!r.finite) {
    std::cerr << ": the state became non-finite at step " << r.failed_step
              << " (t = " << format_number(r.failed_step * grid.step()) << ")\n";
    throw NumericalError("integration blew up");
  }
  std::cerr << "; x(tau) = [";
  for (int i = 0; i < n; ++i)
    std::cerr << (i ? ", " : "") << format_number(ws.nodes[static_cast<std::size_t>(steps) * n + i]);
  std::cerr << "]\n";
}

}  // namespace

void add_simulate_command(CLI::App& app) {
  auto o = std::make_shared<SimulateOptions>();
  auto* cmd = app.add_subcommand("simulate",
                                 "Integrate one model with RK4 under a piecewise-constant control and write "
                                 "the trajectory as CSV (t, states, controls).");
  cmd->add_option("model", o->model, "Model name (see 'attain models')")->required();
  cmd->add_option("--tau", o->tau, "Final time (default: the model's example)");
  cmd->add_option("--intervals,-N", o->intervals, "Number of control intervals")->capture_default_str();
  cmd->add_option("--steps-per-interval", o->steps_per_interval, "RK4 steps per control interval")
      ->capture_default_str();
  cmd->add_option("--x0", o->x0, "Initial state, comma-separated (default: the model's example)")->delimiter(',');
  cmd->add_option("--control", o->control, "Constant control, comma-separated (default: zeros)")->delimiter(',');
  cmd->add_option("--controls", o->controls_file,
                  "CSV file with one row of m control values per interval (a header row is allowed)");
  cmd->add_option("--param", o->params, "Parameter override NAME=VALUE (repeatable)");
  cmd->add_option("-o,--output", o->output, "Output CSV file ('-' for standard output)")->capture_default_str();
  cmd->add_flag("--allow-large", o->allow_large,
                "Run even when the trajectory needs more than half this machine's memory");
  cmd->footer("Example:\n  attain simulate cylindrical_robot --tau 1.16 --control 15,5 --param m_l=2.0 -o robot.csv");
  add_models_option(cmd, o->models);
  cmd->callback([o] { run_simulate(*o); });
}

}  // namespace attain::cli
