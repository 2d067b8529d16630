// Models of one's own, through the CLI as a user meets them: a C++ file built
// with `attain build-model`, equations in a spec compiled through the cache, the
// derivative checks, and every way loading one can go wrong.
#include <gtest/gtest.h>

#include <H5Cpp.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/store/h5.hpp"

namespace attain {
#include "support/cli_run.hpp"

namespace {

namespace fs = std::filesystem;

using attain::test::CliRun;

// A folder of its own per test, with its own model cache.
class ModelPlugins : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("attain_plugins_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    setenv("ATTAIN_CACHE_DIR", (dir_ / "cache").c_str(), 1);
    unsetenv("ATTAIN_MODEL_PATH");
  }
  void TearDown() override { fs::remove_all(dir_); }

  static CliRun attain(const std::string& args) { return attain::test::run_attain(args); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(path(name)) << text;
    return path(name);
  }
  static std::string source(const std::string& rel) { return std::string(ATTAIN_SOURCE_DIR) + "/" + rel; }

  static double tau_star(const std::string& file) {
    H5::H5File f(file, H5F_ACC_RDONLY);
    double v = std::nan("");
    f.openGroup("/sweep").openAttribute("tau_star").read(H5::PredType::NATIVE_DOUBLE, &v);
    return v;
  }

  fs::path dir_;
};

// The inline double integrator: rest to rest over distance 1 with |u| <= 1 takes
// 2 (bang-bang, one switch at 1), the closed form the test compares with.
std::string inline_double_integrator(const std::string& second_rhs = "u", const std::string& name = "inline_di") {
  return "[model]\nname = \"" + name +
         "\"\nstates = [\"pos\", \"vel\"]\n"
         "controls = [{name = \"u\", lower = -1, upper = 1}]\n"
         "rhs = [\"vel\", \"" +
         second_rhs +
         "\"]\n"
         "[problem]\nx0 = [1.0, 0.0]\ntarget = [0.0, 0.0]\n[controls]\nintervals = 200\n"
         "[sweep]\ntau_min = 0.5\ntau_max = 3.0\npoints = 11\n";
}

TEST_F(ModelPlugins, ACppFileBuildsLoadsChecksAndSweeps) {
  const std::string lib = path("libpendulum.so");
  CliRun r = attain("build-model " + source("examples/pendulum.cpp") + " -o " + lib);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("model 'damped_pendulum'"), std::string::npos) << r.output;

  r = attain("models --models " + lib + " damped_pendulum");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("loaded from " + lib), std::string::npos) << r.output;

  r = attain("check-model damped_pendulum --models " + lib);
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("all derivatives agree"), std::string::npos) << r.output;

  // With gravity and damping off the pendulum is a double integrator: rest to rest
  // over 0.5 rad with |u| <= 1 takes 2·sqrt(0.5) (the spec names the library
  // relative to its own folder).
  std::string spec;
  {
    std::ifstream in(source("examples/pendulum_sweep.toml"));
    std::stringstream ss;
    ss << in.rdbuf();
    spec = ss.str();
  }
  spec.replace(spec.find("[problem]"), 9, "[parameters]\ng_over_l = 0.0\nc = 0.0\n[problem]");
  r = attain("sweep " + write("pendulum.toml", spec) + " -o " + path("p.h5"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NEAR(tau_star(path("p.h5")), 2.0 * std::sqrt(0.5), 2e-3) << r.output;

  // And an identification, with the library found on ATTAIN_MODEL_PATH: both
  // parameters from noise-free swings under a sine torque.
  setenv("ATTAIN_MODEL_PATH", dir_.c_str(), 1);
  r = attain("identify " +
             write("pendulum_id.toml",
                   "model = \"damped_pendulum\"\n[problem]\nx0 = [0.3, 0.0]\n"
                   "[input]\nkind = \"sines\"\noffset = [0.0]\namplitude = [0.5]\nfrequency = [0.7]\nphase = [0.0]\n"
                   "[data]\nt_end = 8.0\nsamples = 40\n[data.true_parameters]\ng_over_l = 2.0\nc = 0.3\n"
                   "[estimate]\nnames = [\"g_over_l\", \"c\"]\nlower = [0.1, 0.01]\nupper = [10.0, 2.0]\n"
                   "scale = [\"log\", \"log\"]\n[multistart]\nstarts = 8\n") +
             " -o " + path("pid.h5"));
  unsetenv("ATTAIN_MODEL_PATH");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("rank 2 of 2"), std::string::npos) << r.output;
  // The data are integrated more tightly than the fit (rtol 1e-12 against 1e-8):
  // the estimate is the truth to the fit's tolerance, not to round-off.
  const auto at = r.output.find("best estimate: g_over_l = ");
  ASSERT_NE(at, std::string::npos) << r.output;
  EXPECT_NEAR(std::stod(r.output.substr(at + 26)), 2.0, 1e-6) << r.output;
}

// No output may be a file the run reads: a model library (named by the spec, by
// --models or on ATTAIN_MODEL_PATH), a controls file, a model's source, the results
// file a policy is read from. Each is refused naming the option, the file unchanged.
TEST_F(ModelPlugins, NoOutputMayBeALibraryOrAnyOtherInputOfTheRun) {
  const std::string lib = path("libpendulum.so");
  ASSERT_EQ(attain("build-model " + source("examples/pendulum.cpp") + " -o " + lib).status, 0);
  const auto contents = [](const std::string& file) {
    std::ifstream in(file, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  // model = "libpendulum.so", beside the spec
  const std::string spec = write("pendulum.toml", contents(source("examples/pendulum_sweep.toml")));
  const std::string cpp = write("pendulum_copy.cpp", contents(source("examples/pendulum.cpp")));
  const std::string controls = write("u.csv", "u\n0.5\n");
  const std::string grid = path("grid.h5");
  ASSERT_EQ(attain("sweep " + source("specs/double_integrator_x0_grid.toml") + " -o " + grid).status, 0);
  const std::vector<std::string> inputs{lib, cpp, controls, grid};
  std::vector<std::string> before;
  for (const std::string& f : inputs) before.push_back(contents(f));
  struct Case {
    std::string args, option;
    bool on_path = false;
  };
  for (const Case& c : {
           Case{"sweep " + spec + " -o " + lib + " --overwrite", "-o"},
           Case{"simulate damped_pendulum --models " + lib + " -o " + lib, "-o"},
           Case{"simulate damped_pendulum --models " + lib + " -N 1 --controls " + controls + " -o " + controls, "-o"},
           Case{"build-model " + cpp + " -o " + cpp, "-o"},
           Case{"sweep " + source("specs/double_integrator.toml") + " -o " + lib + " --overwrite", "-o", true},
           Case{"policy " + grid + " --at x0.x1=1.0 --at x0.x2=0.0 --csv " + grid, "--csv"},
       }) {
    if (c.on_path) setenv("ATTAIN_MODEL_PATH", dir_.c_str(), 1);
    const CliRun r = attain(c.args);
    if (c.on_path) unsetenv("ATTAIN_MODEL_PATH");
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.option + ": '"), std::string::npos) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find("which this run reads"), std::string::npos) << c.args << "\n" << r.output;
  }
  for (std::size_t k = 0; k < inputs.size(); ++k) EXPECT_EQ(contents(inputs[k]), before[k]) << inputs[k];
}

TEST_F(ModelPlugins, EquationsInTheSpecCompileOnceAndGiveTheClosedForm) {
  const std::string spec = write("di.toml", inline_double_integrator());
  CliRun r = attain("sweep " + spec + " -o " + path("di.h5"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("compiled the inline model 'inline_di'"), std::string::npos) << r.output;
  EXPECT_NEAR(tau_star(path("di.h5")), 2.0, 2e-3);
  // A second run compiles nothing.
  r = attain("sweep " + spec + " -o " + path("di.h5") + " --overwrite");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(r.output.find("compiled"), std::string::npos) << r.output;
  // A changed expression is another model: it is compiled again, and gives the same τ*.
  r = attain("sweep " + write("di2.toml", inline_double_integrator("1.0*u")) + " -o " + path("di2.h5"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("compiled the inline model"), std::string::npos) << r.output;
  EXPECT_EQ(tau_star(path("di2.h5")), tau_star(path("di.h5")));
  // check-model takes the spec of an inline model (from the cache now).
  r = attain("check-model " + spec);
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("derivatives of inline_di"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("all derivatives agree"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("compiled"), std::string::npos) << r.output;
}

TEST_F(ModelPlugins, TheInlineRobotIsTheBuiltInRobotBitForBit) {
  CliRun a = attain("sweep " + source("tests/specs/inline_cylindrical_robot.toml") + " -o " + path("inline.h5") +
                    " --threads 2");
  ASSERT_EQ(a.status, 0) << a.output;
  CliRun b = attain("sweep " + source("specs/cylindrical_robot.toml") + " -o " + path("builtin.h5") + " --threads 2");
  ASSERT_EQ(b.status, 0) << b.output;
  H5::H5File fa(path("inline.h5"), H5F_ACC_RDONLY), fb(path("builtin.h5"), H5F_ACC_RDONLY);
  const H5::Group ga = fa.openGroup("/sweep"), gb = fb.openGroup("/sweep");
  for (const char* column : {"tau", "phi", "J", "controls", "final_state"})
    EXPECT_EQ(h5::read_doubles(ga, column), h5::read_doubles(gb, column)) << column;
  EXPECT_EQ(h5::read_ints(ga, "evaluations"), h5::read_ints(gb, "evaluations"));
  EXPECT_EQ(tau_star(path("inline.h5")), tau_star(path("builtin.h5")));
}

TEST_F(ModelPlugins, AnInlineModelIdentifiesFromCsvData) {
  // The example's data were made from a = 1, b = 0.1, c = 1.5, d = 0.075 with noise 0.2.
  CliRun r = attain("identify " + source("examples/identify_lotka_volterra.toml") + " -o " + path("lv.h5"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("rank 4 of 4"), std::string::npos) << r.output;
  H5::H5File f(path("lv.h5"), H5F_ACC_RDONLY);
  const H5::Group g = f.openGroup("/identify");
  long long best = -1;
  g.openAttribute("best_start").read(H5::PredType::NATIVE_LLONG, &best);
  const std::vector<double> est = h5::read_doubles(g, "estimates");
  const double truth[4] = {1.0, 0.1, 1.5, 0.075};
  for (int j = 0; j < 4; ++j) EXPECT_NEAR(est[best * 4 + j], truth[j], 0.05 * truth[j]) << "parameter " << j;
}

TEST_F(ModelPlugins, BadEquationsAreRefusedBeforeCompilingWithTheLineAndToken) {
  struct Case {
    std::string rhs, fragment;
  };
  for (const Case& c :
       {Case{"u + omgea", "unknown name 'omgea'"}, Case{"u; x", "';'"}, Case{"system(u)", "unknown function 'system'"},
        Case{"(u", "parenthes"}, Case{"pos = u", "'='"}, Case{"sin(u, u)", "sin"}}) {
    const CliRun r = attain("sweep " + write("bad.toml", inline_double_integrator(c.rhs)) + " -o " + path("bad.h5"));
    EXPECT_EQ(r.status, 2) << c.rhs << "\n" << r.output;
    EXPECT_NE(r.output.find("bad.toml:5"), std::string::npos) << c.rhs << "\n" << r.output;  // the rhs line
    EXPECT_NE(r.output.find(c.fragment), std::string::npos) << c.rhs << "\n" << r.output;
    EXPECT_EQ(r.output.find("compiled"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(path("bad.h5")));
  }
  // A name a built-in model has is refused.
  const CliRun clash = attain("sweep " + write("clash.toml", inline_double_integrator("u", "double_integrator")) +
                              " -o " + path("c.h5"));
  EXPECT_EQ(clash.status, 2) << clash.output;
  EXPECT_NE(clash.output.find("built-in model"), std::string::npos) << clash.output;
}

TEST_F(ModelPlugins, ACompilerErrorNamesTheSpecLineNotAWallOfOutput) {
  // A compiler that refuses everything, saying so at the place the generated code's
  // #line directive points to, as g++ does for an error in an equation.
  const std::string compiler =
      write("refusing_compiler.sh",
            "#!/bin/sh\nfor a; do case $a in *.cpp) src=$a;; esac; done\n"
            "where=$(grep '^#line' \"$src\" | sed -n '2s/#line \\([0-9]*\\) \"\\(.*\\)\"/\\2:\\1/p')\n"
            "i=0; while [ $i -lt 200 ]; do echo \"note: noise $i\"; i=$((i+1)); done\n"
            "echo \"$where:12: error: no matching function for call\" >&2\nexit 1\n");
  fs::permissions(compiler, fs::perms::owner_all);
  setenv("ATTAIN_CXX", compiler.c_str(), 1);
  const CliRun r = attain("sweep " + write("di.toml", inline_double_integrator("u")) + " -o " + path("di.h5"));
  unsetenv("ATTAIN_CXX");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("do not compile"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("di.toml:5:12: error: no matching function"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("noise 100"), std::string::npos) << "the compiler's whole output reached the user";
  EXPECT_FALSE(fs::exists(path("di.h5")));
}

// A compile that takes longer than ATTAIN_COMPILE_TIMEOUT is stopped, compiler and
// all (its process group), said with the limit; nothing is cached, and the next run
// with time enough compiles it.
TEST_F(ModelPlugins, ACompileOverItsTimeLimitIsStoppedAndSaysSo) {
  const std::string spec = write("slow.toml", inline_double_integrator("u + 0*sin(pos)", "slow_compile"));
  setenv("ATTAIN_COMPILE_TIMEOUT", "0.2", 1);  // an -O3 compile of the AD Jacobians takes seconds
  const auto t0 = std::chrono::steady_clock::now();
  CliRun r = attain("sweep " + spec + " -o " + path("slow.h5"));
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  unsetenv("ATTAIN_COMPILE_TIMEOUT");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("at most 0.2 s: ATTAIN_COMPILE_TIMEOUT"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("was still compiling after 0.2 s, the limit (ATTAIN_COMPILE_TIMEOUT): stopped"),
            std::string::npos)
      << r.output;
  EXPECT_LT(seconds, 5.0);
  EXPECT_FALSE(fs::exists(path("slow.h5")));
  for (const auto& e : fs::recursive_directory_iterator(dir_ / "cache"))
    EXPECT_NE(e.path().extension(), ".so") << e.path();
  const CliRun again = attain("sweep " + spec + " -o " + path("slow.h5"));
  EXPECT_EQ(again.status, 0) << again.output;
  setenv("ATTAIN_COMPILE_TIMEOUT", "soon", 1);
  r = attain("sweep " + spec + " -o " + path("slow2.h5"));
  unsetenv("ATTAIN_COMPILE_TIMEOUT");
  EXPECT_EQ(r.status, 0) << r.output;  // cached now: no compile, so no limit read
}

TEST_F(ModelPlugins, ADivisionByZeroAtRunTimeIsATaskStatusNotACrash) {
  const CliRun r =
      attain("sweep " + write("div.toml", inline_double_integrator("u/(pos - pos)")) + " -o " + path("d.h5"));
  EXPECT_EQ(r.status, 1) << r.output;  // a computation that could not produce its result: never a crash
  EXPECT_NE(r.output.find("every terminal problem failed"), std::string::npos) << r.output;
  ASSERT_TRUE(fs::exists(path("d.h5"))) << r.output;
  H5::H5File f(path("d.h5"), H5F_ACC_RDONLY);
  const std::vector<int> failed = h5::read_ints(f.openGroup("/sweep"), "failed");
  int n = 0;
  for (int v : failed) n += v;
  EXPECT_GT(n, 0);
}

TEST_F(ModelPlugins, LibrariesThatAreNotModelsOrForAnotherBuildAreRefused) {
  // Not a library at all.
  std::ofstream(path("fake.so")) << "not a library";
  CliRun r = attain("models --models " + path("fake.so"));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("is not a shared library"), std::string::npos) << r.output;
  // A library without the attain symbols.
  const std::string flags = std::string(" -std=c++20 -shared -fPIC -I") + ATTAIN_SOURCE_DIR + " -I" ATTAIN_EIGEN_DIR;
  ASSERT_EQ(std::system((std::string(ATTAIN_CXX) + flags + " " + source("tests/plugins/not_a_model.cpp") + " -o " +
                         path("libplain.so"))
                            .c_str()),
            0);
  r = attain("models --models " + path("libplain.so"));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("is not an attain model"), std::string::npos) << r.output;
  // A model built for another attain.
  ASSERT_EQ(std::system((std::string(ATTAIN_CXX) + flags + " -DATTAIN_PLUGIN_ENGINE_BUILD='\"0.0.1\"' " +
                         source("examples/pendulum.cpp") + " -o " + path("libold.so"))
                            .c_str()),
            0);
  r = attain("models --models " + path("libold.so"));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("was built for attain 0.0.1"), std::string::npos) << r.output;
  // A plugin whose model has a built-in's name.
  std::ifstream in(source("examples/pendulum.cpp"));
  std::stringstream ss;
  ss << in.rdbuf();
  std::string clash = ss.str();
  clash.replace(clash.find("\"damped_pendulum\""), 17, "\"double_integrator\"");
  // build-model refuses it (no run could load it) and leaves no library behind.
  r = attain("build-model " + write("clash.cpp", clash) + " -o " + path("libclash.so"));
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("which is the name of a built-in model"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(path("libclash.so")));
  // Two libraries of one model name: the second is refused where it is loaded.
  ASSERT_EQ(attain("build-model " + source("examples/pendulum.cpp") + " -o " + path("libp1.so")).status, 0);
  fs::copy_file(path("libp1.so"), path("libp2.so"));
  r = attain("models --models " + path("libp1.so") + " --models " + path("libp2.so"));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("that name is taken"), std::string::npos) << r.output;
}

// A library cut short anywhere (20 offsets, from inside its ELF header to its last byte)
// is refused naming it, exit 2, before dlopen maps it (a segment past the file's end is a
// SIGBUS there): through --models, a spec's model = "lib.so" and ATTAIN_MODEL_PATH. A
// cached inline model is checked against the digest recorded when it was built.
TEST_F(ModelPlugins, ALibraryCutShortIsRefusedBeforeItIsLoadedAndACachedOneIsBuiltAgain) {
  const std::string lib = path("libpendulum.so");
  ASSERT_EQ(attain("build-model " + source("examples/pendulum.cpp") + " -o " + lib).status, 0);
  std::string whole;
  {
    std::ifstream in(lib, std::ios::binary);
    whole.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  ASSERT_GT(whole.size(), 4096U);
  const std::string spec_text = [&] {
    std::ifstream in(source("examples/pendulum_sweep.toml"));
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }();
  fs::create_directories(path("on_path"));
  const std::string cut = path("on_path/libcut.so");
  std::string spec = spec_text;
  spec.replace(spec.find("model = \"libpendulum.so\""), 24, "model = \"on_path/libcut.so\"");
  const std::string spec_path = write("cut.toml", spec);
  for (int k = 0; k < 20; ++k) {
    // 40 bytes (inside the ELF header) up to the last byte, spread over the file.
    const std::size_t keep = k == 19 ? whole.size() - 1 : 40 + (whole.size() - 41) * static_cast<std::size_t>(k) / 19;
    std::ofstream(cut, std::ios::binary | std::ios::trunc) << whole.substr(0, keep);
    SCOPED_TRACE("cut at byte " + std::to_string(keep) + " of " + std::to_string(whole.size()));
    for (int way = 0; way < 3; ++way) {
      if (way == 2) setenv("ATTAIN_MODEL_PATH", path("on_path").c_str(), 1);
      const CliRun r = way == 0   ? attain("models --models " + cut)
                       : way == 1 ? attain("sweep " + spec_path + " -o " + path("cut.h5"))
                                  : attain("sweep " + source("specs/double_integrator.toml") + " -o " + path("cut.h5"));
      if (way == 2) unsetenv("ATTAIN_MODEL_PATH");
      EXPECT_EQ(r.status, 2) << "way " << way << "\n" << r.output;
      EXPECT_NE(r.output.find("model library '"), std::string::npos) << r.output;
      EXPECT_NE(r.output.find("libcut.so'"), std::string::npos) << "way " << way << "\n" << r.output;
    }
  }
  // A cached inline model cut short, or changed, is not what was built (its digest says
  // so): it is built again, named, and the run goes on; never loaded as it is.
  const std::string di = write("di.toml", inline_double_integrator());
  ASSERT_EQ(attain("sweep " + di + " -o " + path("di.h5")).status, 0);
  std::string cached;
  for (const auto& e : fs::recursive_directory_iterator(path("cache")))
    if (e.path().extension() == ".so") cached = e.path().string();
  ASSERT_FALSE(cached.empty());
  const auto size = fs::file_size(cached);
  for (const bool cut : {true, false}) {
    if (cut) {
      fs::resize_file(cached, size / 2);
    } else {
      std::fstream f(cached, std::ios::in | std::ios::out | std::ios::binary);
      f.seekp(static_cast<std::streamoff>(size / 2));
      f.put('\x5a');
    }
    const CliRun r = attain("sweep " + di + " -o " + path("di.h5") + " --overwrite");
    EXPECT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("'" + cached + "' is not what was built"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("compiled the inline model"), std::string::npos) << r.output;
    EXPECT_EQ(fs::file_size(cached), size);
  }
  // A cache folder others may write to is refused on every use, not only when compiling.
  fs::permissions(fs::path(cached).parent_path(), fs::perms::group_write, fs::perm_options::add);
  const CliRun r = attain("sweep " + di + " -o " + path("di.h5") + " --overwrite");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("is not a folder of yours that only you can write to"), std::string::npos) << r.output;
  fs::permissions(fs::path(cached).parent_path(), fs::perms::group_write, fs::perm_options::remove);
}

TEST_F(ModelPlugins, CheckModelCatchesAModelThatIsNotWhatItClaims) {
  const std::string lib = path("libclock.so");
  ASSERT_EQ(attain("build-model " + source("tests/plugins/clock_dependent.cpp") + " -o " + lib).status, 0);
  const CliRun r = attain("check-model claims_autonomous --models " + lib);
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("df/dt (AD)"), std::string::npos);
  EXPECT_NE(r.output.find("FAILED"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("f depends on t"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace attain
