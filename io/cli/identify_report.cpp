#include "io/cli/identify_report.hpp"

#include <algorithm>
#include <sstream>

#include "engine/validate.hpp"

namespace attain::cli {

std::string refined_estimate_line(const store::RefinedAttributes& r, const std::vector<double>& estimates,
                                  const std::vector<std::string>& names) {
  if (r.solved == 0 || estimates.size() != names.size()) return "not refined (" + r.status + ")";
  std::string line = "refined at rtol " + format_number(r.rtol) + ": J " + format_number(r.cost) + " (" +
                     format_number(r.cost_before) + " before); the estimates moved by " +
                     format_number(r.largest_relative_change) + " relative at most:";
  for (std::size_t j = 0; j < names.size(); ++j)
    line += (j ? ", " : " ") + names[j] + " = " + format_number(estimates[j]);
  return line;
}

std::string experiments_identifiability_report(
    const std::vector<store::IdentifyFile::ExperimentIdentifiability>& experiments, int design_rank) {
  if (experiments.empty()) return "";
  std::string out;
  int best = 0, total = 0;
  for (const auto& x : experiments) {
    const auto parameters = x.parameter_names.size();
    out += "  experiment '" + x.name + "' alone: rank " + std::to_string(x.rank) + " of its " +
           std::to_string(parameters) + " parameter" + (parameters == 1 ? "" : "s") + "\n";
    std::istringstream lines(x.summary);
    std::string line;
    // Its first line repeats the rank; the rest say what it determines.
    for (bool first = true; std::getline(lines, line); first = false)
      if (!first) out += "    " + line + "\n";
    best = std::max(best, x.rank);
    total += x.rank;
  }
  out += "  the design determines " + std::to_string(design_rank) + " combination" + (design_rank == 1 ? "" : "s") +
         "; its best experiment alone " + std::to_string(best);
  if (design_rank > best) out += ": " + std::to_string(design_rank - best) + " only the experiments together determine";
  if (design_rank < total) out += " (the experiments' " + std::to_string(total) + " overlap)";
  return out + "\n";
}

std::string observables_line(const std::vector<std::string>& names, const std::vector<std::string>& formulas) {
  if (names.empty()) return "";
  std::string line = "  observables:";
  for (std::size_t i = 0; i < names.size(); ++i)
    line += (i ? "; " : " ") + names[i] + " = " + (i < formulas.size() ? formulas[i] : std::string("?"));
  return line + "\n";
}

}  // namespace attain::cli
