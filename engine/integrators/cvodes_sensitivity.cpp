#include "engine/integrators/cvodes_sensitivity.hpp"
#include "engine/validate.hpp"
#include "engine/errors.hpp"

#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

namespace attain {

const char* to_string(IntegratorMethod m) {
  switch (m) {
    case IntegratorMethod::kDopri5:
      return "dopri5";
    case IntegratorMethod::kCvodesBdf:
      return "cvodes_bdf";
    case IntegratorMethod::kCvodesAdams:
      return "cvodes_adams";
  }
  return "?";
}

std::optional<IntegratorMethod> parse_integrator_method(std::string_view name) {
  for (IntegratorMethod m : kIntegratorMethods)
    if (name == to_string(m)) return m;
  return std::nullopt;
}

IntegratorMethod integrator_method(const CvodesOptions& o) {
  return o.dopri5 ? IntegratorMethod::kDopri5 : o.bdf ? IntegratorMethod::kCvodesBdf : IntegratorMethod::kCvodesAdams;
}

void set_integrator_method(CvodesOptions& o, IntegratorMethod m) {
  o.dopri5 = m == IntegratorMethod::kDopri5;
  o.bdf = m == IntegratorMethod::kCvodesBdf;
}

std::string integrator_name(const CvodesOptions& o) { return to_string(integrator_method(o)); }

void CvodesOptions::validate() const {
  if (!std::isfinite(rtol) || rtol <= 0.0) throw InputError("cvodes.rtol", format_number(rtol) + " must be positive");
  if (!std::isfinite(atol) || atol <= 0.0) throw InputError("cvodes.atol", format_number(atol) + " must be positive");
  if (max_steps < 1) throw InputError("cvodes.max_steps", std::to_string(max_steps) + " must be at least 1");
}

struct CvodesSensitivityIntegrator::Impl {
  DynamicsPtr model;
  std::vector<int> sens;
  CvodesOptions options;
  int n = 0, m = 0, np = 0, q = 0;

  SUNContext ctx = nullptr;
  void* mem = nullptr;
  N_Vector y = nullptr;
  N_Vector* yS = nullptr;
  SUNMatrix A = nullptr;
  SUNLinearSolver LS = nullptr;
  SUNNonlinearSolver NLS = nullptr, NLS_sens = nullptr;  // fixed-point iterations only
  bool sens_initialised = false;

  // Per integration: the parameters, the input, the current segment's value.
  const double* p = nullptr;
  const InputSignal* input = nullptr;
  std::vector<double> u, fx, fu, ft, fp, dx;
  bool piecewise = true;
  std::string error;  // set by a callback that failed fatally

  void input_at(double t) {
    if (!piecewise) input->eval(t, u.data());
  }

  ~Impl() {
    if (yS != nullptr) N_VDestroyVectorArray(yS, q);
    if (mem != nullptr) CVodeFree(&mem);
    if (LS != nullptr) SUNLinSolFree(LS);
    if (NLS != nullptr) SUNNonlinSolFree(NLS);
    if (NLS_sens != nullptr) SUNNonlinSolFree(NLS_sens);
    if (A != nullptr) SUNMatDestroy(A);
    if (y != nullptr) N_VDestroy(y);
    if (ctx != nullptr) SUNContext_Free(&ctx);
  }
};

namespace {

using Impl = CvodesSensitivityIntegrator::Impl;

bool all_finite(const double* v, int n) {
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(v[i])) return false;
  return true;
}

int rhs_callback(realtype t, N_Vector y, N_Vector ydot, void* data) noexcept {
  auto* s = static_cast<Impl*>(data);
  try {
    s->input_at(t);
    s->model->rhs(t, N_VGetArrayPointer(y), s->u.data(), s->p, N_VGetArrayPointer(ydot));
    return all_finite(N_VGetArrayPointer(ydot), s->n) ? 0 : 1;  // 1: retry with a smaller step
  } catch (const std::exception& e) {
    s->error = e.what();
    return -1;
  } catch (...) {
    s->error = "unknown exception in the right-hand side";
    return -1;
  }
}

int jacobian_callback(realtype t, N_Vector y, N_Vector /*fy*/, SUNMatrix J, void* data, N_Vector, N_Vector,
                      N_Vector) noexcept {
  auto* s = static_cast<Impl*>(data);
  try {
    s->input_at(t);
    s->model->rhs_jacobian(t, N_VGetArrayPointer(y), s->u.data(), s->p, s->dx.data(), s->fx.data(), s->fu.data(),
                           s->ft.data());
    if (!all_finite(s->fx.data(), s->n * s->n)) return 1;
    for (int j = 0; j < s->n; ++j)
      for (int i = 0; i < s->n; ++i) SM_ELEMENT_D(J, i, j) = s->fx[i + s->n * j];
    return 0;
  } catch (const std::exception& e) {
    s->error = e.what();
    return -1;
  } catch (...) {
    s->error = "unknown exception in the Jacobian";
    return -1;
  }
}

// ṡ_j = f_x s_j + ∂f/∂p_j for every sensitivity j at once.
int sensitivity_callback(int Ns, realtype t, N_Vector y, N_Vector /*ydot*/, N_Vector* yS, N_Vector* ySdot, void* data,
                         N_Vector, N_Vector) noexcept {
  auto* s = static_cast<Impl*>(data);
  try {
    s->input_at(t);
    const int n = s->n;
    s->model->rhs_parameter_jacobian(t, N_VGetArrayPointer(y), s->u.data(), s->p, s->dx.data(), s->fx.data(),
                                     s->fp.data());
    for (int j = 0; j < Ns; ++j) {
      const double* sj = N_VGetArrayPointer(yS[j]);
      double* out = N_VGetArrayPointer(ySdot[j]);
      const int d = s->sens[j];
      const double* fpj = is_initial_state_direction(d) ? nullptr : s->fp.data() + static_cast<std::size_t>(n) * d;
      for (int i = 0; i < n; ++i) {
        double acc = fpj != nullptr ? fpj[i] : 0.0;
        for (int k = 0; k < n; ++k) acc += s->fx[i + n * k] * sj[k];
        out[i] = acc;
      }
      if (!all_finite(out, n)) return 1;
    }
    return 0;
  } catch (const std::exception& e) {
    s->error = e.what();
    return -1;
  } catch (...) {
    s->error = "unknown exception in the sensitivity right-hand side";
    return -1;
  }
}

// Why an integration stopped, in the user's terms where CVODES's flag has one.
std::string flag_name(int flag) {
  char* name = CVodeGetReturnFlagName(flag);  // malloc'd: ours to free
  std::string out = name != nullptr ? name : std::to_string(flag);
  std::free(name);
  return out;
}

std::string failure_message(int flag, double t) {
  const std::string code = " (CVODES: " + flag_name(flag) + ")";
  switch (flag) {
    case CV_FIRST_RHSFUNC_ERR:
      return "the model's right-hand side is not finite at the initial state: the parameters lie outside "
             "the model's domain" +
             code;
    case CV_REPTD_RHSFUNC_ERR:
    case CV_RHSFUNC_FAIL:
      return "the model's right-hand side stays non-finite near t = " + std::to_string(t) + code;
    case CV_TOO_MUCH_WORK:
      return "the integration needs more than the allowed steps before t = " + std::to_string(t) +
             " (stiff, or heading into a singularity)" + code;
    default:
      return "the integration failed at t = " + std::to_string(t) + code;
  }
}

void check(int flag, const char* what) {
  if (flag < 0)
    throw std::runtime_error(std::string("CVODES: ") + what + " failed (flag " + std::to_string(flag) + ")");
}

}  // namespace

CvodesSensitivityIntegrator::CvodesSensitivityIntegrator(DynamicsPtr model, std::vector<int> sens_params,
                                                         CvodesOptions options)
    : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.model = std::move(model);
  s.sens = std::move(sens_params);
  s.options = options;
  s.n = s.model->num_states();
  s.m = s.model->num_controls();
  s.np = s.model->num_parameters();
  s.q = static_cast<int>(s.sens.size());
  for (int j : s.sens)
    ATTAIN_ASSERT(is_initial_state_direction(j) ? initial_state_of(j) < s.n : j < s.np,
                  "CvodesSensitivityIntegrator: sensitivity direction out of range");
  s.u.assign(std::max(s.m, 1), 0.0);
  s.fx.resize(static_cast<std::size_t>(s.n) * s.n);
  s.fu.resize(static_cast<std::size_t>(s.n) * std::max(s.m, 1));
  s.ft.resize(s.n);
  s.dx.resize(s.n);
  s.fp.resize(static_cast<std::size_t>(s.n) * std::max(s.np, 1));

  check(SUNContext_Create(nullptr, &s.ctx), "SUNContext_Create");
  s.y = N_VNew_Serial(s.n, s.ctx);
  // Fused vector operations: one loop where CVODES would call several (~10 % here).
  N_VEnableFusedOps_Serial(s.y, SUNTRUE);
  N_VConst(0.0, s.y);
  s.mem = CVodeCreate(options.bdf ? CV_BDF : CV_ADAMS, s.ctx);
  if (s.mem == nullptr || s.y == nullptr) throw std::runtime_error("CVODES: out of memory");
  check(CVodeInit(s.mem, rhs_callback, 0.0, s.y), "CVodeInit");
  check(CVodeSStolerances(s.mem, options.rtol, options.atol), "CVodeSStolerances");
  check(CVodeSetUserData(s.mem, &s), "CVodeSetUserData");
  check(CVodeSetMaxNumSteps(s.mem, options.max_steps), "CVodeSetMaxNumSteps");
  if (options.newton) {
    s.A = SUNDenseMatrix(s.n, s.n, s.ctx);
    s.LS = SUNLinSol_Dense(s.y, s.A, s.ctx);
    check(CVodeSetLinearSolver(s.mem, s.LS, s.A), "CVodeSetLinearSolver");
    check(CVodeSetJacFn(s.mem, jacobian_callback), "CVodeSetJacFn");
  } else {
    s.NLS = SUNNonlinSol_FixedPoint(s.y, 0, s.ctx);
    if (s.NLS == nullptr) throw std::runtime_error("CVODES: out of memory");
    check(CVodeSetNonlinearSolver(s.mem, s.NLS), "CVodeSetNonlinearSolver");
  }
  CVodeSetErrHandlerFn(
      s.mem, [](int, const char*, const char*, char*, void*) {}, nullptr);
  if (s.q > 0) {
    s.yS = N_VCloneVectorArray(s.q, s.y);
    for (int j = 0; j < s.q; ++j) N_VConst(0.0, s.yS[j]);
  }
}

CvodesSensitivityIntegrator::~CvodesSensitivityIntegrator() = default;

IntegrationStatus CvodesSensitivityIntegrator::integrate(const double* p, const double* x0, const InputSignal& input,
                                                         const std::vector<double>& times, double* x, double* sens) {
  Impl& s = *impl_;
  IntegrationStatus status;
  const int n = s.n, q = s.q;
  const bool with_sens = sens != nullptr && q > 0;
  s.p = p;
  s.input = &input;
  s.piecewise = input.is_piecewise_constant();
  s.error.clear();
  std::vector<double> pbar(q);
  // An initial state's sensitivity is O(1) from its start at e_i: scale 1.
  for (int j = 0; j < q; ++j)
    pbar[j] = is_initial_state_direction(s.sens[j]) ? 1.0 : std::max(std::abs(p[s.sens[j]]), 1e-8);

  // Segments between the input's jumps: the integrator restarts at each one.
  std::vector<double> stops = input.breakpoints();
  int segment = 0;
  double t0 = 0.0;
  std::copy_n(x0, n, N_VGetArrayPointer(s.y));
  auto restart = [&](double t_start) {
    check(CVodeReInit(s.mem, t_start, s.y), "CVodeReInit");
    // The next jump, or none: a stop time survives CVodeReInit.
    check(CVodeSetStopTime(s.mem, segment < static_cast<int>(stops.size()) ? stops[segment] : 1e300),
          "CVodeSetStopTime");
    if (s.piecewise) input.segment_value(segment, s.u.data());
    if (!with_sens) {
      if (s.sens_initialised) CVodeSensToggleOff(s.mem);
      return;
    }
    if (!s.sens_initialised) {
      check(CVodeSensInit(s.mem, q, CV_STAGGERED, sensitivity_callback, s.yS), "CVodeSensInit");
      if (!s.options.newton) {
        s.NLS_sens = SUNNonlinSol_FixedPointSens(q, s.y, 0, s.ctx);
        if (s.NLS_sens == nullptr) throw std::runtime_error("CVODES: out of memory");
        check(CVodeSetNonlinearSolverSensStg(s.mem, s.NLS_sens), "CVodeSetNonlinearSolverSensStg");
      }
      s.sens_initialised = true;
    } else {
      check(CVodeSensReInit(s.mem, CV_STAGGERED, s.yS), "CVodeSensReInit");
    }
    check(CVodeSetSensParams(s.mem, nullptr, pbar.data(), nullptr), "CVodeSetSensParams");
    check(CVodeSensEEtolerances(s.mem), "CVodeSensEEtolerances");
    // Steps are chosen by the state's error alone: the sensitivities ride along on
    // the same steps (accurate to the tolerance: tests/engine/identification_problem_test.cpp checks
    // them against finite differences). Measured 20 % faster per start on the robot.
    check(CVodeSetSensErrCon(s.mem, SUNFALSE), "CVodeSetSensErrCon");
  };
  for (int j = 0; j < q; ++j) {
    N_VConst(0.0, s.yS[j]);
    if (is_initial_state_direction(s.sens[j])) N_VGetArrayPointer(s.yS[j])[initial_state_of(s.sens[j])] = 1.0;
  }
  restart(t0);

  double t = 0.0;
  for (std::size_t k = 0; k < times.size(); ++k) {
    const double tk = times[k];
    ATTAIN_ASSERT(tk >= 0.0 && (k == 0 || tk >= times[k - 1]), "output times must be non-negative and increasing");
    // Cross every jump before tk, restarting there.
    while (segment < static_cast<int>(stops.size()) && stops[segment] <= tk) {
      const double b = stops[segment];
      if (b > t) {
        const int flag = CVode(s.mem, b, s.y, &t, CV_NORMAL);
        if (flag < 0) {
          status.ok = false;
          status.message = s.error.empty() ? failure_message(flag, t) : s.error;
          return status;
        }
        if (with_sens) CVodeGetSens(s.mem, &t, s.yS);
        t = b;
      }
      ++segment;
      restart(b);
    }
    double* xk = x + k * n;
    if (tk > t) {
      const int flag = CVode(s.mem, tk, s.y, &t, CV_NORMAL);
      if (flag < 0) {
        status.ok = false;
        status.message = s.error.empty() ? failure_message(flag, t) : s.error;
        return status;
      }
      if (with_sens) CVodeGetSens(s.mem, &t, s.yS);
    }
    std::copy_n(N_VGetArrayPointer(s.y), n, xk);
    if (!all_finite(xk, n)) {
      status.ok = false;
      status.message = "the state is not finite at t = " + std::to_string(tk);
      return status;
    }
    if (with_sens)
      for (int j = 0; j < q; ++j) {
        const double* sj = N_VGetArrayPointer(s.yS[j]);
        for (int i = 0; i < n; ++i) sens[(k * n + i) * q + j] = sj[i];
      }
  }
  long steps = 0;
  CVodeGetNumSteps(s.mem, &steps);
  status.steps = steps;
  return status;
}

}  // namespace attain
