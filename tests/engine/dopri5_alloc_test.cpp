// Dormand–Prince with sensitivities allocates nothing once it is built: every
// operator new in this binary is counted, and a second integration (the first may
// size what it reuses) must not add one — as Drake's simulator test counts them.
// Then it agrees with CVODES at a tighter tolerance, states and sensitivities.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>

#include "engine/integrators/dopri5_sensitivity.hpp"
#include "models/registry.hpp"

namespace {
std::atomic<long> allocations{0};
}

void* operator new(std::size_t n) {
  ++allocations;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace attain {
namespace {

struct Case {
  DynamicsPtr model;
  std::vector<double> p, x0, times;
  std::vector<int> sens;
  InputSignal input;
};

Case robot() {
  Case c;
  c.model = ModelRegistry::builtin().create("cylindrical_robot").dynamics();
  c.p = c.model->info().default_parameters();
  c.x0 = {0.15, 0.0, 0.0, 0.0};
  for (int k = 1; k <= 40; ++k) c.times.push_back(0.0375 * k);
  c.sens = {0, 1, 2, 3, 4};
  c.input = InputSignal::piecewise_constant({0.0, 0.3, 0.7, 1.1}, {10, 3, -10, 3, -10, -3, 10, -3}, 2);
  return c;
}

TEST(Dopri5, TheStepLoopAllocatesNothing) {
  const Case c = robot();
  CvodesOptions o;
  o.dopri5 = true;
  Dopri5SensitivityIntegrator integrator(c.model, c.sens, o);
  const int n = 4, q = 5, K = static_cast<int>(c.times.size());
  std::vector<double> x(K * n), s(K * n * q);
  ASSERT_TRUE(integrator.integrate(c.p.data(), c.x0.data(), c.input, c.times, x.data(), s.data()).ok);
  {
    const long a0 = allocations.load();
    const std::vector<int> probe(10);
    ASSERT_GT(allocations.load(), a0) << "the counting operator new is not in use";
  }
  const long before = allocations.load();
  const IntegrationStatus st = integrator.integrate(c.p.data(), c.x0.data(), c.input, c.times, x.data(), s.data());
  const long during = allocations.load() - before;
  ASSERT_TRUE(st.ok) << st.message;
  EXPECT_GT(st.steps, 20);
  EXPECT_EQ(during, 0) << "operator new called in " << st.steps << " steps";
}

TEST(Dopri5, AgreesWithATighterCvodesOnStatesAndSensitivities) {
  const Case c = robot();
  const int n = 4, q = 5, K = static_cast<int>(c.times.size());
  for (const double rtol : {1e-6, 1e-9}) {
    CvodesOptions o;
    o.dopri5 = true;
    o.rtol = rtol;
    o.atol = rtol * 1e-2;
    Dopri5SensitivityIntegrator dopri(c.model, c.sens, o);
    CvodesOptions tight;
    tight.rtol = 1e-12;
    tight.atol = 1e-14;
    CvodesSensitivityIntegrator cvodes(c.model, c.sens, tight);
    std::vector<double> x(K * n), s(K * n * q), xr(K * n), sr(K * n * q);
    const IntegrationStatus a = dopri.integrate(c.p.data(), c.x0.data(), c.input, c.times, x.data(), s.data());
    ASSERT_TRUE(a.ok) << a.message;
    ASSERT_TRUE(cvodes.integrate(c.p.data(), c.x0.data(), c.input, c.times, xr.data(), sr.data()).ok);
    double ex = 0.0, es = 0.0, sx = 0.0, ss = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i)
      ex = std::max(ex, std::abs(x[i] - xr[i])), sx = std::max(sx, std::abs(xr[i]));
    for (std::size_t i = 0; i < s.size(); ++i)
      es = std::max(es, std::abs(s[i] - sr[i])), ss = std::max(ss, std::abs(sr[i]));
    // The global error of an error-per-step controller: within a hundred tolerances.
    EXPECT_LT(ex, 100 * rtol * sx) << "rtol " << rtol << ", " << a.steps << " steps";
    EXPECT_LT(es, 100 * rtol * ss) << "rtol " << rtol << ": the sensitivities' error is controlled too";
  }
}

TEST(Dopri5, ANonFiniteModelIsAStatusNotACrash) {
  const Case c = robot();
  CvodesOptions o;
  o.dopri5 = true;
  Dopri5SensitivityIntegrator integrator(c.model, c.sens, o);
  std::vector<double> p = c.p, x(c.times.size() * 4), s(c.times.size() * 20);
  p[0] = p[1] = -4.0;  // m_k + m_l = -8: a mass that vanishes along the motion
  p[2] = std::nan("");
  const IntegrationStatus st = integrator.integrate(p.data(), c.x0.data(), c.input, c.times, x.data(), s.data());
  EXPECT_FALSE(st.ok);
  EXPECT_FALSE(st.message.empty());
}

}  // namespace
}  // namespace attain
