// `attain profile`: profile likelihoods of an identification's parameters, from
// its best estimate, with the confidence intervals they give.
#include <omp.h>

#include <cctype>
#include <charconv>
#include <chrono>
#include <regex>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include "engine/errors.hpp"
#include "engine/validate.hpp"
#include "io/cli/commands.hpp"
#include "io/cli/petab_study.hpp"
#include "io/cli/journaled_run.hpp"
#include "io/cli/model_libraries.hpp"
#include "io/cli/parse_util.hpp"
#include "io/mpi/mpi_run.hpp"
#include "io/data/observations.hpp"
#include "io/spec/identify_spec.hpp"
#include "io/store/kinds/identify.hpp"
#include "io/store/output_file.hpp"
#include "io/store/kinds/profile.hpp"
#include "io/store/result_rows.hpp"

namespace attain::cli {

namespace {

struct ProfileOptions {
  std::string identification;
  RunOptions run;  // -o, --threads, --overwrite, --resume, --progress, --no-trace, --models
  bool ignore_checksum = false;
  std::vector<std::string> parameters;
  std::vector<std::string> combinations;  // "m_k+m_l", "2*a - b"
  double level = 0.95, step = 0.02;
  int max_steps = 100;
};

// The identification to profile: its spec (rebuilt from the file's copy, with the
// data the file holds), best estimate, cost and Hessian.
struct Identified {
  spec::IdentifySpec spec;
  std::vector<double> alpha_hat, hessian;
  double best_cost = std::nan("");
};

Identified read_identification(const std::string& path, const std::vector<std::string>& models, bool ignore_checksum) {
  const store::IdentifyFile file = store::read_identify_file(path, ignore_checksum);
  const store::IdentifyAttributes& a = file.identify;
  Identified id;
  const std::string& spec_path = file.provenance.spec_path;
  if (is_petab_problem(spec_path)) {
    // A PEtab problem is its files: read again from where they were, and the same as then.
    id.spec = petab_identify_spec(spec_path, command_registry(models), 0, 1);
    if (id.spec.text != file.provenance.spec)
      throw InputError("'" + path + "' is an identification of the PEtab problem " + spec_path +
                       ", whose files have changed since (or are not there): profile it from the same files");
  } else {
    id.spec = data::read_identify_study_text(spec_path, file.provenance.spec, command_registry(models));
  }
  // The identification's own integrator, as its file names it (the model's
  // default may have changed since). A file from before it was recorded, of a
  // spec that named none, was integrated by CVODES BDF.
  CvodesOptions& cv = id.spec.config.problem.cvodes;
  if (a.integrator.empty()) {
    if (id.spec.integrator_from_model) cv = CvodesOptions{};
  } else if (a.integrator != spec::integrator_name(cv)) {
    const std::optional<IntegratorMethod> method = parse_integrator_method(a.integrator);
    if (!method) {
      std::string known;
      for (IntegratorMethod m : kIntegratorMethods) known += (known.empty() ? "" : ", ") + std::string(to_string(m));
      throw InputError("'" + path + "' names the integrator '" + a.integrator + "', which this attain does not know (" +
                       known + ")");
    }
    set_integrator_method(cv, *method);
    cv.newton = cv.bdf;
    cv.rtol = a.integrator_rtol;
    cv.atol = a.integrator_atol;
    cv.validate();
  }
  const int q = static_cast<int>(id.spec.config.problem.estimated.size());
  const std::vector<StartResult>& rows = file.starts;
  const long long best = a.best_start;
  if (best < 0 || best >= static_cast<long long>(rows.size()) || rows[best].alpha.size() != static_cast<std::size_t>(q))
    throw InputError("'" + path + "' has no best estimate to profile from (every start failed?)");
  id.alpha_hat = rows[best].alpha;
  id.hessian = rows[best].hessian;
  id.best_cost = rows[best].cost;
  // The data as that run used them (the spec's file may have moved since).
  std::vector<Experiment>& experiments = id.spec.config.problem.experiments;
  if (!file.data.empty()) {
    if (file.data.size() != experiments.size())
      throw InputError("'" + path + "' holds the data of " + std::to_string(file.data.size()) +
                       " experiments; its spec has " + std::to_string(experiments.size()));
    for (std::size_t e = 0; e < experiments.size(); ++e) {
      experiments[e].data.t = file.data[e].t;
      experiments[e].data.y = file.data[e].y;
    }
  }
  return id;
}

// "m_k+m_l", "2*a - 0.5*b", "x0.E - k@radial": terms of an optional number, '*', and an
// estimated parameter's name, joined by + or -. InputError naming --combination otherwise.
ProfileCombination parse_combination(const std::string& text, const std::vector<EstimatedParameter>& est) {
  ProfileCombination c;
  c.weights.assign(est.size(), 0.0);
  for (char ch : text)
    if (!std::isspace(static_cast<unsigned char>(ch))) c.name += ch;
  std::string names;
  for (const auto& e : est) names += (names.empty() ? "" : ", ") + e.name;
  const auto bad = [&](const std::string& why) {
    return InputError("--combination", "'" + text + "': " + why + " (write e.g. m_k+m_l or 2*a-b with " + names + ")");
  };
  // A term: an optional sign, an optional number and '*', a name.
  static const std::regex term(
      R"(([+-]?)(?:((?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?)\*)?([A-Za-z_][A-Za-z0-9_.@]*))");
  int terms = 0;
  for (auto at = c.name.cbegin(); at != c.name.cend();) {
    std::smatch m;
    if (!std::regex_search(at, c.name.cend(), m, term, std::regex_constants::match_continuous) ||
        (terms > 0 && m[1].length() == 0))
      throw bad("no term of a linear combination (a number times a parameter) at '" + std::string(at, c.name.cend()) +
                "'");
    const std::string name = m[3];
    double magnitude = 1.0;
    if (m[2].matched) {
      // The regex admits only digits, '.', an exponent: from_chars fails only out of range (1e999).
      const std::string digits = m[2];
      const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), magnitude);
      if (ec != std::errc() || end != digits.data() + digits.size() || !std::isfinite(magnitude))
        throw bad("the weight " + digits + " of '" + name + "' is beyond the range of a double");
    }
    const double weight = (m[1] == "-" ? -1.0 : 1.0) * magnitude;
    int j = -1;
    for (std::size_t k = 0; k < est.size(); ++k)
      if (est[k].name == name) j = static_cast<int>(k);
    if (j < 0) throw bad("'" + name + "' is not an estimated parameter");
    if (!std::isfinite(weight) || weight == 0.0) throw bad("the weight of '" + name + "' must be a non-zero number");
    c.weights[j] += weight;
    ++terms;
    at = m[0].second;
  }
  if (terms == 0) throw bad("it has no terms");
  return c;
}

std::string joined(const std::vector<double>& v) {
  std::string s;
  for (double x : v) s += (s.empty() ? "" : ",") + format_number(x);
  return s;
}

void run_profile(const ProfileOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  // Every rank would write the same file; a round holds at most two points per parameter.
  if (mpi::Session::active())
    throw InputError("attain profile",
                     "runs in one process (a round holds at most two points per parameter, "
                     "for its threads): run it without mpirun");
  std::vector<std::string> inputs = command_model_libraries(opt.run.models);
  inputs.push_back(opt.identification);
  store::refuse_output_over_inputs(opt.run.output, inputs);
  Identified id = read_identification(opt.identification, opt.run.models, opt.ignore_checksum);
  spec::IdentifySpec& s = id.spec;
  s.config.threads = resolve_threads(opt.run.threads);
  const IdentificationProblem problem(s.config.problem);
  const auto& est = s.config.problem.estimated;
  const int q = static_cast<int>(est.size());

  ProfileConfig c;
  c.identification = s.config;
  c.identification.optimizer.record_trace = !opt.run.no_trace;
  c.theta_hat = problem.theta_from_alpha(id.alpha_hat);
  c.best_cost = id.best_cost;
  c.hessian = id.hessian;
  c.level = opt.level;
  c.step = opt.step;
  c.max_steps = opt.max_steps;
  std::string names;
  for (const auto& e : est) names += (names.empty() ? "" : ", ") + e.name;
  for (const std::string& name : opt.parameters) {
    int j = -1;
    for (int k = 0; k < q; ++k)
      if (est[k].name == name) j = k;
    if (j < 0)
      throw InputError("--parameters", "'" + name + "' is not estimated in this identification (" + names + ")");
    c.parameters.push_back(j);
  }
  for (const std::string& text : opt.combinations) {
    c.combinations.push_back(parse_combination(text, est));
  }
  try {
    c.validate();
  } catch (const InputError& e) {
    // The options' fields as the command names them.
    std::string field = e.field();
    if (field.rfind("profile.", 0) == 0) field = "--" + field.substr(8);
    std::replace(field.begin(), field.end(), '_', '-');
    if (field == "--combinations") field = "--combination";
    throw InputError(field, e.detail());
  }

  std::string profiled;
  for (int j : c.parameters) profiled += (profiled.empty() ? "" : ",") + est[j].name;
  for (const ProfileCombination& comb : c.combinations) profiled += (profiled.empty() ? "" : ",") + comb.name;
  JournaledKind<ProfilePoint> kind{
      store::profile_journal_header(s.text, s.model,
                                    {{"identification", joined(c.theta_hat) + " J=" + format_number(c.best_cost)},
                                     {"level", format_number(c.level)},
                                     {"step", format_number(c.step)},
                                     {"max_steps", std::to_string(c.max_steps)},
                                     {"parameters", profiled.empty() ? "all" : profiled},
                                     store::trace_setting(c.identification.optimizer.record_trace)},
                                    q),
      store::profile_point_schema(q), store::read_profile_journal, "cost"};
  kind.header.source = opt.identification;
  JournaledCommand<ProfilePoint, OneProcessOnly> run(opt.run, std::move(kind), c, s.config.threads);
  if (run.nothing_to_do()) return;
  const ProfileOutcome o = run.solve(
      2 * q * 20, [](const ProfilePoint& p) { return p.cost; }, [](const ProfileOutcome& o) { return o.points.size(); },
      [&](const ProfileSink& sink, const std::vector<ProfilePoint>* previous, const std::function<bool()>& stop,
          campaign::RemoteSolver<ProfilePoint>* /*one process*/) { return run_profiles(c, sink, previous, stop); });
  run.stamp(s.config.threads, t0, std::chrono::steady_clock::now());
  const store::RunInfo& info = run.info();
  store::write_profile_file(run.temporary_path(), opt.identification, {s.path, s.text}, info, c, o);
  run.commit();

  std::ostringstream r;
  const NoiseKind noise = s.config.problem.noise_kind();
  const bool gaussian = is_likelihood(noise);
  r << s.model << ": profiles of " << o.profiles.size() << " parameter(s) or combination(s), " << o.points.size()
    << " points in " << o.rounds << " rounds, " << format_number(std::round(info.wall_seconds * 1000) / 1000)
    << " s on " << s.config.threads << " thread(s)\n";
  r << "  " << format_number(100 * c.level) << "% intervals where J rises by " << format_number(o.threshold) << " ("
    << (gaussian
            ? std::string("likelihood ratio, ") + (noise == NoiseKind::kLaplace ? "Laplace" : "Gaussian") + " noise"
            : "least squares: chi2/2 in units of the fitted residual variance, at least the multistart's "
              "'equally good'")
    << ")\n";
  // A combination (index q + m) is profiled on its own value, in natural units already.
  auto natural = [&](int j, double theta) {
    return j < q && est[j].scale == ParameterScale::kLog ? std::exp(theta) : theta;
  };
  for (const ParameterProfile& p : o.profiles) {
    const int j = p.parameter;
    std::string name = j < q ? est[j].name : c.combinations[j - q].name;
    const double estimate = j < q ? id.alpha_hat[j] : c.combinations[j - q].value(id.alpha_hat);
    r << "  " << std::left << std::setw(8) << name << " estimate " << format_number(estimate) << ": [";
    auto end = [&](IntervalEnd e, double theta) {
      return e == IntervalEnd::kCrossed ? format_number(natural(j, theta)) : "open (" + std::string(to_string(e)) + ")";
    };
    r << end(p.lower_end, p.lower) << ", " << end(p.upper_end, p.upper) << "]";
    if (p.lower_end == IntervalEnd::kBound && p.upper_end == IntervalEnd::kBound)
      r << "  not identifiable: flat across its bounds";
    r << '\n';
  }
  r << "  results: " << opt.run.output << '\n';
  run.print(r.str());
}

}  // namespace

void add_profile_command(CLI::App& app) {
  auto o = std::make_shared<ProfileOptions>();
  auto* cmd =
      app.add_subcommand("profile",
                         "Profile likelihoods of an identification's parameters from its best estimate: the others "
                         "re-optimised along each parameter, both ways, until the likelihood-ratio threshold or the "
                         "bound; the confidence intervals they give.");
  cmd->add_option("identification", o->identification, "Results file of `attain identify`")->required();
  add_run_options(cmd, o->run, "Results file for the profiles (HDF5)", "profile points");
  cmd->add_option("--parameters", o->parameters,
                  "Parameters to profile (default: every one estimated, or none when --combination is given)")
      ->delimiter(',');
  cmd->add_option("--combination", o->combinations,
                  "Also profile a linear combination of the parameters in their own units, e.g. m_k+m_l or "
                  "2*a-b (repeatable)");
  cmd->add_option("--level", o->level, "Confidence level of the intervals, in (0, 1)")->capture_default_str();
  cmd->add_option("--step", o->step, "A walk's step, as a fraction of the parameter's range")->capture_default_str();
  cmd->add_option("--max-steps", o->max_steps, "Steps per direction at most")->capture_default_str();
  add_ignore_checksum_option(cmd, o->ignore_checksum);
  cmd->footer(
      "Example:\n  attain identify specs/identify_budworm_B_noise.toml -o bud.h5\n"
      "  attain profile bud.h5 -o bud_profiles.h5 --level 0.95");
  cmd->callback([o] { run_profile(*o); });
}

}  // namespace attain::cli
