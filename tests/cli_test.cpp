// The CLI as a user meets it: exit codes and messages for good and bad input.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <string>

namespace {

struct CliRun {
  int status;
  std::string output;  // stdout and stderr together
};

CliRun run(const std::string& args) {
  const std::string cmd = std::string(ATTAIN_BINARY) + " " + args + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), buf.size(), pipe) != nullptr) out += buf.data();
  const int status = pclose(pipe);
  return {WEXITSTATUS(status), out};
}

TEST(Cli, ModelsListsEveryBuiltinModel) {
  const CliRun r = run("models");
  EXPECT_EQ(r.status, 0);
  for (const char* name : {"cylindrical_robot", "two_link_arm", "budworm", "double_integrator",
                           "harmonic_oscillator"})
    EXPECT_NE(r.output.find(name), std::string::npos) << name;
  EXPECT_NE(r.output.find("-15 ≤ F ≤ 15"), std::string::npos);
}

TEST(Cli, SimulateWritesTheTrajectory) {
  const CliRun r = run("simulate double_integrator --tau 2 --intervals 2 --control -1 -o -");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("t,x1,x2,u"), std::string::npos);
  EXPECT_NE(r.output.find("x(tau) = [-1, -2]"), std::string::npos) << r.output;
}

TEST(Cli, BadInputIsAClearErrorWithExitCode2) {
  struct Case {
    const char* args;
    const char* message;
  };
  for (const Case& c : {
           Case{"simulate no_such_model", "unknown model 'no_such_model'"},
           Case{"simulate double_integrator --tau 0", "tau = 0 must be positive"},
           Case{"simulate double_integrator --intervals 0", "intervals = 0 must be at least 1"},
           Case{"simulate double_integrator --x0 1,2,3", "--x0 has 3 values"},
           Case{"simulate double_integrator --control 1,2", "--control has 2 values"},
           Case{"simulate harmonic_oscillator --param omega=abc", "'abc' is not a number"},
           Case{"simulate harmonic_oscillator --param speed=1", "no parameter 'speed'"},
           Case{"models no_such_model", "unknown model"},
       }) {
    const CliRun r = run(c.args);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.message), std::string::npos) << c.args << "\n" << r.output;
  }
}

TEST(Cli, UnknownCommandOrOptionFollowsCliConventions) {
  CliRun r = run("frobnicate");
  EXPECT_NE(r.status, 0);
  r = run("simulate double_integrator --no-such-option");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("--no-such-option"), std::string::npos);
}

}  // namespace
