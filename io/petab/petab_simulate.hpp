// A PEtab problem's model compiled (the SBML model's inline model, and its formulas as
// evaluated observation functions), and its simulation at given parameters: each
// measurement's simulated value and σ, χ² and the log-likelihood as PEtab defines them.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "engine/integrators/cvodes_sensitivity.hpp"
#include "engine/integrators/input_signal.hpp"
#include "engine/compiled_model.hpp"
#include "engine/problems/observation.hpp"
#include "io/petab/petab_problem.hpp"

namespace attain::petab {

struct PetabModel {
  ModelPtr model;
  // Each state's initial value as a function of the parameters (its x is not read).
  ObservationPtr initial_values;
  // Two outputs per observable, in the observable table's order: its formula, then its
  // noise formula (σ, or the Laplace scale b).
  ObservationPtr formulas;
  // The PEtab ids of the formulas' own parameters q, in q's order: the placeholders
  // (observableParameterN_obs, noiseParameterN_obs) and the parameter table's ids that
  // are not the model's.
  std::vector<std::string> formula_parameter_ids;
};

// What `attain petab check` finds without compiling: the model's generated C++ (every
// equation parsed and bounded) and the formulas translated against its names (`translated`
// without its model). InputError naming the table, row and column of a formula that does
// not parse or names an unknown id, or the SBML model's element.
struct PetabCheck {
  std::string source;
  PetabModel translated;
};
PetabCheck check_petab(const PetabProblem& problem);

// The check's, with the model compiled from its source by `build` (the CLI's: the registry's
// build_inline, through the inline models' cache). Bad input compiles nothing.
using ModelBuild = std::function<ModelPtr(const std::string& source, const std::string& model_name)>;
PetabModel compile_petab_model(const PetabProblem& problem, const ModelBuild& build);

struct MeasurementSimulation {
  double simulation = 0.0;  // the observable's value (untransformed)
  double sigma = 0.0;       // the noise formula's
  double residual = 0.0;    // (T(simulation) − T(measurement)) / σ
};

struct PetabSimulation {
  std::vector<MeasurementSimulation> rows;  // one per measurement, in the table's order
  double chi2 = 0.0;
  double llh = 0.0;  // ln L
};

// Where the model's right-hand side jumps in time under parameters p: the thresholds X
// of its conditions lt/le/gt/ge(t, X) (or X against t), X an expression of the parameters
// alone, that are positive. An input with these breakpoints (no controls) makes CVODES
// stop and restart there instead of stepping across the jump (a dose at t = X).
std::vector<double> switch_times(const SbmlModel& sbml, const std::vector<double>& p);
// The same as an InputSignal of no controls.
InputSignal switch_input(const SbmlModel& sbml, const std::vector<double>& p);

// The integrator PEtab simulations use: CVODES BDF with Newton iterations, tight.
CvodesOptions petab_integrator();

// Simulates every (pre-equilibration, simulation) condition pair of the measurements.
// NumericalError when an integration fails or no steady state is reached, naming the
// condition; InputError for a parameter left without a value.
PetabSimulation simulate_petab(const PetabProblem& problem, const PetabModel& compiled,
                               const std::map<std::string, double>& values,
                               const CvodesOptions& options = petab_integrator());

// The simulation table (PEtab's measurement table with the column `simulation` in place
// of `measurement`), as TSV text.
std::string simulation_table(const PetabProblem& problem, const PetabSimulation& simulation);

}  // namespace attain::petab
