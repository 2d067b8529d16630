// Every model: its right-hand side against values worked out by hand, and its AD
// Jacobians against central finite differences of the same function.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "engine/errors.hpp"
#include "models/registry.hpp"
#include "support/finite_difference.hpp"

namespace attain {
namespace {

std::vector<double> eval(const std::string& name, std::vector<double> x, std::vector<double> u,
                         std::vector<double> p = {}) {
  const ModelPtr m = ModelRegistry::builtin().create(name);
  if (p.empty()) p = m->info().default_parameters();
  std::vector<double> dx(m->num_states());
  m->rhs(0.0, x.data(), u.data(), p.data(), dx.data());
  return dx;
}

TEST(ModelValues, CylindricalRobotByHand) {
  // x = (.1, .2, .3, .5), u = (3, -1), thesis parameters:
  // r = d0 + x1 = .47; M = .28 + .09 + 3.7·.01 + 4.6·.47² = 1.42314
  // x2' = (3 + 3.7·.1·.25 + 4.6·.47·.25) / 8.3 = (3 + .0925 + .5405) / 8.3 = 3.633 / 8.3
  // x4' = (-1 - 2·3.7·.1·.2·.5 - 2·4.6·.47·.2·.5) / M = (-1 - .074 - .4324) / 1.42314
  const auto dx = eval("cylindrical_robot", {0.1, 0.2, 0.3, 0.5}, {3.0, -1.0});
  EXPECT_DOUBLE_EQ(dx[0], 0.2);
  EXPECT_NEAR(dx[1], 3.633 / 8.3, 1e-14);
  EXPECT_DOUBLE_EQ(dx[2], 0.5);
  EXPECT_NEAR(dx[3], -1.5064 / 1.42314, 1e-14);
}

TEST(ModelValues, TwoLinkArmByHand) {
  // M1 = .43 + .25²·6 = .805, M2 = 1.6 + .4²·21 = 4.96, M3 = .4(.125·15 + .25·6) = 1.35,
  // M4 = .815. At x = (.3, 1, .5, -2), u = (10, -3): x2 + x4 = -1,
  // a = 13 + 1.35 sin .5, b = -3 - 1.35 sin .5, det = .815·4.96 - 1.35² cos² .5.
  const double s = std::sin(0.5), c = std::cos(0.5);
  const double a = 13.0 + 1.35 * s, b = -3.0 - 1.35 * s;
  const double det = 0.815 * 4.96 - 1.35 * 1.35 * c * c;
  const auto dx = eval("two_link_arm", {0.3, 1.0, 0.5, -2.0}, {10.0, -3.0});
  EXPECT_DOUBLE_EQ(dx[0], 1.0);
  EXPECT_NEAR(dx[1], (0.815 * a - 1.35 * b * c) / det, 1e-13);
  EXPECT_NEAR(dx[1], 5.852467237565231, 1e-12);
  EXPECT_DOUBLE_EQ(dx[2], -2.0);
  EXPECT_NEAR(dx[3], ((4.96 + 1.35 * c) * b - (0.815 + 1.35 * c) * a) / det, 1e-13);
}

TEST(ModelValues, BudwormByHand) {
  // x = (1000, .5, 2000), u = .3:
  // x1' = .5·1000·(1 - 1000/(300·2000)) - 10.5·1e6/(100·4e6 + 1e6) - 300
  // x2' = .5·.5 - 1e-3·1000·.25/2000 = .25 - .000125
  // x3' = 2000·(1 - 2000/(3e4·.5)) = 2000·(13/15)
  const auto dx = eval("budworm", {1000.0, 0.5, 2000.0}, {0.3});
  EXPECT_NEAR(dx[0], 500.0 * (1.0 - 1.0 / 600.0) - 10.5e6 / 401e6 - 300.0, 1e-11);
  EXPECT_NEAR(dx[1], 0.249875, 1e-15);
  EXPECT_NEAR(dx[2], 2000.0 * 13.0 / 15.0, 1e-11);
}

TEST(ModelValues, TestModelsByHand) {
  auto dx = eval("double_integrator", {3.0, -2.0}, {0.5});
  EXPECT_EQ(dx, (std::vector<double>{-2.0, 0.5}));
  dx = eval("harmonic_oscillator", {3.0, -2.0}, {0.5}, {2.0});  // ω = 2
  EXPECT_EQ(dx, (std::vector<double>{-2.0, -4.0 * 3.0 + 0.5}));
}

class EveryModel : public ::testing::TestWithParam<std::string> {};

// A point near the model's example, with controls inside its bounds.
struct Point {
  std::vector<double> x, u, p;
  double t;
};
Point random_point(const Model& m, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const ModelInfo& info = m.info();
  Point pt;
  pt.t = 0.3;
  for (double v : info.example.x0) pt.x.push_back(v + (0.2 + 0.3 * unit(rng)) * (1.0 + 0.1 * std::abs(v)));
  for (const auto& c : info.controls) pt.u.push_back(c.lower + (0.1 + 0.8 * unit(rng)) * (c.upper - c.lower));
  for (const auto& q : info.parameters) pt.p.push_back(q.default_value * (0.9 + 0.2 * unit(rng)));
  return pt;
}

TEST_P(EveryModel, StateControlTimeJacobianMatchesFiniteDifferences) {
  const ModelPtr m = ModelRegistry::builtin().create(GetParam());
  const int n = m->num_states(), nu = m->num_controls();
  for (unsigned seed : {1u, 2u, 3u}) {
    Point pt = random_point(*m, seed);
    std::vector<double> dx(n), fx(n * n), fu(n * nu), ft(n), f0(n);
    m->rhs_jacobian(pt.t, pt.x.data(), pt.u.data(), pt.p.data(), dx.data(), fx.data(), fu.data(), ft.data());
    m->rhs(pt.t, pt.x.data(), pt.u.data(), pt.p.data(), f0.data());
    for (int i = 0; i < n; ++i) EXPECT_DOUBLE_EQ(dx[i], f0[i]);
    for (int i = 0; i < n; ++i) {
      auto fi_of_x = [&](const std::vector<double>& x) {
        std::vector<double> d(n);
        m->rhs(pt.t, x.data(), pt.u.data(), pt.p.data(), d.data());
        return d[i];
      };
      auto fi_of_u = [&](const std::vector<double>& u) {
        std::vector<double> d(n);
        m->rhs(pt.t, pt.x.data(), u.data(), pt.p.data(), d.data());
        return d[i];
      };
      const auto gx = testing::central_gradient(fi_of_x, pt.x);
      const auto gu = testing::central_gradient(fi_of_u, pt.u);
      std::vector<double> ax(n), au(nu);
      for (int j = 0; j < n; ++j) ax[j] = fx[i + n * j];
      for (int j = 0; j < nu; ++j) au[j] = fu[i + n * j];
      EXPECT_LT(testing::relative_error(ax, gx), 1e-7) << GetParam() << " row " << i << " f_x";
      EXPECT_LT(testing::relative_error(au, gu), 1e-7) << GetParam() << " row " << i << " f_u";
      // ∂f/∂t too: a model that declares kAutonomous but reads t would fail here.
      const auto gt = testing::central_gradient(
          [&](const std::vector<double>& t) {
            std::vector<double> d(n);
            m->rhs(t[0], pt.x.data(), pt.u.data(), pt.p.data(), d.data());
            return d[i];
          },
          {pt.t});
      EXPECT_NEAR(ft[i], gt[0], 1e-7 * (1.0 + std::abs(gt[0]))) << GetParam() << " row " << i << " f_t";
    }
  }
}

TEST_P(EveryModel, ParameterJacobianMatchesFiniteDifferences) {
  const ModelPtr m = ModelRegistry::builtin().create(GetParam());
  const int n = m->num_states(), np = m->num_parameters();
  for (unsigned seed : {4u, 5u}) {
    Point pt = random_point(*m, seed);
    std::vector<double> dx(n), fx(n * n), fp(n * std::max(np, 1)), fx2(n * n), fu(n * m->num_controls()), ft(n);
    m->rhs_parameter_jacobian(pt.t, pt.x.data(), pt.u.data(), pt.p.data(), dx.data(), fx.data(), fp.data());
    m->rhs_jacobian(pt.t, pt.x.data(), pt.u.data(), pt.p.data(), dx.data(), fx2.data(), fu.data(), ft.data());
    for (int k = 0; k < n * n; ++k) EXPECT_NEAR(fx[k], fx2[k], 1e-12 * (1.0 + std::abs(fx2[k])));
    for (int i = 0; i < n && np > 0; ++i) {
      auto fi_of_p = [&](const std::vector<double>& p) {
        std::vector<double> d(n);
        m->rhs(pt.t, pt.x.data(), pt.u.data(), p.data(), d.data());
        return d[i];
      };
      const auto gp = testing::central_gradient(fi_of_p, pt.p);
      std::vector<double> ap(np);
      for (int k = 0; k < np; ++k) ap[k] = fp[i + n * k];
      EXPECT_LT(testing::relative_error(ap, gp), 1e-7) << GetParam() << " row " << i << " f_p";
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Registry, EveryModel, ::testing::ValuesIn(ModelRegistry::builtin().names()),
                         [](const auto& info) { return info.param; });

TEST(ModelRegistry, UnknownNameIsAnInputErrorListingTheKnownModels) {
  try {
    (void)ModelRegistry::builtin().create("cylindrical_robto");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'cylindrical_robto'"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("cylindrical_robot"), std::string::npos);
  }
}

TEST(ModelRegistry, AcceptsAModelAddedAtRunTime) {
  ModelRegistry r;
  r.add("copy", [] { return ModelRegistry::builtin().create("double_integrator"); });
  EXPECT_TRUE(r.contains("copy"));
  EXPECT_EQ(r.create("copy")->num_states(), 2);
  EXPECT_THROW(r.add("copy", [] { return ModelPtr{}; }), InternalError);
}

}  // namespace
}  // namespace attain
