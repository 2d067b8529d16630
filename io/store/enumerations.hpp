// Enumerations in a results file: a column or attribute holds the integer code, and
// the file's /enumerations/<name> dataset the names by code (index = code), so that
// a reader, in any language, takes the words from the file rather than from a copy
// of attain's list.
#pragma once

#include <H5Cpp.h>

#include <string>
#include <vector>

namespace attain::store {

// The names of the optimiser's stop reasons (the `stop_reason` column), by code.
std::vector<std::string> stop_reason_names();
// The names of the polish's outcomes (/sweep/polished's attribute `outcome`).
std::vector<std::string> polish_outcome_names();
// The names of the identification's integrators (/identify's attribute `integrator_code`).
std::vector<std::string> integrator_names();
// The names of a profile interval's ends (the `lower_end_code`, `upper_end_code` columns).
std::vector<std::string> interval_end_names();

// /enumerations/stop_reason: what every file with a stop_reason column carries.
void write_stop_reasons(H5::H5File& file);
// /enumerations/<name>: names[code]; the group is made when it is not there yet.
void write_enumeration(H5::H5File& file, const std::string& name, const std::vector<std::string>& names,
                       const std::string& description);
// The names of /enumerations/<name>, or empty (a file from before the tables).
std::vector<std::string> read_enumeration(const H5::H5File& file, const std::string& name);

}  // namespace attain::store
