#include "io/store/enumerations.hpp"

#include "engine/integrators/cvodes_sensitivity.hpp"
#include "engine/optim/optimizer.hpp"
#include "io/store/h5.hpp"
#include "sweeps/identification/profile.hpp"
#include "sweeps/time_sweep/polish.hpp"

namespace attain::store {

std::vector<std::string> stop_reason_names() {
  std::vector<std::string> names;
  for (int code = 0; code <= static_cast<int>(StopReason::kNumericalFailure); ++code)
    names.emplace_back(to_string(static_cast<StopReason>(code)));
  return names;
}

std::vector<std::string> interval_end_names() {
  std::vector<std::string> names;
  for (IntervalEnd e : kIntervalEnds) names.emplace_back(to_string(e));
  return names;
}

std::vector<std::string> integrator_names() {
  std::vector<std::string> names;
  for (IntegratorMethod m : kIntegratorMethods) names.emplace_back(to_string(m));
  return names;
}

std::vector<std::string> polish_outcome_names() {
  std::vector<std::string> names;
  for (PolishOutcome o : kPolishOutcomes) names.emplace_back(to_string(o));
  return names;
}

void write_stop_reasons(H5::H5File& file) {
  write_enumeration(file, "stop_reason", stop_reason_names(),
                    "the optimiser's stop reasons, by code: the value of every stop_reason column");
}

void write_enumeration(H5::H5File& file, const std::string& name, const std::vector<std::string>& names,
                       const std::string& description) {
  H5::Group g = file.nameExists("/enumerations") ? file.openGroup("/enumerations") : file.createGroup("/enumerations");
  h5::write(g, name, names);
  H5::DataSet ds = g.openDataSet(name);
  h5::attribute(ds, "description", description);
}

std::vector<std::string> read_enumeration(const H5::H5File& file, const std::string& name) {
  if (!file.nameExists("/enumerations") || !file.openGroup("/enumerations").nameExists(name)) return {};
  return h5::read_strings(file.openGroup("/enumerations"), name);
}

}  // namespace attain::store
