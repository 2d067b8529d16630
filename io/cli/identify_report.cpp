#include "io/cli/identify_report.hpp"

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

}  // namespace attain::cli
