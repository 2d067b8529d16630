#include "io/store/kinds/profile.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <limits>

#include "engine/errors.hpp"
#include "io/store/enumerations.hpp"
#include "io/store/h5.hpp"
#include "io/store/seal.hpp"
#include "io/store/kinds/identify.hpp"
#include "io/store/result_rows.hpp"
#include "io/store/table_io.hpp"

namespace attain::store {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

Schema<ProfilePoint> profile_point_schema(int num_parameters) {
  using R = ProfilePoint;
  const auto q = static_cast<std::size_t>(num_parameters);
  Schema<R> s;
  s.push_back(int_column<R>(
      "point_id", "stable id: round-major, the walks in order (parameter, down then up)",
      [](const R& r) { return r.id; }, [](R& r, int v) { r.id = v; }));
  s.push_back(int_column<R>(
      "parameter", "the parameter held (index into the estimated ones; q + m: combination m)",
      [](const R& r) { return r.parameter; }, [](R& r, int v) { r.parameter = v; }));
  s.push_back(int_column<R>(
      "direction", "-1 down from the best estimate, +1 up", [](const R& r) { return r.direction; },
      [](R& r, int v) { r.direction = v; }));
  s.push_back(int_column<R>(
      "step", "the walk's step number (bisections of a crossing included)", [](const R& r) { return r.step; },
      [](R& r, int v) { r.step = v; }));
  s.push_back(double_column<R>(
      "value", "theta of the parameter held, on the search scale (a combination: its value, natural units)",
      [](const R& r) { return r.value; }, [](R& r, double v) { r.value = v; }));
  add_status_columns(s);
  s.push_back(double_column<R>(
      "cost", "J at the optimum over the other parameters", [](const R& r) { return r.cost; },
      [](R& r, double v) { r.cost = v; }));
  s.push_back(int_column<R>(
      "iterations", "optimiser iterations", [](const R& r) { return r.iterations; },
      [](R& r, int v) { r.iterations = v; }));
  s.push_back(int_column<R>(
      "evaluations", "evaluations of J", [](const R& r) { return r.evaluations; },
      [](R& r, int v) { r.evaluations = v; }));
  add_timing_columns(s);
  s.push_back(array_column<R>(
      "theta", "every parameter on the search scale at the point (the profile path)", {q},
      [q](const R& r, double* out) {
        for (std::size_t j = 0; j < q; ++j) out[j] = j < r.theta.size() ? r.theta[j] : kNaN;
      },
      [q](R& r, const double* in) {
        if (!std::isnan(in[0])) r.theta.assign(in, in + q);
      }));
  add_trace_column(s, num_parameters);
  return s;
}

JournalHeader profile_journal_header(const std::string& spec_text, const std::string& model,
                                     std::vector<std::pair<std::string, std::string>> settings, int num_parameters) {
  return {"profile_journal", spec_text, model, std::move(settings), {{"num_parameters", num_parameters}}};
}

ProfileJournal::Contents read_profile_journal(const std::string& path) {
  return ProfileJournal::read(
      path,
      profile_journal_header(
          "", "",
          {{"identification", ""}, {"level", ""}, {"step", ""}, {"max_steps", ""}, {"parameters", ""}, {"trace", ""}},
          0),
      "profile journal",
      [](const JournalHeader& h) { return profile_point_schema(static_cast<int>(h.size("num_parameters"))); });
}

namespace {

struct ProfileRootAttributes {
  std::string identification_file;
};
const AttributeSchema<ProfileRootAttributes>& profile_root_schema() {
  using R = ProfileRootAttributes;
  static const AttributeSchema<R> schema = {
      attr<R>("identification_file", "the identification's results file the profiles start from",
              &R::identification_file),
  };
  return schema;
}

}  // namespace

const AttributeSchema<ProfileAttributes>& profile_attributes_schema() {
  using A = ProfileAttributes;
  static const AttributeSchema<A> schema = {
      attr<A>("parameter_names", "the estimated parameters (theta's columns)", &A::parameter_names),
      attr<A>("parameter_scales", "each one's search scale: linear or log", &A::parameter_scales),
      attr<A>("theta_hat", "the best estimate the walks start from, on the search scale", &A::theta_hat),
      attr<A>("best_cost", "J at the best estimate", &A::best_cost),
      attr<A>("cost_offset", "-ln L = cost + cost_offset (0 for least squares)", &A::cost_offset),
      attr<A>("level", "the intervals' confidence level", &A::level),
      attr<A>("trace", "on: every point's iterations are kept (trace, trace_offsets)", &A::trace),
      attr<A>("chi2", "the chi-square quantile of one degree of freedom at the level", &A::chi2),
      attr<A>("threshold", "the rise of J that ends an interval", &A::threshold),
      attr<A>("noise_model", "gaussian, laplace or least_squares", &A::noise_model),
      attr<A>("threshold_meaning", "how the threshold is made, in words", &A::threshold_meaning),
      attr<A>("step", "a walk's step, as a fraction of the parameter's range", &A::step),
      attr<A>("max_steps", "steps per direction at most", &A::max_steps),
      attr<A>("rounds", "the rounds of the run", &A::rounds),
      when(attr<A>("combination_names", "the profiled linear combinations (rows with parameter = q + m)",
                   &A::combination_names),
           [](const A& a) { return !a.combination_names.empty(); }),
  };
  return schema;
}

ProfileFile read_profile_file(const H5::H5File& f) {
  ProfileFile p;
  p.provenance = read_provenance(f, "profile", "/profile", "a profile's", "`attain profile IDENTIFICATION -o FILE`");
  const H5::Group g = f.openGroup("/profile");
  read_attributes(g, profile_attributes_schema(), p.profile);
  const H5::Group iv = g.openGroup("intervals");
  p.interval_names = h5::read_strings(iv, "name");
  p.lower_end = h5::read_strings(iv, "lower_end");
  p.upper_end = h5::read_strings(iv, "upper_end");
  p.lower = h5::read_doubles(iv, "lower");
  p.upper = h5::read_doubles(iv, "upper");
  p.hessian_lower = h5::read_doubles(iv, "hessian_lower");
  p.hessian_upper = h5::read_doubles(iv, "hessian_upper");
  const std::size_t n = p.interval_names.size();
  if (p.lower.size() != n || p.upper.size() != n || p.lower_end.size() != n || p.upper_end.size() != n ||
      p.hessian_lower.size() != n || p.hessian_upper.size() != n)
    throw InputError("the results file is inconsistent: /profile/intervals has columns of unequal length");
  return p;
}

void write_profile_file(const std::string& path, const std::string& identification_file, const SpecCopy& spec,
                        const RunInfo& run, const ProfileConfig& config, const ProfileOutcome& o) {
  H5::Exception::dontPrint();
  const IdentificationProblemData& d = config.identification.problem;
  const IdentificationProblem problem(d);
  const int q = problem.num_parameters();
  const auto schema = profile_point_schema(q);
  // The table, and as much again for pyPESTO's profile layout.
  H5::H5File file = create_results_file(path, 2 * raw_bytes(schema, o.points) + (std::uintmax_t{1} << 20));
  H5::Group root = file.openGroup("/");
  ProfileRootAttributes ra{identification_file};
  write_attributes(root, profile_root_schema(), ra, false);
  write_provenance(root, "profile", d.model->info(), spec.text, spec.path, run,
                   attribute_entries(profile_root_schema()));

  H5::Group g = file.createGroup("/profile");
  write_table(g, schema, o.points);
  write_stop_reasons(file);
  write_enumeration(file, "interval_end", interval_end_names(),
                    "how a profile interval's end came about, by code: the value of /profile/intervals/lower_end_code "
                    "and upper_end_code");
  std::vector<std::string> names;
  ProfileAttributes a;
  for (const auto& e : d.estimated) {
    names.push_back(e.name);
    a.parameter_scales.push_back(e.scale == ParameterScale::kLog ? "log" : "linear");
  }
  a.parameter_names = names;
  const bool gaussian = is_likelihood(d.noise_kind());
  a.theta_hat = config.theta_hat;
  a.best_cost = config.best_cost;
  a.cost_offset = problem.cost_offset();
  a.level = config.level;
  a.trace = trace_setting(config.identification.optimizer.record_trace).second;
  a.chi2 = chi2_quantile_1(config.level);
  a.threshold = o.threshold;
  a.noise_model = to_string(d.noise_kind());
  a.threshold_meaning = gaussian ? "likelihood ratio: J - J* <= chi2_1(level)/2"
                                 : "least squares: J - J* <= chi2_1(level)/2 s^2, s^2 = 2 J*/(N - q) from the fit, "
                                   "and at least the multistart's 'equally good'";
  a.step = config.step;
  a.max_steps = config.max_steps;
  a.rounds = o.rounds;
  for (const ProfileCombination& c : config.combinations) a.combination_names.push_back(c.name);
  write_attributes(g, profile_attributes_schema(), a);
  if (!config.combinations.empty()) {
    // Profiled combinations: rows with parameter = q + m hold combination m's value.
    std::vector<double> weights;
    for (const ProfileCombination& c : config.combinations)
      weights.insert(weights.end(), c.weights.begin(), c.weights.end());
    h5::write(g, "combination_weights", weights, {a.combination_names.size(), static_cast<hsize_t>(q)});
  }

  // The intervals, per profiled parameter, on θ and in the parameter's own units,
  // with the Hessian's (θ̂ ± z σ, σ² = [(SᵀS)⁻¹]_jj · 2ΔJ/χ²) beside them.
  // A combination's (index q + m) on its own value: ĉ ± z σ, σ² = gᵀ(SᵀS)⁺g · 2ΔJ/χ².
  const std::size_t M = config.combinations.size();
  std::vector<double> hess_sd(static_cast<std::size_t>(q) + M, kNaN), hat = config.theta_hat;
  const std::vector<double> alpha_hat = problem.alpha_from_theta(config.theta_hat);
  for (const ProfileCombination& c : config.combinations) {
    hat.push_back(c.value(alpha_hat));
    names.push_back(c.name);
  }
  if (config.hessian.size() == static_cast<std::size_t>(q) * q) {
    Eigen::MatrixXd H(q, q);
    for (int i = 0; i < q; ++i)
      for (int k = 0; k < q; ++k) H(i, k) = config.hessian[static_cast<std::size_t>(i) * q + k];
    const double variance_scale = 2.0 * o.threshold / chi2_quantile_1(config.level);
    const Eigen::FullPivLU<Eigen::MatrixXd> lu(H);
    if (lu.isInvertible()) {
      const Eigen::MatrixXd C = lu.inverse();
      for (int j = 0; j < q; ++j)
        if (C(j, j) > 0.0) hess_sd[j] = std::sqrt(C(j, j) * variance_scale);
    }
    for (std::size_t m = 0; m < M; ++m) {
      const double var =
          combination_variance(H, combination_gradient(problem, config.combinations[m], alpha_hat)) * variance_scale;
      if (var > 0.0) hess_sd[q + m] = std::sqrt(var);  // +inf: open
    }
  }
  H5::Group iv = file.createGroup("/profile/intervals");
  std::vector<int> index;
  std::vector<double> lo, hi, alo, ahi, hlo, hhi;
  std::vector<std::string> lo_end, hi_end, which;
  std::vector<int> lo_code, hi_code;
  const double z = std::sqrt(chi2_quantile_1(config.level));
  auto natural = [&](int j, double theta) {
    return j < q && d.estimated[j].scale == ParameterScale::kLog ? std::exp(theta) : theta;
  };
  for (const ParameterProfile& p : o.profiles) {
    index.push_back(p.parameter);
    which.push_back(names[p.parameter]);
    lo.push_back(p.lower);
    hi.push_back(p.upper);
    alo.push_back(natural(p.parameter, p.lower));
    ahi.push_back(natural(p.parameter, p.upper));
    lo_end.push_back(to_string(p.lower_end));
    hi_end.push_back(to_string(p.upper_end));
    lo_code.push_back(static_cast<int>(p.lower_end));
    hi_code.push_back(static_cast<int>(p.upper_end));
    hlo.push_back(natural(p.parameter, hat[p.parameter] - z * hess_sd[p.parameter]));
    hhi.push_back(natural(p.parameter, hat[p.parameter] + z * hess_sd[p.parameter]));
  }
  const auto P = static_cast<hsize_t>(index.size());
  h5::write(iv, "parameter", index, {P});
  h5::write(iv, "name", which);
  h5::write(iv, "theta_lower", lo, {P});
  h5::write(iv, "theta_upper", hi, {P});
  h5::write(iv, "lower", alo, {P});
  h5::write(iv, "upper", ahi, {P});
  h5::write(iv, "lower_end", lo_end);
  h5::write(iv, "upper_end", hi_end);
  h5::write(iv, "lower_end_code", lo_code, {P});
  h5::write(iv, "upper_end_code", hi_code, {P});
  h5::write(iv, "hessian_lower", hlo, {P});
  h5::write(iv, "hessian_upper", hhi, {P});

  // pyPESTO: the identification's problem and starts, and /profiling/0/{j} as
  // pyPESTO's ProfileResultHDF5Writer writes a ProfilerResult.
  {
    const hid_t src = H5Fopen(identification_file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    if (src < 0) throw InputError("cannot reopen '" + identification_file + "'");
    for (const char* grp : {"problem", "optimization"})
      if (H5Lexists(src, grp, H5P_DEFAULT) > 0 && H5Ocopy(src, grp, file.getId(), grp, H5P_DEFAULT, H5P_DEFAULT) < 0) {
        H5Fclose(src);
        throw IoError(std::string("copying /") + grp + " from '" + identification_file + "' failed");
      }
    H5Fclose(src);
  }
  H5::Group pr = file.createGroup("/profiling");
  H5::Group p0 = pr.createGroup("0");
  const double fval_best = config.best_cost + problem.cost_offset();
  for (int j = 0; j < q; ++j) {
    H5::Group pg = p0.createGroup(std::to_string(j));
    const ParameterProfile* prof = nullptr;
    for (const ParameterProfile& p : o.profiles)
      if (p.parameter == j) prof = &p;
    if (prof == nullptr) {
      h5::attribute(pg, "IsNone", 1LL);
      continue;
    }
    std::vector<int> pts;  // in order of the value, failed points left out
    for (int i : prof->points)
      if (i < 0 || !o.points[i].status.failed()) pts.push_back(i);
    const auto n = static_cast<hsize_t>(pts.size());
    std::vector<double> x(static_cast<std::size_t>(q) * n), fval, ratio, gradnorm, exitflag, time, color;
    double total = 0.0;
    long long evaluations = 0;
    for (hsize_t k = 0; k < n; ++k) {
      const int i = pts[k];
      const std::vector<double>& th = i < 0 ? config.theta_hat : o.points[i].theta;
      const double J = i < 0 ? config.best_cost : o.points[i].cost;
      for (int r = 0; r < q; ++r) x[static_cast<std::size_t>(r) * n + k] = th[r];  // q × points
      fval.push_back(J + problem.cost_offset());
      ratio.push_back(std::exp(fval_best - fval.back()));
      gradnorm.push_back(kNaN);
      exitflag.push_back(i < 0 ? 0.0 : static_cast<double>(pypesto_exitflag(o.points[i].status)));
      time.push_back(i < 0 ? 0.0 : o.points[i].wall_seconds);
      for (double c : {1.0, 0.0, 0.0, 0.3}) color.push_back(c);
      if (i >= 0) total += o.points[i].wall_seconds, evaluations += o.points[i].evaluations;
    }
    h5::write(pg, "x_path", x, {static_cast<hsize_t>(q), n});
    h5::write(pg, "fval_path", fval, {n});
    h5::write(pg, "ratio_path", ratio, {n});
    h5::write(pg, "gradnorm_path", gradnorm, {n});
    h5::write(pg, "exitflag_path", exitflag, {n});
    h5::write(pg, "time_path", time, {n});
    h5::write(pg, "color_path", color, {n, 4});
    h5::attribute(pg, "IsNone", 0LL);
    h5::attribute(pg, "time_total", total);
    h5::attribute(pg, "n_fval", evaluations);
    h5::attribute(pg, "n_grad", 0LL);
    h5::attribute(pg, "n_hess", 0LL);
    h5::attribute(pg, "message",
                  "attain profile: lower end " + std::string(to_string(prof->lower_end)) + ", upper end " +
                      to_string(prof->upper_end));
  }
  file.flush(H5F_SCOPE_GLOBAL);
  file.close();
}

ProfileFile read_profile_file(const std::string& path, bool ignore_checksum) {
  return read_results(path, ignore_checksum, [](const H5::H5File& f) { return read_profile_file(f); });
}

}  // namespace attain::store
