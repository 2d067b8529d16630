// `attain petab check` and `attain petab simulate`: a PEtab v1 problem (its YAML file,
// tables and SBML model) checked for what attain supports, and simulated at given
// parameters with PEtab's χ² and log-likelihood.
#include <nlohmann/json.hpp>

#include <cmath>
#include <iomanip>
#include <iostream>
#include <set>
#include <sstream>

#include "engine/errors.hpp"
#include "io/cli/commands.hpp"
#include "io/cli/model_libraries.hpp"
#include "io/petab/petab_simulate.hpp"
#include "io/store/output_file.hpp"
#include "models/inline/codegen.hpp"

namespace attain::cli {

namespace {

struct PetabOptions {
  std::string problem;
  std::string parameters = "nominal";
  std::string output;
  bool json = false;
  double rtol = 0.0, atol = 0.0;  // 0: petab_integrator()'s
};

std::string count(std::size_t n, const std::string& what) {
  return std::to_string(n) + " " + what + (n == 1 ? "" : "s");
}

void run_petab_check(const PetabOptions& o) {
  const petab::PetabProblem problem = petab::read_petab(o.problem);
  const petab::PetabCheck check = petab::check_petab(problem);
  std::size_t estimated = 0;
  for (const petab::PetabParameter& p : problem.parameters) estimated += p.estimate ? 1 : 0;
  std::set<std::string> distributions, transformations;
  bool preequilibration = false, steady_state = false;
  for (const petab::PetabObservable& observable : problem.observables) {
    distributions.insert(petab::to_string(observable.distribution));
    transformations.insert(petab::to_string(observable.transformation));
  }
  for (const petab::PetabMeasurement& m : problem.measurements) {
    preequilibration = preequilibration || !m.preequilibration.empty();
    steady_state = steady_state || std::isinf(m.time);
  }
  const auto join = [](const std::set<std::string>& words) {
    std::string text;
    for (const std::string& w : words) text += (text.empty() ? "" : ", ") + w;
    return text;
  };
  const inline_model::InlineModel& model = problem.sbml.model;
  if (o.json) {
    nlohmann::ordered_json j;
    j["problem"] = o.problem;
    j["supported"] = true;
    j["model"] = {
        {"file", problem.sbml_path}, {"states", model.states.size()}, {"parameters", model.parameters.size()}};
    j["parameters"] = problem.parameters.size();
    j["estimated"] = estimated;
    j["conditions"] = problem.conditions.size();
    j["observables"] = problem.observables.size();
    j["measurements"] = problem.measurements.size();
    j["preequilibration"] = preequilibration;
    j["steady_state_measurements"] = steady_state;
    j["noise_distributions"] = distributions;
    j["transformations"] = transformations;
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::cout << o.problem << ": supported\n"
            << "  model " << problem.sbml_path << ": " << count(model.states.size(), "state") << ", "
            << count(model.parameters.size(), "parameter") << " (C++ of " << check.source.size() << " bytes)\n"
            << "  " << count(problem.parameters.size(), "parameter") << " in the table, " << estimated << " estimated; "
            << count(problem.conditions.size(), "condition") << "; " << count(problem.observables.size(), "observable")
            << "; " << count(problem.measurements.size(), "measurement") << "\n"
            << "  noise: " << join(distributions) << "; transformations: " << join(transformations)
            << (preequilibration ? "; pre-equilibration" : "") << (steady_state ? "; steady-state measurements" : "")
            << "\n";
}

void run_petab_simulate(const PetabOptions& o) {
  const petab::PetabProblem problem = petab::read_petab(o.problem);
  const std::map<std::string, double> values =
      petab::parameter_values(problem, o.parameters == "nominal" ? std::string() : o.parameters);
  if (!o.output.empty()) {
    std::vector<std::string> inputs = problem.table_paths;
    inputs.push_back(problem.path);
    inputs.push_back(problem.sbml_path);
    if (o.parameters != "nominal") inputs.push_back(o.parameters);
    store::refuse_output_over_inputs(o.output, inputs);
  }
  const ModelRegistry registry = command_registry({});
  const petab::PetabModel compiled = petab::compile_petab_model(
      problem, [&](const std::string& source, const std::string& name) { return registry.build_inline(source, name); });
  CvodesOptions integrator = petab::petab_integrator();
  if (o.rtol > 0) integrator.rtol = o.rtol;
  if (o.atol > 0) integrator.atol = o.atol;
  const petab::PetabSimulation simulation = petab::simulate_petab(problem, compiled, values, integrator);
  const std::string table = petab::simulation_table(problem, simulation);
  if (!o.output.empty()) store::write_text_output(o.output, table, "--output");
  if (o.json) {
    nlohmann::ordered_json j;
    j["problem"] = o.problem;
    j["parameters"] = o.parameters;
    j["chi2"] = simulation.chi2;
    j["llh"] = simulation.llh;
    nlohmann::ordered_json rows = nlohmann::ordered_json::array();
    for (std::size_t r = 0; r < problem.measurements.size(); ++r) {
      const petab::PetabMeasurement& m = problem.measurements[r];
      rows.push_back({{"observableId", m.observable},
                      {"preequilibrationConditionId", m.preequilibration},
                      {"simulationConditionId", m.simulation},
                      {"time", std::isinf(m.time) ? nlohmann::ordered_json("inf") : nlohmann::ordered_json(m.time)},
                      {"measurement", m.measurement},
                      {"simulation", simulation.rows[r].simulation},
                      {"sigma", simulation.rows[r].sigma}});
    }
    j["simulations"] = rows;
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::ostringstream out;
  out << std::setprecision(12);
  out << o.problem << " at the " << (o.parameters == "nominal" ? "nominal parameters" : "parameters of " + o.parameters)
      << ": " << count(problem.measurements.size(), "measurement") << "\n"
      << "  chi2 = " << simulation.chi2 << "\n"
      << "  llh  = " << simulation.llh << "   (-ln L = " << -simulation.llh << ")\n";
  if (!o.output.empty())
    out << "  simulations: " << o.output << "\n";
  else
    out << "\n" << table;
  std::cout << out.str();
}

}  // namespace

void add_petab_command(CLI::App& app) {
  CLI::App* petab = app.add_subcommand("petab", "PEtab v1 problems (YAML, tables and an SBML model): check, simulate");
  petab->require_subcommand(1);
  auto options = std::make_shared<PetabOptions>();

  CLI::App* check = petab->add_subcommand("check",
                                          "Whether attain supports every feature of a PEtab problem, without "
                                          "compiling it; exit 2 naming the first it does not");
  check->add_option("problem", options->problem, "The PEtab problem's YAML file")->required();
  check->add_flag("--json", options->json, "Print the summary as JSON");
  check->callback([options] { run_petab_check(*options); });

  CLI::App* simulate = petab->add_subcommand(
      "simulate", "Simulate every measurement of a PEtab problem: PEtab's simulation table, chi2 and log-likelihood");
  simulate->add_option("problem", options->problem, "The PEtab problem's YAML file")->required();
  simulate
      ->add_option("--parameters", options->parameters,
                   "nominal (the parameter table's nominalValue), or a TSV file with the columns parameterId and "
                   "value (or nominalValue)")
      ->capture_default_str();
  simulate->add_option("--output,-o", options->output, "Write the simulation table (TSV) to this file");
  simulate->add_flag("--json", options->json, "Print chi2, llh and every simulation as JSON");
  const CvodesOptions defaults = petab::petab_integrator();
  simulate
      ->add_option("--rtol", options->rtol,
                   "CVODES BDF's relative tolerance (default " + std::to_string(defaults.rtol) + ")")
      ->check(CLI::PositiveNumber);
  simulate
      ->add_option("--atol", options->atol,
                   "CVODES BDF's absolute tolerance (default " + std::to_string(defaults.atol) + ")")
      ->check(CLI::PositiveNumber);
  simulate->callback([options] { run_petab_simulate(*options); });
}

}  // namespace attain::cli
