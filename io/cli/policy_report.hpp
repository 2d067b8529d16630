// A policy table in words and as JSON: what `attain sweep` prints after a
// parameter sweep and what `attain show` prints of its file.
#pragma once

#include <nlohmann/json.hpp>
#include <ostream>
#include <string>

#include "sweeps/parameter_sweep/policy_table.hpp"

namespace attain::cli {

// One line per grid point (at most max_rows, then a count of the rest), then where
// the switching structure changes.
void print_policy_table(std::ostream& os, const std::string& model, const PolicyTable& table, int max_rows);

nlohmann::ordered_json policy_table_json(const PolicyTable& table);

// "4.6 (F +- , T +-)"-style words for one grid point's structure: "F +-+, T +-".
std::string structure_words(const PolicyTable& table, const Policy& p);

}  // namespace attain::cli
