// Profile likelihoods in files: the journal's rows (one per profile point), and
// the results file — attain's /profile, and pyPESTO's /profiling beside the
// identification's /problem and /optimization (docs/results.md).
#pragma once

#include <string>

#include "io/store/journal.hpp"
#include "io/store/row_schema.hpp"
#include "io/store/kinds/sweep.hpp"
#include "sweeps/identification/profile.hpp"

namespace attain::store {

Schema<ProfilePoint> profile_point_schema(int num_parameters);

using ProfileJournal = Journal<ProfilePoint>;

// settings: what a resume must repeat (the identification file's best estimate,
// the level, step, max_steps and the parameters profiled).
JournalHeader profile_journal_header(const std::string& spec_text, const std::string& model,
                                     std::vector<std::pair<std::string, std::string>> settings, int num_parameters);
ProfileJournal::Contents read_profile_journal(const std::string& path);

// identification_file: the file profiled, whose /problem and /optimization are
// copied so that pyPESTO reads the profiles with their problem.
void write_profile_file(const std::string& path, const std::string& identification_file, const SpecCopy& spec,
                        const RunInfo& run, const ProfileConfig& config, const ProfileOutcome& outcome);

// /profile's attributes.
struct ProfileAttributes {
  std::vector<std::string> parameter_names, parameter_scales;
  std::vector<double> theta_hat;
  double best_cost = 0, cost_offset = 0, level = 0;
  std::string trace;
  double chi2 = 0, threshold = 0;
  std::string noise_model, threshold_meaning;
  double step = 0;
  int max_steps = 0, rounds = 0;
  std::vector<std::string> combination_names;
};
const AttributeSchema<ProfileAttributes>& profile_attributes_schema();

// A profile's results file, read back (attain show): its attributes and intervals.
struct ProfileFile {
  Provenance provenance;
  ProfileAttributes profile;
  std::vector<std::string> interval_names, lower_end, upper_end;
  std::vector<double> lower, upper, hessian_lower, hessian_upper;
};
// The file's kind must be "profile" (InputError otherwise); f is open.
ProfileFile read_profile_file(const H5::H5File& f);
ProfileFile read_profile_file(const std::string& path, bool ignore_checksum = false);

}  // namespace attain::store
