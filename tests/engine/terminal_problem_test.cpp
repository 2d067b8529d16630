// Bad input to the terminal problem: each error names the offending field and value.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "engine/errors.hpp"
#include "engine/problems/terminal_problem.hpp"
#include "models/registry.hpp"

namespace attain {
namespace {

TerminalProblemData robot() {
  TerminalProblemData d;
  d.model = ModelRegistry::builtin().create("cylindrical_robot");
  d.x0 = {0.15, 0, 0, 0};
  d.target = {0.15, 0, 1.5707963, 0};
  d.grid = {1.2, 100, 1};
  return d;
}

void expect_input_error(const TerminalProblemData& d, const std::string& fragment) {
  try {
    TerminalProblem p(d);
    FAIL() << "accepted input that should mention '" << fragment << "'";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << "message: " << e.what();
  }
}

TEST(TerminalProblemInput, AcceptsAGoodProblemAndFillsDefaults) {
  TerminalProblem p(robot());
  EXPECT_EQ(p.num_variables(), 200);
  EXPECT_EQ(p.data().weights, (std::vector<double>{1, 1, 1, 1}));
  EXPECT_EQ(p.lower_bounds()[1], -5.0);
  EXPECT_EQ(p.upper_bounds()[0], 15.0);
}

TEST(TerminalProblemInput, RejectsWrongLengths) {
  auto d = robot();
  d.x0 = {0.15, 0, 0};
  expect_input_error(d, "problem.x0: has 3 values");
  d = robot();
  d.target.push_back(1.0);
  expect_input_error(d, "problem.target: has 5 values");
  d = robot();
  d.lower = {-1.0};
  expect_input_error(d, "controls.lower: has 1 values");
  d = robot();
  d.parameters = {1.0};
  expect_input_error(d, "parameters: has 1 values");
}

TEST(TerminalProblemInput, RejectsNonPositiveOrNonFiniteFinalTime) {
  auto d = robot();
  d.grid.tau = 0.0;
  expect_input_error(d, "tau = 0");
  d.grid.tau = -1.0;
  expect_input_error(d, "tau = -1");
  d.grid.tau = std::nan("");
  expect_input_error(d, "tau = nan");
}

TEST(TerminalProblemInput, RejectsTooFewIntervals) {
  auto d = robot();
  d.grid.intervals = 0;
  expect_input_error(d, "controls.intervals: 0 must be at least 1");
  d = robot();
  d.grid.steps_per_interval = 0;
  expect_input_error(d, "controls.steps_per_interval: 0 must be at least 1");
}

TEST(TerminalProblemInput, RejectsInvertedBounds) {
  auto d = robot();
  d.lower = {-15, 6};
  d.upper = {15, 5};
  expect_input_error(d, "controls.lower: control 'T' has lower bound 6 above its upper bound 5");
}

TEST(TerminalProblemInput, RejectsNonFiniteValues) {
  auto d = robot();
  d.x0[2] = std::numeric_limits<double>::infinity();
  expect_input_error(d, "problem.x0[2]: inf is not a finite number");
  d = robot();
  d.weights = {1, 1, -1, 1};
  expect_input_error(d, "problem.weights[2]: -1: weights must not be negative");
}

}  // namespace
}  // namespace attain
