// How often the profile-likelihood intervals hold the truth: a spec of synthetic Gaussian
// data (default the budworm's case B of known sigma, specs/identify_budworm_B_noise.toml;
// specs/identify_budworm_sigma_x0.toml estimates the noise levels and an initial state
// too) on DRAWS data sets, each identified (its multi-start) and profiled; a 95 % interval
// should hold the true value in about 95 % of the draws, per parameter. The truth is the
// spec's own: its true parameters (the observables' too), its x0, its synthetic noise's
// sigma. The Hessian's
// intervals (theta ± z sigma from (SᵀS)⁻¹) are counted beside them.
// Usage: bench_profile_coverage [DRAWS] [LEVEL] [SPEC]   (default 50 draws, 0.95)
#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "bench/bench_util.hpp"
#include "io/data/observations.hpp"
#include "io/spec/identify_spec.hpp"
#include "sweeps/identification/profile.hpp"

int main(int argc, char** argv) {
  using namespace attain;
  const int draws = argc > 1 ? std::atoi(argv[1]) : 50;
  const double level = argc > 2 ? std::atof(argv[2]) : 0.95;
  const std::string spec_name = argc > 3 ? argv[3] : "identify_budworm_B_noise.toml";
  std::ifstream in(std::string(ATTAIN_SOURCE_DIR) + "/specs/" + spec_name);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // Each draw reseeds every data table's noise ([data] and each [experiment.data]): a
  // study's experiments all vary, or a fixed one would bias every draw alike.
  const auto reseeded = [&](int draw) {
    std::istringstream lines(text);
    std::string out, line, table;
    int tables = 0;
    while (std::getline(lines, line)) {
      if (!line.empty() && line[0] == '[') table = line.substr(0, line.find(']') + 1);
      if ((table == "[data]" || table == "[experiment.data]") && line.rfind("seed =", 0) == 0)
        line = "seed = " + std::to_string(1000 + 10 * draw + tables++);
      out += line + "\n";
    }
    return std::make_pair(out, tables);
  };
  if (reseeded(0).second == 0) {
    std::fprintf(stderr, "%s: no [data] table has a noise seed to vary\n", spec_name.c_str());
    return 2;
  }
  std::vector<double> truth_alpha;
  std::vector<std::string> names;
  {
    const spec::IdentifySpec s = data::read_identify_study_text(std::string(ATTAIN_SOURCE_DIR) + "/specs/coverage.toml",
                                                                text, ModelRegistry::builtin());
    for (const EstimatedParameter& e : s.config.problem.estimated) {
      const int x = std::max(e.experiment, 0);
      names.push_back(e.name);
      truth_alpha.push_back(
          e.quantity == EstimatedQuantity::kParameter              ? s.data[x].true_parameters[e.index]
          : e.quantity == EstimatedQuantity::kInitialState         ? s.config.problem.experiments[x].x0[e.index]
          : e.quantity == EstimatedQuantity::kObservationParameter ? s.data[x].true_observation_parameters.at(e.index)
                                                                   : s.data[x].noise.at(e.index));
    }
  }
  const std::size_t q = names.size();
  std::vector<int> held(q, 0), held_hessian(q, 0), closed(q, 0);
  const auto t0 = std::chrono::steady_clock::now();
  for (int seed = 1; seed <= draws; ++seed) {
    const std::string spec = reseeded(seed).first;
    spec::IdentifySpec s = data::read_identify_study_text(std::string(ATTAIN_SOURCE_DIR) + "/specs/coverage.toml", spec,
                                                          ModelRegistry::builtin());
    s.config.starts = 8;
    s.config.threads = 2;
    const MultiStartOutcome o = run_multistart(s.config);
    if (o.best_start < 0) continue;
    const IdentificationProblem p(s.config.problem);
    ProfileConfig c;
    c.identification = s.config;
    c.theta_hat = p.theta_from_alpha(o.starts[o.best_start].alpha);
    c.best_cost = o.best_cost;
    c.hessian = o.starts[o.best_start].hessian;
    c.level = level;
    const ProfileOutcome r = run_profiles(c);
    const std::vector<double> truth = p.theta_from_alpha(truth_alpha);
    const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> H(
        c.hessian.data(), static_cast<Eigen::Index>(q), static_cast<Eigen::Index>(q));
    const Eigen::MatrixXd C = H.inverse();
    const double z = std::sqrt(chi2_quantile_1(level));
    for (const ParameterProfile& prof : r.profiles) {
      const int j = prof.parameter;
      const bool lo_ok = prof.lower_end != IntervalEnd::kCrossed || prof.lower <= truth[j];
      const bool hi_ok = prof.upper_end != IntervalEnd::kCrossed || prof.upper >= truth[j];
      held[j] += lo_ok && hi_ok;
      closed[j] += prof.lower_end == IntervalEnd::kCrossed && prof.upper_end == IntervalEnd::kCrossed;
      held_hessian[j] += std::abs(c.theta_hat[j] - truth[j]) <= z * std::sqrt(C(j, j));
    }
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("CPU: %s; %s, %d draws, level %.2f, %.1f s\n\n", bench::cpu_name().c_str(), spec_name.c_str(), draws,
              level, seconds);
  std::printf(
      "| parameter | profile intervals holding the truth | closed at both ends | Hessian intervals holding it |\n");
  std::printf("|---|---:|---:|---:|\n");
  for (std::size_t j = 0; j < q; ++j)
    std::printf("| %s | %d / %d (%.0f %%) | %d | %d / %d (%.0f %%) |\n", names[j].c_str(), held[j], draws,
                100.0 * held[j] / draws, closed[j], held_hessian[j], draws, 100.0 * held_hessian[j] / draws);
  // The binomial spread of the count at the nominal level, for reading the table.
  const double sd = std::sqrt(draws * level * (1 - level));
  std::printf("\nAt the nominal %.0f %%, the count is %.1f ± %.1f (one binomial standard deviation).\n", 100 * level,
              draws * level, sd);
  return 0;
}
