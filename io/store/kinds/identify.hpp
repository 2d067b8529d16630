// The HDF5 layout of a multi-start identification (docs/results.md).
#pragma once

#include <H5Cpp.h>

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "sweeps/identification/multistart.hpp"
#include "sweeps/identification/refined_estimate.hpp"
#include "io/store/kinds/sweep.hpp"

namespace attain::store {

// A start's exitflag in pyPESTO's layout, in the convention of pyPESTO's default
// optimiser (scipy's L-BFGS-B status): 0 converged, 1 an iteration or evaluation
// limit, 2 stopped otherwise (a line search that found no lower J), −1 failed (as
// pyPESTO marks a start whose objective raised). The stop reason itself is in
// the message and in /identify/stop_reason.
int pypesto_exitflag(const TaskStatus& status);

// Writes what was computed, nothing more: the starts, the optima and the
// identifiability in the outcome, the fitted trajectory, and the starts on the
// search scale for pyPESTO's layout.
// pypesto_history: also every start's trace as pyPESTO's /history (large: a group per iterate).
// data_source: where the data came from, in words (a file, or synthesised).
void write_identify_file(const std::string& path, const MultiStartConfig& config, const SpecCopy& spec,
                         const std::string& data_source, const RunInfo& run, const MultiStartOutcome& outcome,
                         const IdentificationFit& fit, const RefinedEstimate& refined,
                         const SearchScaleView& search_scale, bool pypesto_history = false);

// /identify's attributes: the parameters, the outcome in brief, the settings that a
// profile of the file repeats, and the noise model.
struct IdentifyAttributes {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  std::vector<std::string> parameter_names, parameter_scales;
  std::vector<double> lower, upper;
  double best_cost = kNaN;
  int best_start = -1, starts_at_best = 0, optima = 0, rank = 0;
  std::string summary, method;
  // Its name: from the code through the file's /enumerations/integrator, or the word
  // (files before the code); "" in a file from before either was recorded.
  std::string integrator;
  int integrator_code = -1;
  double integrator_rtol = kNaN, integrator_atol = kNaN;
  std::string trace, sampler;
  std::uint64_t seed = 0;
  std::string data_source, noise_model, objective;
  std::vector<double> noise_sigma;  // Gaussian noise only
  double cost_offset = 0.0;
};
const AttributeSchema<IdentifyAttributes>& identify_attributes_schema();

// /identify/refined: the best estimate re-solved at a tight integrator tolerance
// (sweeps/identification/refined_estimate.hpp), as the file keeps it.
struct RefinedAttributes {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  int solved = 0;
  std::string status;  // the solve's status, or why it was not solved
  double rtol = kNaN, atol = kNaN, cost = kNaN, cost_before = kNaN, largest_relative_change = kNaN;
  int iterations = 0;
};
const AttributeSchema<RefinedAttributes>& refined_attributes_schema();
RefinedAttributes refined_attributes(const RefinedEstimate& refined);

// An identification's results file, read back (attain show, attain profile).
struct IdentifyFile {
  Provenance provenance;
  IdentifyAttributes identify;
  std::vector<StartResult> starts;
  std::vector<double> singular_values;
  // The data as the run used them, per experiment (one, named "", in a one-experiment
  // file; none in older files).
  struct ExperimentData {
    std::string name;
    std::vector<double> t, y;
  };
  std::vector<ExperimentData> data;
  // The data's columns with [observables] (y = h(t, x, p, q)) and their formulas; empty:
  // the states.
  std::vector<std::string> observables, formulas;
  // A study's experiments alone (none in a one-experiment file): /identify/experiments/<name>/identifiability.
  struct ExperimentIdentifiability {
    std::string name;
    std::vector<std::string> parameter_names;
    int rank = 0;
    std::string summary;
  };
  std::vector<ExperimentIdentifiability> experiments;
  int design_rank = -1;      // the study's rank over the unknowns that act through x (-1: one experiment)
  bool has_refined = false;  // older files have no /identify/refined
  RefinedAttributes refined;
  std::vector<double> refined_estimates;  // empty when it was not solved
};
// The file's kind must be "identify" (InputError otherwise); f is open.
IdentifyFile read_identify_file(const H5::H5File& f);
IdentifyFile read_identify_file(const std::string& path, bool ignore_checksum = false);

}  // namespace attain::store
