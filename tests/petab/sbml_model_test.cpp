// SBML into an inline model: tests/petab/sbml_features.xml (every feature attain reads)
// compiled, its right-hand side against the same equations written here by hand, its
// Jacobians against central differences (models/model_check), its initial values; and
// what is refused, named.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "engine/errors.hpp"
#include "io/models/model_builder.hpp"
#include "io/petab/petab_simulate.hpp"
#include "io/petab/sbml_model.hpp"
#include "models/inline/observables.hpp"
#include "models/model_check.hpp"
#include "models/registry.hpp"

namespace attain::petab {
namespace {

const std::string kFeatures = std::string(ATTAIN_SOURCE_DIR) + "/tests/petab/sbml_features.xml";

ModelPtr compile(const SbmlModel& sbml) {
  ModelRegistry registry;
  registry.set_loader(model_build::loader());
  return registry.build_inline(inline_model::generate_model_source(sbml.model), sbml.model.name);
}

TEST(SbmlModel, ReadsEveryFeatureWithKeywordIdsRenamed) {
  const SbmlModel sbml = read_sbml(kFeatures);
  // total has an assignment rule: no state; clock has a rate rule: a state.
  EXPECT_EQ(sbml.state_ids, (std::vector<std::string>{"A", "B", "C", "D", "clock"}));
  // k3 is a constant given by an initial assignment: its expression, not a parameter.
  EXPECT_EQ(sbml.parameter_ids, (std::vector<std::string>{"default", "small", "k1", "case"}));
  // "default" and "case" are C++ keywords.
  EXPECT_EQ(sbml.model.parameters[0].name, "default_");
  EXPECT_EQ(sbml.model.parameters[3].name, "case_");
  EXPECT_EQ(sbml.kind.at("total"), EntityKind::kAssignment);
  EXPECT_EQ(sbml.kind.at("k3"), EntityKind::kAssignment);
  EXPECT_EQ(sbml.model.stiffness, Stiffness::kStiff);
}

TEST(SbmlModel, RightHandSideIsTheHandWrittenOne) {
  const SbmlModel sbml = read_sbml(kFeatures);
  const ModelPtr model = compile(sbml);
  ASSERT_EQ(model->num_states(), 5);
  ASSERT_EQ(model->num_parameters(), 4);
  const double p[] = {2.0, 0.5, 0.7, 0.2};  // default, small, k1, case
  const double size = p[0], k1 = p[2], kcase = p[3], k3 = 2 * k1;
  for (const double t : {1.0, 7.0}) {
    for (const double a : {1.5, 0.4}) {
      const double x[] = {a, 0.25, 1.5, 2.9, t};
      double dx[5];
      model.dynamics()->rhs(t, x, nullptr, p, dx);
      const double A = x[0], B = x[1], C = x[2], D = x[3];
      const double v1 = size * k1 * C * (A / (kcase + A));
      // The local k1 = 0.3 shadows the global one.
      const double piece = t < 5 ? 1.0 : (A >= 1 && !(B > 10)) ? 3.0 : std::exp(-A);
      const double v2 = 0.3 * B * piece;
      const double expected[] = {(-2 * v1 + v2) / size, v1 - v2, 0.0,
                                 -k3 * D + std::log(1 + (A + D)) / std::log(2.0) + std::pow(1 + B, 1.0 / 3.0), 1.0};
      for (int i = 0; i < 5; ++i)
        EXPECT_NEAR(dx[i], expected[i], 1e-14 * (1 + std::fabs(expected[i]))) << "state " << i << " t " << t;
    }
  }
}

TEST(SbmlModel, JacobiansAgreeWithCentralDifferences) {
  const ModelPtr model = compile(read_sbml(kFeatures));
  const ModelCheckReport report = check_model(model, 20, 3);
  for (const DerivativeCheck& c : report.checks)
    EXPECT_TRUE(c.passed) << c.what << ": error " << c.max_error << " > " << c.max_allowed << " " << c.note;
  EXPECT_TRUE(report.passed());
}

TEST(SbmlModel, InitialValuesFollowAmountsConcentrationsAndAssignments) {
  const SbmlModel sbml = read_sbml(kFeatures);
  const ModelPtr model = compile(sbml);
  std::vector<inline_model::ObservableDefinition> definitions;
  for (std::size_t i = 0; i < sbml.state_ids.size(); ++i)
    definitions.push_back({{"x0_" + sbml.state_ids[i], "", ""}, sbml.initial_values[i]});
  const ObservationPtr initial = inline_model::make_expression_observation(definitions, model->info(), {}, "test");
  const double x[5] = {};
  for (const double size : {2.0, 4.0}) {
    const double p[] = {size, 0.5, 0.7, 0.2};
    const auto at = [&](int i) { return initial->evaluate(i, 0.0, x, p, nullptr, nullptr, nullptr, nullptr); };
    EXPECT_DOUBLE_EQ(at(0), 1.5);         // a concentration
    EXPECT_DOUBLE_EQ(at(1), 0.25);        // an amount, kept as one (hasOnlySubstanceUnits)
    EXPECT_DOUBLE_EQ(at(2), 3.0 / size);  // an amount of a species in concentration
    EXPECT_DOUBLE_EQ(at(3), 1.5 + 1.4);   // D = A + k3, k3 = 2 k1
    EXPECT_DOUBLE_EQ(at(4), 0.0);
  }
}

// The features model switches at t = 5 (its piecewise's lt(t, 5)): where CVODES restarts.
TEST(SbmlModel, SwitchTimesAreTheConditionsOnTime) {
  const SbmlModel sbml = read_sbml(kFeatures);
  const std::vector<double> p = {2.0, 0.5, 0.7, 0.2};
  EXPECT_EQ(switch_times(sbml, p), (std::vector<double>{5.0}));
  EXPECT_EQ(switch_input(sbml, p).breakpoints(), (std::vector<double>{5.0}));
}

// A model made of `body` (listOf... elements) written to a temporary file.
std::string model_file(const std::string& name, const std::string& body) {
  const std::string path = (std::filesystem::temp_directory_path() / ("attain_sbml_" + name + ".xml")).string();
  std::ofstream(path) << R"(<?xml version="1.0" encoding="UTF-8"?>
<sbml xmlns="http://www.sbml.org/sbml/level3/version1/core" level="3" version="1"><model id="m">
<listOfCompartments><compartment id="c" size="1" constant="true"/></listOfCompartments>
<listOfSpecies><species id="S" compartment="c" initialConcentration="1" hasOnlySubstanceUnits="false"
 boundaryCondition="false" constant="false"/></listOfSpecies>
<listOfParameters><parameter id="k" value="1" constant="true"/></listOfParameters>)"
                      << body << "</model></sbml>\n";
  return path;
}

std::string refusal(const std::string& name, const std::string& body) {
  const std::string path = model_file(name, body);
  try {
    (void)read_sbml(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(accepted)";
}

const char* kMath = R"(<math xmlns="http://www.w3.org/1998/Math/MathML">)";

TEST(SbmlModel, RefusesWhatItCannotSayNamingTheElement) {
  EXPECT_NE(
      refusal(
          "event",
          std::string(
              R"(<listOfEvents><event id="dose" useValuesFromTriggerTime="true"><trigger initialValue="true" persistent="true">)") +
              kMath +
              R"(<apply><gt/><csymbol encoding="text" definitionURL="http://www.sbml.org/sbml/symbols/time"> t </csymbol><cn> 1 </cn></apply></math></trigger>
<listOfEventAssignments><eventAssignment variable="S">)" +
              kMath + R"(<cn> 2 </cn></math></eventAssignment></listOfEventAssignments></event></listOfEvents>)")
          .find("event 'dose' is not supported"),
      std::string::npos);
  EXPECT_NE(
      refusal("algebraic", std::string("<listOfRules><algebraicRule>") + kMath +
                               "<apply><minus/><ci> S </ci><ci> k </ci></apply></math></algebraicRule></listOfRules>")
          .find("algebraic rule 'S - k' (the model's rule 1) is not supported"),
      std::string::npos);
  const std::string delay = refusal(
      "delay",
      std::string(
          R"(<listOfReactions><reaction id="late" reversible="false" fast="false"><listOfReactants><speciesReference species="S" stoichiometry="1" constant="true"/></listOfReactants><kineticLaw>)") +
          kMath +
          R"(<apply><csymbol encoding="text" definitionURL="http://www.sbml.org/sbml/symbols/delay"> delay </csymbol><ci> S </ci><cn> 1 </cn></apply></math></kineticLaw></reaction></listOfReactions>)");
  EXPECT_NE(delay.find("kinetic law of reaction 'late'"), std::string::npos) << delay;
  EXPECT_NE(delay.find("delay"), std::string::npos) << delay;
  const std::string unknown = refusal(
      "unknown",
      std::string(
          R"(<listOfReactions><reaction id="r" reversible="false" fast="false"><listOfReactants><speciesReference species="S" stoichiometry="1" constant="true"/></listOfReactants><kineticLaw>)") +
          kMath +
          R"(<apply><times/><ci> kk </ci><ci> S </ci></apply></math></kineticLaw></reaction></listOfReactions>)");
  EXPECT_NE(unknown.find("kinetic law of reaction 'r': unknown id 'kk'"), std::string::npos) << unknown;
  EXPECT_NE(
      refusal(
          "fast",
          R"(<listOfReactions><reaction id="quick" reversible="false" fast="true"><kineticLaw><math xmlns="http://www.w3.org/1998/Math/MathML"><ci> k </ci></math></kineticLaw></reaction></listOfReactions>)")
          .find("fast reaction 'quick' is not supported"),
      std::string::npos);
  const std::string cycle =
      refusal("cycle", std::string("<listOfRules><assignmentRule variable=\"k\">") + kMath +
                           "<apply><plus/><ci> k </ci><cn> 1 </cn></apply></math></assignmentRule></listOfRules>");
  EXPECT_NE(cycle.find("depend on themselves"), std::string::npos) << cycle;
}

TEST(SbmlModel, UnreadableFilesNameLibsbmlsError) {
  const std::string path = (std::filesystem::temp_directory_path() / "attain_sbml_broken.xml").string();
  std::ofstream(path) << "<sbml><model id=\"m\"></sbml>";
  try {
    (void)read_sbml(path);
    FAIL() << "a broken file was read";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(path + ":", 0), 0u) << e.what();
  }
}

TEST(SbmlFormula, PetabFormulasBecomeInlineExpressions) {
  const NameResolver resolve = [](const std::string& id) -> std::string {
    if (id == "A" || id == "scale" || id == "offset") return id;
    if (id == "total") return "(A + 1)";
    throw InputError("unknown id '" + id + "'");
  };
  EXPECT_EQ(formula_to_expression("scale * A + offset", resolve), "((((scale) * (A))) + (offset))");
  // log is natural in PEtab (sympy's); an assignment rule's id is its expression.
  EXPECT_EQ(formula_to_expression("log(total)", resolve), "log((A + 1))");
  EXPECT_EQ(formula_to_expression("A^2", resolve), "((A) ^ 2)");
  EXPECT_EQ(formula_to_expression("piecewise(1, time < 5, 0)", resolve), "piecewise(1, lt(t, 5), 0)");
  EXPECT_THROW((void)formula_to_expression("A +* 2", resolve), InputError);
  try {
    (void)formula_to_expression("2 * nobody", resolve);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown id 'nobody'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace attain::petab
