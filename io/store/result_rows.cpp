#include "io/store/result_rows.hpp"

#include <cmath>
#include <limits>

#include "sweeps/time_sweep/starting_controls.hpp"

namespace attain::store {

namespace {

constexpr std::size_t kStartNameWidth = 96;

// n values, NaN when the row has none.
void put_or_nan(const std::vector<double>& v, std::size_t n, double* out) {
  for (std::size_t i = 0; i < n; ++i) out[i] = v.size() == n ? v[i] : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

Schema<TauResult> tau_result_schema(const SweepDims& dims) {
  using R = TauResult;
  const auto n = static_cast<std::size_t>(dims.num_states);
  const int m = dims.num_controls, N = dims.full_intervals;
  Schema<R> s;
  s.push_back(int_column<R>(
      "task_id", "stable id: the order in which the plan created the task", [](const R& r) { return r.id; },
      [](R& r, int v) { r.id = v; }));
  s.push_back(int_column<R>(
      "round", "0: the grid; then the bracket's verification and the k-section rounds",
      [](const R& r) { return r.round; }, [](R& r, int v) { r.round = v; }));
  s.push_back(int_column<R>(
      "intervals", "N of this task's control (the grid round may be coarser)", [](const R& r) { return r.intervals; },
      [](R& r, int v) { r.intervals = v; }));
  s.push_back(double_column<R>(
      "tau", "final time", [](const R& r) { return r.tau; }, [](R& r, double v) { r.tau = v; }));
  s.push_back(double_column<R>(
      "J", "least cost found, 1/2 |W (x(tau) - x_d)|^2", [](const R& r) { return r.J; },
      [](R& r, double v) { r.J = v; }));
  s.push_back(double_column<R>(
      "phi", "sqrt(2 J): distance from the attainable set to the target", [](const R& r) { return r.phi; },
      [](R& r, double v) { r.phi = v; }));
  s.push_back(int_column<R>(
      "reached", "1: phi <= phi_tolerance", [](const R& r) { return r.reached ? 1 : 0; },
      [](R& r, int v) { r.reached = v != 0; }));
  add_status_columns(s);
  s.push_back(string_column<R>(
      "best_start", "the starting control whose solution was kept", kStartNameWidth,
      [](const R& r) { return r.best_start; }, [](R& r, const std::string& v) { r.best_start = v; }));
  s.push_back(int_column<R>(
      "iterations", "optimiser iterations, summed over the starts", [](const R& r) { return r.iterations; },
      [](R& r, int v) { r.iterations = v; }));
  s.push_back(int_column<R>(
      "evaluations", "cost and gradient evaluations, summed over the starts", [](const R& r) { return r.evaluations; },
      [](R& r, int v) { r.evaluations = v; }));
  add_timing_columns(s);
  s.push_back(array_column<R>(
      "final_state", "x(tau) under the kept control (NaN: failed)", {n},
      [n](const R& r, double* out) { put_or_nan(r.final_state, n, out); },
      [n](R& r, const double* in) {
        if (!r.status.failed()) r.final_state.assign(in, in + n);
      }));
  s.push_back(array_column<R>(
      "controls", "the kept control, N x m at the full N (a coarse one resampled exactly; NaN: failed)",
      {static_cast<hsize_t>(N), static_cast<hsize_t>(m)},
      [m, N](const R& r, double* out) {
        const std::size_t w = static_cast<std::size_t>(N) * m;
        if (r.u.empty()) {
          std::fill(out, out + w, std::numeric_limits<double>::quiet_NaN());
          return;
        }
        const std::vector<double> u = resample_control(r.u, r.intervals, N, m);
        std::copy(u.begin(), u.end(), out);
      },
      [m, N](R& r, const double* in) {
        if (r.status.failed()) return;
        const std::vector<double> full(in, in + static_cast<std::size_t>(N) * m);
        r.u = resample_control(full, N, r.intervals, m);
      }));
  add_trace_column(s, 0);
  return s;
}

Schema<StartResult> start_result_schema(int num_parameters) {
  using R = StartResult;
  const auto q = static_cast<std::size_t>(num_parameters);
  Schema<R> s;
  s.push_back(int_column<R>(
      "start_id", "the start's index in the sampler's sequence", [](const R& r) { return r.id; },
      [](R& r, int v) { r.id = v; }));
  add_status_columns(s);
  s.push_back(double_column<R>(
      "cost", "final cost J (NaN or inf: failed)", [](const R& r) { return r.cost; },
      [](R& r, double v) { r.cost = v; }));
  s.push_back(double_column<R>(
      "cost0", "J at the starting point", [](const R& r) { return r.cost0; }, [](R& r, double v) { r.cost0 = v; }));
  s.push_back(int_column<R>(
      "iterations", "optimiser iterations", [](const R& r) { return r.iterations; },
      [](R& r, int v) { r.iterations = v; }));
  s.push_back(int_column<R>(
      "evaluations", "evaluations of J", [](const R& r) { return r.evaluations; },
      [](R& r, int v) { r.evaluations = v; }));
  s.push_back(int_column<R>(
      "gradient_evaluations", "of which also of the gradient (residuals and their Jacobian S)",
      [](const R& r) { return r.gradient_evaluations; }, [](R& r, int v) { r.gradient_evaluations = v; }));
  add_timing_columns(s);
  s.push_back(array_column<R>(
      "starts", "the starting point, natural parameters", {q},
      [q](const R& r, double* out) { put_or_nan(r.alpha0, q, out); },
      [q](R& r, const double* in) { r.alpha0.assign(in, in + q); }));
  s.push_back(array_column<R>(
      "estimates", "the estimate, natural parameters (NaN: failed before it had one)", {q},
      [q](const R& r, double* out) { put_or_nan(r.alpha, q, out); },
      [q](R& r, const double* in) {
        r.alpha.assign(in, in + q);
        if (r.status.failed() && q > 0 && std::isnan(r.alpha[0])) r.alpha.clear();
      }));
  s.push_back(array_column<R>(
      "gradient", "grad J = S^T r at the estimate, on the search scale theta (NaN: none)", {q},
      [q](const R& r, double* out) { put_or_nan(r.gradient, q, out); },
      [q](R& r, const double* in) {
        if (q > 0 && !std::isnan(in[0])) r.gradient.assign(in, in + q);
      }));
  s.push_back(array_column<R>(
      "hessian", "the Gauss-Newton Hessian S^T S at the estimate, on the search scale theta (NaN: none)", {q, q},
      [q](const R& r, double* out) { put_or_nan(r.hessian, q * q, out); },
      [q](R& r, const double* in) {
        if (q > 0 && !std::isnan(in[0])) r.hessian.assign(in, in + q * q);
      }));
  add_trace_column(s, num_parameters);
  return s;
}

JournalHeader sweep_journal_header(const std::string& spec_text, const std::string& model, const std::string& strategy,
                                   const std::string& method, const SweepDims& dims, bool trace) {
  return {
      "sweep_journal",
      spec_text,
      model,
      {{"strategy", strategy}, {"method", method}, trace_setting(trace)},
      {{"full_intervals", dims.full_intervals}, {"num_states", dims.num_states}, {"num_controls", dims.num_controls}}};
}

JournalHeader identify_journal_header(const std::string& spec_text, const std::string& model, const std::string& method,
                                      int num_parameters, bool trace) {
  return {"identify_journal",
          spec_text,
          model,
          {{"method", method}, trace_setting(trace)},
          {{"num_parameters", num_parameters}}};
}

SweepJournal::Contents read_sweep_journal(const std::string& path) {
  return SweepJournal::read(
      path, sweep_journal_header("", "", "", "", {}), "sweep journal", [](const JournalHeader& h) {
        return tau_result_schema({static_cast<int>(h.size("num_states")), static_cast<int>(h.size("num_controls")),
                                  static_cast<int>(h.size("full_intervals"))});
      });
}

IdentifyJournal::Contents read_identify_journal(const std::string& path) {
  return IdentifyJournal::read(
      path, identify_journal_header("", "", "", 0), "identification journal",
      [](const JournalHeader& h) { return start_result_schema(static_cast<int>(h.size("num_parameters"))); });
}

}  // namespace attain::store
