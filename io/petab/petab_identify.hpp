// A PEtab problem as attain's identification problem (engine/problems/
// identification_problem.hpp), for `attain identify problem.yaml`:
//   - an experiment per simulation condition, with the condition's parameters and
//     initial state;
//   - an observable per (observable, overrides, replicate): its formula with the row's
//     placeholders put in. Replicates (two rows at one time) go to copies of it, since
//     an experiment's data hold one value per observable and time;
//   - a noise level per observable: a number, a fixed parameter's value, or an estimated
//     parameter (the engine's estimated σ);
//   - the estimated parameters with every place each acts (EstimatedParameter::also):
//     the model's parameter, a condition's parameter or initial value, an initial
//     assignment that is the parameter itself, a formula's parameter, a noise level.
//     A log or log10 scale is searched as ln α (the same box; the results file gives
//     PEtab's scale beside it).
// Refused, naming the table, row and column: pre-equilibration, steady-state
// measurements, priors, a noise formula that is neither a number nor one parameter, an
// initial value that is another function of an estimated parameter, a mixture of normal
// and Laplace noise, and an estimated parameter that acts nowhere.
#pragma once

#include <string>
#include <vector>

#include "engine/problems/identification_problem.hpp"
#include "io/petab/petab_simulate.hpp"

namespace attain::petab {

struct PetabIdentification {
  IdentificationProblemData problem;
  std::vector<Scale> scales;  // PEtab's scale of each estimated parameter, in problem.estimated's order
  std::string words;          // the data in words, for the report
};

// InputError for what attain identify does not support, naming where the problem says it.
PetabIdentification petab_identification(const PetabProblem& problem, const PetabModel& compiled);

// Every file of the problem (YAML, tables, SBML), each after a line with its path: what a
// results file keeps as the problem's text, and what a resumed run or a profile compares.
std::string petab_text(const PetabProblem& problem);

}  // namespace attain::petab
