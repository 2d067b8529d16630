// Observables from expressions (models/inline/observables.hpp): their values against the
// same arithmetic written out, their gradients in x, p and q against central differences,
// and the errors of bad ones located in the spec.
#include <gtest/gtest.h>

#include <cmath>

#include "models/inline/expression.hpp"
#include "models/inline/observables.hpp"
#include "models/registry.hpp"
#include "support/finite_difference.hpp"

namespace attain {
namespace {

using inline_model::ObservableDefinition;

ObservableDefinition observable(const std::string& name, const std::string& formula) {
  ObservableDefinition d;
  d.output.name = name;
  d.formula.expression = formula;
  d.formula.line = 7;
  d.formula.column = 10;
  return d;
}

std::vector<Parameter> own_parameters() {
  Parameter scale, offset;
  scale.name = "scale";
  scale.default_value = 0.8;
  offset.name = "offset";
  offset.default_value = 0.1;
  return {scale, offset};
}

// The budworm's states (B, E, S) and parameters (a, b, c, d, alpha, beta, gamma, delta).
ModelInfo budworm() { return ModelRegistry::builtin().create("budworm")->info(); }

TEST(ExpressionObservables, ValuesAreTheArithmeticWrittenOut) {
  const ObservationPtr h = inline_model::make_expression_observation(
      {observable("larvae", "B / S"), observable("greenness", "scale*E + offset"),
       observable("every_function",
                  "sin(E) + cos(E) + tan(E) + asin(E) + acos(E) + atan(E) + exp(E) + log(B) + "
                  "sqrt(S) + abs(-E) + tanh(E) + sinh(E) + cosh(E) + pow(B, 0.3) + "
                  "atan2(E, scale) + min(E, offset) + max(E, offset) + E^3 + E^0 + B^-0.5 - -t"),
       observable("time_and_rate", "exp(-gamma*t) * S / delta")},
      budworm(), own_parameters(), "spec.toml");
  ASSERT_EQ(h->num_outputs(), 4);
  ASSERT_EQ(h->num_parameters(), 2);
  EXPECT_EQ(h->output_index("greenness"), 1);
  EXPECT_EQ(h->parameter_index("offset"), 1);
  const std::vector<double> x = {9000.0, 0.3, 2500.0};
  std::vector<double> p = budworm().default_parameters();
  const std::vector<double> q = {0.8, 0.1};
  const double t = 1.7, B = x[0], E = x[1], S = x[2];
  EXPECT_DOUBLE_EQ(h->evaluate(0, t, x.data(), p.data(), q.data(), nullptr, nullptr, nullptr), B / S);
  EXPECT_DOUBLE_EQ(h->evaluate(1, t, x.data(), p.data(), q.data(), nullptr, nullptr, nullptr), 0.8 * E + 0.1);
  const double every = std::sin(E) + std::cos(E) + std::tan(E) + std::asin(E) + std::acos(E) + std::atan(E) +
                       std::exp(E) + std::log(B) + std::sqrt(S) + std::abs(-E) + std::tanh(E) + std::sinh(E) +
                       std::cosh(E) + std::pow(B, 0.3) + std::atan2(E, 0.8) + std::min(E, 0.1) + std::max(E, 0.1) +
                       E * E * E + 1.0 + std::pow(B, -0.5) + t;
  EXPECT_NEAR(h->evaluate(2, t, x.data(), p.data(), q.data(), nullptr, nullptr, nullptr), every, 1e-13 * every);
  const double gamma = p[6], delta = p[7];
  EXPECT_DOUBLE_EQ(h->evaluate(3, t, x.data(), p.data(), q.data(), nullptr, nullptr, nullptr),
                   std::exp(-gamma * t) * S / delta);
}

// ∂h/∂x, ∂h/∂p and ∂h/∂q of every observable against central differences of h.
TEST(ExpressionObservables, GradientsAgreeWithCentralDifferences) {
  const ModelInfo info = budworm();
  const ObservationPtr h = inline_model::make_expression_observation(
      {observable("larvae", "B / S"), observable("greenness", "scale*E + offset"),
       observable("nonlinear",
                  "sin(E)*cos(scale) + tan(E/2) + asin(E) - acos(E) + atan(offset*E) + exp(E*beta) + "
                  "log(B)*sqrt(S) + abs(offset - E) + tanh(E) + sinh(E) * cosh(E) + pow(B, scale/4) + "
                  "pow(a, E) + atan2(E, scale) + min(E, offset*4) + max(E*E, offset) + E^3 + B^-0.5"),
       observable("time_and_rate", "exp(-gamma*t) * S / delta + a*t^2")},
      info, own_parameters(), "spec.toml");
  const int n = 3, np = info.num_parameters(), nq = 2;
  const std::vector<double> x = {9000.0, 0.3, 2500.0};
  const std::vector<double> p = info.default_parameters();
  const std::vector<double> q = {0.8, 0.1};
  const double t = 1.7;
  for (int o = 0; o < h->num_outputs(); ++o) {
    SCOPED_TRACE(h->outputs()[o].name);
    std::vector<double> hx(n), hp(np), hq(nq);
    const double y = h->evaluate(o, t, x.data(), p.data(), q.data(), hx.data(), hp.data(), hq.data());
    EXPECT_EQ(y, h->evaluate(o, t, x.data(), p.data(), q.data(), nullptr, nullptr, nullptr));
    // All inputs as one vector (x, p, q), differentiated at once.
    std::vector<double> all = x;
    all.insert(all.end(), p.begin(), p.end());
    all.insert(all.end(), q.begin(), q.end());
    const auto f = [&](const std::vector<double>& v) {
      return h->evaluate(o, t, v.data(), v.data() + n, v.data() + n + np, nullptr, nullptr, nullptr);
    };
    const std::vector<double> fd = testing::central_gradient(f, all);
    std::vector<double> ad = hx;
    ad.insert(ad.end(), hp.begin(), hp.end());
    ad.insert(ad.end(), hq.begin(), hq.end());
    for (std::size_t i = 0; i < ad.size(); ++i)
      EXPECT_NEAR(ad[i], fd[i], 1e-6 * std::max(1.0, std::abs(fd[i])) + 1e-9) << "input " << i;
  }
}

// SBML's functions (log10, the inverse hyperbolics, floor, ceil) and its conditions:
// piecewise picks the first condition that holds, with that branch's derivatives; a
// condition is a number of no derivative.
TEST(ExpressionObservables, PiecewiseAndConditions) {
  const ModelInfo info = budworm();
  const ObservationPtr h = inline_model::make_expression_observation(
      {observable("pieces", "piecewise(E^2, lt(E, offset), scale*E, and(ge(E, offset), not(gt(B, S))), exp(E))"),
       observable("no_otherwise", "piecewise(E, eq(t, 1.7))"),
       observable("logic", "or(ne(E, E), xor(lt(E, 1), lt(E, 2), lt(E, 3))) + le(B, S)*2 + E*gt(S, B)"),
       observable("functions", "log10(B) + asinh(E) + acosh(1 + E) + atanh(E) + floor(S / 1000) + ceil(E)")},
      info, own_parameters(), "spec.toml");
  const std::vector<double> p = info.default_parameters();
  const std::vector<double> q = {0.8, 0.1};
  const auto at = [&](int o, double B, double E, double S, double t = 1.7) {
    const double x[] = {B, E, S};
    return h->evaluate(o, t, x, p.data(), q.data(), nullptr, nullptr, nullptr);
  };
  EXPECT_DOUBLE_EQ(at(0, 9000, 0.05, 2500), 0.05 * 0.05);   // E < offset
  EXPECT_DOUBLE_EQ(at(0, 2000, 0.3, 2500), 0.8 * 0.3);      // E >= offset and B <= S
  EXPECT_DOUBLE_EQ(at(0, 9000, 0.3, 2500), std::exp(0.3));  // otherwise
  EXPECT_DOUBLE_EQ(at(1, 9000, 0.3, 2500), 0.3);
  EXPECT_TRUE(std::isnan(at(1, 9000, 0.3, 2500, 2.0)));  // no condition holds, no otherwise
  // xor of three true conditions is true; B > S: le is 0 and gt(S, B) 0.
  EXPECT_DOUBLE_EQ(at(2, 9000, 0.3, 2500), 1.0);
  EXPECT_DOUBLE_EQ(at(2, 2000, 1.5, 2500), 0.0 + 2.0 + 1.5);  // xor of false, true, true: false
  EXPECT_NEAR(at(3, 9000, 0.3, 2500),
              std::log10(9000.0) + std::asinh(0.3) + std::acosh(1.3) + std::atanh(0.3) + 2.0 + 1.0, 1e-14);
  // Gradients of every branch against central differences, away from the switches.
  const int n = 3, np = info.num_parameters();
  for (const std::vector<double>& x : {std::vector<double>{9000, 0.05, 2500}, std::vector<double>{2000, 0.3, 2500},
                                       std::vector<double>{9000, 0.3, 2500}}) {
    for (int o = 0; o < h->num_outputs(); ++o) {
      std::vector<double> hx(n), hp(np), hq(2);
      (void)h->evaluate(o, 1.7, x.data(), p.data(), q.data(), hx.data(), hp.data(), hq.data());
      std::vector<double> all = x;
      all.insert(all.end(), q.begin(), q.end());
      const auto f = [&](const std::vector<double>& v) {
        return h->evaluate(o, 1.7, v.data(), p.data(), v.data() + n, nullptr, nullptr, nullptr);
      };
      const std::vector<double> fd = testing::central_gradient(f, all);
      std::vector<double> ad = hx;
      ad.insert(ad.end(), hq.begin(), hq.end());
      for (std::size_t i = 0; i < ad.size(); ++i)
        EXPECT_NEAR(ad[i], fd[i], 1e-6 * std::max(1.0, std::abs(fd[i])) + 1e-9) << "output " << o << " input " << i;
    }
  }
}

TEST(ExpressionObservables, BadExpressionsAndNamesAreRefusedWhereTheSpecWritesThem) {
  try {
    (void)inline_model::make_expression_observation({observable("larvae", "B / Sx")}, budworm(), own_parameters(),
                                                    "spec.toml");
    ADD_FAILURE() << "accepted an unknown name";
  } catch (const inline_model::InlineModelError& e) {
    // Column 4 of the expression, which starts at column 10 of line 7: 1-based column 15.
    EXPECT_NE(std::string(e.what()).find("spec.toml:7:15: observable 'larvae': unknown name 'Sx'"), std::string::npos)
        << e.what();
    EXPECT_EQ(e.line(), 7);
  }
  std::vector<Parameter> clash = own_parameters();
  clash[0].name = "beta";  // a model parameter's name
  EXPECT_THROW((void)inline_model::make_expression_observation({observable("y", "E")}, budworm(), clash, "spec.toml"),
               inline_model::DeclarationError);
  EXPECT_THROW((void)inline_model::make_expression_observation({observable("y", "E"), observable("y", "B")}, budworm(),
                                                               {}, "spec.toml"),
               inline_model::DeclarationError);
}

}  // namespace
}  // namespace attain
