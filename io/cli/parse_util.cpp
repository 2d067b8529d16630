#include "io/cli/parse_util.hpp"

#include <omp.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "engine/errors.hpp"

namespace attain::cli {

int resolve_threads(int requested) {
  if (requested == kEveryCore) return omp_get_num_procs();
  if (requested < 1 || requested > 4096)
    throw InputError("--threads",
                     std::to_string(requested) + " is not a thread count (1 to 4096; leave it out for every core)");
  return requested;
}

std::vector<double> parameters_with_overrides(const ModelInfo& info, const std::vector<std::string>& overrides) {
  std::vector<double> p = info.default_parameters();
  for (const auto& o : overrides) {
    const auto eq = o.find('=');
    if (eq == std::string::npos) throw InputError("--param '" + o + "' is not NAME=VALUE");
    const std::string name = o.substr(0, eq);
    const int idx = info.parameter_index(name);
    if (idx < 0) {
      std::string known;
      for (const auto& q : info.parameters) known += (known.empty() ? "" : ", ") + q.name;
      throw InputError("model '" + info.name + "' has no parameter '" + name +
                       "' (its parameters: " + (known.empty() ? "none" : known) + ")");
    }
    p[idx] = parse_number(o.substr(eq + 1), "--param " + name);
  }
  return p;
}

std::vector<double> read_controls_csv(const std::string& path, int intervals, int m) {
  std::ifstream in(path);
  if (!in) throw InputError("cannot read controls file '" + path + "'");
  std::vector<double> u;
  std::string line;
  int row = 0;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line == "\r") continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    if (row == 0 && line_no == 1 && !cells.empty()) {
      double dummy = 0;
      const auto r = std::from_chars(cells[0].data(), cells[0].data() + cells[0].size(), dummy);
      if (r.ec != std::errc()) continue;  // header row
    }
    const std::string where = path + ":" + std::to_string(line_no);
    if (static_cast<int>(cells.size()) != m)
      throw InputError(where + ": expected " + std::to_string(m) + " control values, found " +
                       std::to_string(cells.size()));
    for (const auto& c : cells) u.push_back(parse_number(c, where));
    ++row;
  }
  if (row != intervals)
    throw InputError("controls file '" + path + "' has " + std::to_string(row) + " rows, but there are " +
                     std::to_string(intervals) + " control intervals");
  return u;
}

std::string first_difference(const std::string& now, const std::string& stored) {
  std::istringstream a(now), b(stored);
  std::string la, lb;
  for (int line = 1;; ++line) {
    const bool ha = static_cast<bool>(std::getline(a, la));
    const bool hb = static_cast<bool>(std::getline(b, lb));
    if (!ha && !hb) return "";
    if (!ha || !hb || la != lb)
      return "line " + std::to_string(line) + ": '" + (ha ? la : std::string("<end of file>")) +
             "' in the spec given now, '" + (hb ? lb : std::string("<end of file>")) +
             "' in the spec of the interrupted run";
  }
}

}  // namespace attain::cli
