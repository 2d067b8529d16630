// Parameter sweeps through the CLI as a user meets them: the shipped double-
// integrator grid against its closed form, `attain show`, every way `attain
// policy` recalls a policy (and what its control does when simulated), and the bad
// inputs, each a clear error with exit code 2 and nothing written.
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "support/cli_run.hpp"

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

using attain::test::CliRun;
CliRun run(const std::string& args, bool with_stderr = true) { return attain::test::run_attain(args, with_stderr); }
std::string temp_path(const std::string& name) { return attain::test::temp_path("attain_psweep", name); }

double minimum_time(double a, double b) {  // the double integrator to rest at 0 (see parameter_sweep_test.cpp)
  const double s = a + 0.5 * b * std::abs(b);
  if (s > 0.0) return b + 2.0 * std::sqrt(a + 0.5 * b * b);
  if (s < 0.0) return -b + 2.0 * std::sqrt(-a + 0.5 * b * b);
  return std::abs(b);
}

// The shipped grid, run once for the tests below.
class ShippedGrid : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    out_ = temp_path("di_grid.h5");
    fs::remove(out_);
    sweep_ = run("sweep " + std::string(ATTAIN_SOURCE_DIR) + "/specs/double_integrator_x0_grid.toml -o " + out_ +
                 " --threads 2");
  }
  static void TearDownTestSuite() { fs::remove(out_); }
  static json policy(const std::string& args) {
    const CliRun r = run("policy " + out_ + " " + args + " --json", false);
    EXPECT_EQ(r.status, 0) << args << "\n" << r.output;
    return json::parse(r.output);
  }
  static std::string out_;
  static CliRun sweep_;
};
std::string ShippedGrid::out_;
CliRun ShippedGrid::sweep_;

TEST_F(ShippedGrid, EveryGridPointMatchesTheClosedForm) {
  ASSERT_EQ(sweep_.status, 0) << sweep_.output;
  EXPECT_NE(sweep_.output.find("(20 grid points): the target is reached at 20"), std::string::npos) << sweep_.output;
  EXPECT_NE(sweep_.output.find("the switching structure changes between x0.x1 = 0.5, x0.x2 = -1 (u +)"),
            std::string::npos)
      << sweep_.output;
  const CliRun shown = run("show " + out_ + " --json", false);
  ASSERT_EQ(shown.status, 0) << shown.output;
  const json j = json::parse(shown.output);
  EXPECT_EQ(j["kind"], "parameter_sweep");
  ASSERT_EQ(j["points"].size(), 20u);
  const double tol = 1e-4, N = 200;  // refine_to, intervals
  for (const json& p : j["points"]) {
    const double a = p["values"][0], b = p["values"][1];
    const double exact = minimum_time(a, b);
    ASSERT_TRUE(p["reached"].get<bool>()) << p.dump();
    EXPECT_NEAR(p["tau_star"].get<double>(), exact, tol + 2.0 * exact / N) << p.dump();
  }
  EXPECT_EQ(j["structure_changes"].size(), 2u);
  const CliRun text = run("show " + out_);
  EXPECT_EQ(text.status, 0);
  EXPECT_NE(text.output.find("x0.x1        x0.x2        tau*"), std::string::npos) << text.output;
}

TEST_F(ShippedGrid, PolicyRecallsAGridPointAndItsControlReachesTheTarget) {
  const json r = policy("--at x0.x1=1 --at x0.x2=0 --csv " + temp_path("p.csv"));
  EXPECT_EQ(r["method"], "grid point");
  EXPECT_NEAR(r["tau"].get<double>(), 2.0, 1e-3);
  EXPECT_TRUE(r["simulated"]["within_tolerance"].get<bool>()) << r.dump();
  // The CSV is what `attain simulate --controls` reads; simulated there it arrives too.
  const CliRun sim = run("simulate double_integrator --x0 1,0 --tau " + std::to_string(r["tau"].get<double>()) +
                         " -N 200 --controls " + temp_path("p.csv") + " -o -");
  ASSERT_EQ(sim.status, 0) << sim.output;
  const auto at = sim.output.find("x(tau) = [");
  ASSERT_NE(at, std::string::npos) << sim.output;
  const double x1 = std::stod(sim.output.substr(at + 10));
  EXPECT_LT(std::abs(x1), 1e-4) << sim.output.substr(at);
  fs::remove(temp_path("p.csv"));
}

TEST_F(ShippedGrid, PolicyInterpolatesWithinOneStructureAndSaysHowCloseItGets) {
  const json r = policy("--at x0.x1=1.2 --at x0.x2=0.25");
  EXPECT_EQ(r["method"], "interpolated");
  EXPECT_EQ(r["grid_points"].size(), 4u);
  double weights = 0.0;
  for (const json& g : r["grid_points"]) weights += g["weight"].get<double>();
  EXPECT_NEAR(weights, 1.0, 1e-12);
  EXPECT_EQ(r["controls"]["u"]["arcs"], "-+");
  // tau* interpolated: within the grid's second-order error of the exact value.
  EXPECT_NEAR(r["tau"].get<double>(), minimum_time(1.2, 0.25), 0.05);
  // The miss is reported, and far smaller than the nearest grid point's.
  const double miss = r["simulated"]["phi"];
  const json nearest = policy("--at x0.x1=1.2 --at x0.x2=0.25 --nearest");
  EXPECT_EQ(nearest["method"], "nearest");
  EXPECT_LT(miss, 0.1 * nearest["simulated"]["phi"].get<double>()) << r.dump() << nearest.dump();
  // Its control, as --csv writes it, stays within the bounds [-1, 1] (a mean of bound
  // values over an interval, whose round-off put it 2e-16 outside): simulate takes it
  // without a warning.
  const std::string csv = temp_path("interpolated.csv");
  policy("--at x0.x1=1.2 --at x0.x2=0.25 --csv " + csv);
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);  // the header
  int rows = 0;
  while (std::getline(in, line)) {
    const double u = std::stod(line);
    EXPECT_LE(std::abs(u), 1.0) << "row " << rows << ": " << line;
    ++rows;
  }
  EXPECT_EQ(rows, 200);
  const CliRun sim = run("simulate double_integrator --x0 1.2,0.25 --tau " + std::to_string(r["tau"].get<double>()) +
                         " -N 200 --controls " + csv + " -o /dev/null");
  EXPECT_EQ(sim.status, 0) << sim.output;
  EXPECT_EQ(sim.output.find("outside the model's bounds"), std::string::npos) << sim.output;
  fs::remove(csv);
}

TEST_F(ShippedGrid, PolicyRefusesToInterpolateAcrossAChangeOfStructureAndSaysWhere) {
  const json r = policy("--at x0.x1=0.7 --at x0.x2=-0.8");
  EXPECT_EQ(r["method"], "nearest");
  EXPECT_NE(r["note"].get<std::string>().find("the switching structure changes between x0.x1 = 0.5, x0.x2 = -1 (+)"),
            std::string::npos)
      << r.dump();
}

TEST_F(ShippedGrid, PolicyBadQueriesAreClearErrors) {
  struct Case {
    std::string args, message;
  };
  for (const Case& c : {
           Case{"--at x0.x1=3 --at x0.x2=0", "--at x0.x1: 3 is outside the grid [0.5, 2]; pass --extrapolate"},
           Case{"--at x0.x1=1", "no value for the axis 'x0.x2'"},
           Case{"--at m_l=1 --at x0.x2=0", "'m_l' is not an axis of this grid (its axes: x0.x1, x0.x2)"},
           Case{"--at x0.x1=abc --at x0.x2=0", "'abc' is not a number"},
           Case{"--at x0.x1=1 --at x0.x1=1", "is given twice"},
           Case{"--at x0.x1", "is not NAME=VALUE"},
       }) {
    const CliRun r = run("policy " + out_ + " " + c.args);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.message), std::string::npos) << c.args << "\n" << r.output;
  }
  // Extrapolation only when asked, and labelled.
  const json r = policy("--at x0.x1=2.2 --at x0.x2=0.25 --extrapolate");
  EXPECT_EQ(r["method"], "extrapolated");
  // A single sweep's file is not a policy table.
  const std::string single = temp_path("single.h5");
  ASSERT_EQ(run("sweep " + std::string(ATTAIN_SOURCE_DIR) + "/specs/double_integrator.toml -o " + single).status, 0);
  const CliRun s = run("policy " + single + " --at x0.x1=1");
  EXPECT_EQ(s.status, 2) << s.output;
  EXPECT_NE(s.output.find("is not a parameter sweep's results file"), std::string::npos) << s.output;
  fs::remove(single);
}

// Each bad [parameter_sweep]: exit 2, the key named with its line, nothing written.
TEST(ParameterSweepSpec, BadGridsAreClearErrorsAndNothingIsComputed) {
  const std::string head =
      "model = \"double_integrator\"\n[problem]\nx0 = [1.0, 0.0]\ntarget = [0.0, 0.0]\n"
      "[controls]\nintervals = 20\n[sweep]\ntau_min = 1\ntau_max = 3\npoints = 4\n[parameter_sweep]\n";
  struct Case {
    std::string section, message;
  };
  for (const Case& c : {
           Case{"speed = [1.0, 2.0]\n", ":12: [parameter_sweep] speed: unknown key"},
           Case{"[parameter_sweep.x0]\nx3 = [1.0]\n", ":13: [parameter_sweep.x0] x3: unknown key"},
           Case{"[parameter_sweep.x0]\nx1 = []\n", "x1: lists no values"},
           Case{"[parameter_sweep.x0]\nx1 = { from = 1.0, to = 1.0, points = 3 }\n", "the range from 1 to 1 is empty"},
           Case{"[parameter_sweep.x0]\nx1 = { from = 2.0, to = 1.0, points = 3 }\n", "runs backwards"},
           Case{"[parameter_sweep.x0]\nx1 = { from = -1.0, to = 1.0, points = 3, spacing = \"log\" }\n",
                "a log range must lie above zero; from = -1 to 1 passes through zero"},
           Case{"[parameter_sweep.x0]\nx1 = { from = 0.0, to = 1.0, points = 3, spacing = \"logarithmic\" }\n",
                "spacing"},
           Case{"[parameter_sweep.x0]\nx1 = [1.0, nan]\n", "x1"},
           Case{"[parameter_sweep.x0]\nx1 = [2.0, 1.0]\n", "[parameter_sweep.x0] x1: values must increase"},
           Case{"[parameter_sweep.x0]\nx1 = { from = 0.0, to = 1.0, points = 1 }\n", "must be at least 2"},
           Case{"[parameter_sweep.x0]\nx1 = { from = 0.0, to = 1.0, points = 1000000000 }\n",
                "is more than 10000000 values on one axis"},
           Case{"[parameter_sweep.x0]\nx1 = { from = 0.5, to = 1.0, points = 1001 }\n"
                "x2 = { from = 0.0, to = 1.0, points = 1001 }\n",
                "the grid has 1002001 points (more than 1000000), each a whole time sweep; pass --allow-large-grid"},
           Case{"", "sweeps nothing"},
       }) {
    const std::string spec = temp_path("bad.toml"), out = temp_path("bad.h5");
    std::ofstream(spec) << head << c.section;
    fs::remove(out);
    const CliRun r = run("sweep " + spec + " -o " + out);
    EXPECT_EQ(r.status, 2) << c.section << "\n" << r.output;
    EXPECT_NE(r.output.find(c.message), std::string::npos) << c.section << "\n" << r.output;
    EXPECT_FALSE(fs::exists(out)) << c.section;
    EXPECT_FALSE(fs::exists(out + ".partial")) << c.section;
    fs::remove(spec);
  }
  // The flag is for parameter sweeps only.
  const CliRun r = run("sweep " + std::string(ATTAIN_SOURCE_DIR) + "/specs/double_integrator.toml -o " +
                       temp_path("x.h5") + " --allow-large-grid");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("--allow-large-grid: is for a spec with [parameter_sweep]"), std::string::npos) << r.output;
}

}  // namespace
