// The CLI as a user meets it: exit codes and messages for good and bad input.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "support/cli_run.hpp"

namespace {

using attain::test::CliRun;
using attain::test::run_command;
CliRun run(const std::string& args) { return attain::test::run_attain(args); }

TEST(Cli, ModelsListsEveryBuiltinModel) {
  const CliRun r = run("models");
  EXPECT_EQ(r.status, 0);
  for (const char* name : {"cylindrical_robot", "two_link_arm", "budworm", "double_integrator", "harmonic_oscillator"})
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
           Case{"simulate double_integrator --intervals 0", "--intervals: 0 must be at least 1"},
           Case{"simulate double_integrator --x0 1,2,3", "--x0: has 3 values"},
           Case{"simulate double_integrator --control 1,2", "--control: has 2 values"},
           Case{"simulate harmonic_oscillator --param omega=abc", "'abc' is not a number"},
           Case{"simulate harmonic_oscillator --param speed=1", "no parameter 'speed'"},
           Case{"models no_such_model", "unknown model"},
           // Sizes bounded before anything is allocated or run (these hung or ran out of memory).
           Case{"simulate double_integrator --intervals 1000000000 -o -", "--allow-large: the run needs about"},
           Case{"check-model double_integrator --points 2000000000", "--points: 2000000000 must be between 1 and"},
       }) {
    const CliRun r = run(c.args);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.message), std::string::npos) << c.args << "\n" << r.output;
  }
}

TEST(Cli, UnknownCommandOrOptionIsBadInputWithExitCode2) {
  CliRun r = run("frobnicate");
  EXPECT_EQ(r.status, 2) << r.output;
  r = run("simulate double_integrator --no-such-option");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("--no-such-option"), std::string::npos);
  r = run("sweep");  // a required argument missing
  EXPECT_EQ(r.status, 2) << r.output;
  r = run("sweep --help");
  EXPECT_EQ(r.status, 0) << r.output;
  r = run("--version");
  EXPECT_EQ(r.status, 0) << r.output;
}

}  // namespace

#include <H5Cpp.h>

#include <filesystem>
#include <fstream>

namespace {

std::string temp_path(const std::string& name) { return attain::test::temp_path("attain_cli", name); }

TEST(CliSweep, WritesAResultsFileWithTheDocumentedLayout) {
  const std::string out = temp_path("di.h5");
  std::filesystem::remove(out);
  const CliRun r =
      run("sweep " + std::string(ATTAIN_SOURCE_DIR) + "/specs/double_integrator.toml -o " + out + " --threads 2");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("the target is reached: tau* = "), std::string::npos) << r.output;
  // `attain show` reads it back, in words and as JSON.
  CliRun shown = run("show " + out);
  EXPECT_EQ(shown.status, 0) << shown.output;
  EXPECT_NE(shown.output.find("the target is reached: tau* = "), std::string::npos) << shown.output;
  const auto sw = shown.output.find("u switches at ");
  ASSERT_NE(sw, std::string::npos) << shown.output;
  EXPECT_NEAR(std::stod(shown.output.substr(sw + 14)), 1.0, 0.01) << shown.output;  // τ*/2
  shown = run("show " + out + " --json");
  EXPECT_EQ(shown.status, 0);
  const auto at = shown.output.find("\"tau_star\": ");
  ASSERT_NE(at, std::string::npos) << shown.output;
  EXPECT_NEAR(std::stod(shown.output.substr(at + 12)), 2.0, 0.02) << shown.output;
  // A truncated copy is refused with a message, not a crash.
  {
    std::ifstream in(out, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream(out + ".cut", std::ios::binary) << bytes.substr(0, bytes.size() / 3);
  }
  shown = run("show " + out + ".cut");
  EXPECT_EQ(shown.status, 2) << shown.output;
  EXPECT_NE(shown.output.find("is damaged: attain wrote "), std::string::npos) << shown.output;
  std::filesystem::remove(out + ".cut");
  // A flipped bit in HDF5's global heap (where variable-length strings live; no
  // checksum of HDF5's covers it) can crash HDF5 (the battery found SIGSEGV in H5HG_read
  // on an identification file, and free() of a wild pointer at close): the seal now
  // reports it before HDF5 parses the file (found by tests/system/bad_input_battery.py).
  {
    std::ifstream in(out, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::size_t heap = bytes.find("GCOL");
    ASSERT_NE(heap, std::string::npos) << "no global heap collection in the file";
    bytes[heap + 40] = static_cast<char>(bytes[heap + 40] ^ 0x10);
    std::ofstream(out + ".flipped", std::ios::binary) << bytes;
  }
  shown = run("show " + out + ".flipped");
  EXPECT_EQ(shown.status, 2) << shown.output;
  EXPECT_NE(shown.output.find("is damaged: its contents do not match its checksum"), std::string::npos) << shown.output;
  std::filesystem::remove(out + ".flipped");
  shown = run("show " + std::string(ATTAIN_SOURCE_DIR) + "/specs/double_integrator.toml");
  EXPECT_EQ(shown.status, 2);
  EXPECT_NE(shown.output.find("is not an HDF5 file"), std::string::npos) << shown.output;

  H5::H5File f(out, H5F_ACC_RDONLY);
  H5::Group g = f.openGroup("/sweep");
  for (const char* name : {"tau", "phi", "J", "iterations", "status", "final_state", "controls", "optimal/t",
                           "optimal/u", "optimal/x", "optimal/psi", "optimal/switching_times/u"})
    EXPECT_TRUE(g.nameExists(name)) << name;
  double tau_star = 0;
  g.openAttribute("tau_star").read(H5::PredType::NATIVE_DOUBLE, &tau_star);
  EXPECT_NEAR(tau_star, 2.0, 0.02);
  for (const char* attr : {"model", "spec", "attain_version", "command", "created_utc"})
    EXPECT_TRUE(f.openGroup("/").attrExists(attr)) << attr;
  // τ* polished by switching times (the closed form is 2), with its certificate.
  {
    const H5::Group p = g.openGroup("polished");
    double polished = 0;
    long long certified = 0;
    p.openAttribute("tau_star").read(H5::PredType::NATIVE_DOUBLE, &polished);
    p.openAttribute("certified").read(H5::PredType::NATIVE_LLONG, &certified);
    EXPECT_NEAR(polished, 2.0, 1e-9);
    EXPECT_EQ(certified, 1);
    EXPECT_TRUE(p.nameExists("switching_times/u"));
    EXPECT_NE(r.output.find("polished: tau* = 2.000000000"), std::string::npos) << r.output;
    // The answer first: the certified τ*, in the summary's first line, the file and
    // show --json, with the grid's named beside it.
    double answer = 0;
    g.openAttribute("answer_tau_star").read(H5::PredType::NATIVE_DOUBLE, &answer);
    EXPECT_EQ(answer, polished);
    std::string source;
    g.openAttribute("answer").read(g.openAttribute("answer").getStrType(), source);
    EXPECT_EQ(source, "polished and certified");
    EXPECT_EQ(r.output.rfind("double_integrator: the target is reached: tau* = 2.000000000 (polished and certified; "
                             "the grid's ",
                             0),
              0u)
        << r.output;
    const nlohmann::json j = nlohmann::json::parse(attain::test::run_attain("show " + out + " --json", false).output);
    EXPECT_EQ(j["tau_star"].get<double>(), polished);
    EXPECT_EQ(j["tau_star_source"], "polished and certified");
    EXPECT_EQ(j["grid_tau_star"].get<double>(), tau_star);
  }
  H5::DataSet controls = g.openDataSet("controls");
  hsize_t dims[3];
  controls.getSpace().getSimpleExtentDims(dims);
  EXPECT_EQ(dims[1], 200u);  // N of the spec
  EXPECT_EQ(dims[2], 1u);
  f.close();
  std::filesystem::remove(out);
}

TEST(CliSweep, ShowTracePrintsATasksIterationsAndNoTraceKeepsNone) {
  const std::string spec = std::string(ATTAIN_SOURCE_DIR) + "/specs/double_integrator.toml";
  const std::string out = temp_path("traced.h5"), bare = temp_path("untraced.h5");
  std::filesystem::remove(out);
  std::filesystem::remove(bare);
  ASSERT_EQ(run("sweep " + spec + " -o " + out + " --threads 2").status, 0);
  CliRun shown = run("show " + out + " --trace 3");
  ASSERT_EQ(shown.status, 0) << shown.output;
  EXPECT_NE(shown.output.find("task_id 3: round = 0, tau = "), std::string::npos) << shown.output;
  EXPECT_NE(shown.output.find(" iter           cost |proj grad|"), std::string::npos) << shown.output;
  EXPECT_NE(shown.output.find("\n      0   "), std::string::npos) << "iteration 0, the start: " << shown.output;
  shown = run("show " + out + " --trace 3 --json");
  ASSERT_EQ(shown.status, 0) << shown.output;
  EXPECT_NE(shown.output.find("\"fields\": [\n    \"solve\",\n    \"iteration\",\n    \"cost\""), std::string::npos)
      << shown.output;
  // Ids that are not there, and a bad --every, are bad input naming the option.
  shown = run("show " + out + " --trace 100000");
  EXPECT_EQ(shown.status, 2);
  EXPECT_NE(shown.output.find("--trace: 100000 is not a task_id of this file (0 .. "), std::string::npos)
      << shown.output;
  shown = run("show " + out + " --trace -1");  // once printed the summary
  EXPECT_EQ(shown.status, 2);
  EXPECT_NE(shown.output.find("--trace: -1 is not a task id (ids start at 0)"), std::string::npos) << shown.output;
  shown = run("show " + out + " --trace 1 --every 0");
  EXPECT_EQ(shown.status, 2);
  EXPECT_NE(shown.output.find("--every: 0 must be at least 1"), std::string::npos) << shown.output;

  ASSERT_EQ(run("sweep " + spec + " -o " + bare + " --threads 2 --no-trace").status, 0);
  shown = run("show " + bare + " --trace 3");
  EXPECT_EQ(shown.status, 0) << shown.output;
  EXPECT_NE(shown.output.find("no trace: the run was made with --no-trace"), std::string::npos) << shown.output;
  {
    H5::H5File f(bare, H5F_ACC_RDONLY);
    hsize_t dims[2] = {1, 1};
    f.openDataSet("/sweep/trace").getSpace().getSimpleExtentDims(dims);
    EXPECT_EQ(dims[0], 0u);
    std::string trace;
    const H5::Attribute a = f.openGroup("/sweep").openAttribute("trace");
    a.read(a.getStrType(), trace);
    EXPECT_EQ(trace, "off");
  }
  // The rest of the results are those of the traced run (compare_results skips the timing).
  const CliRun same = run_command("/usr/bin/python3 " + std::string(ATTAIN_SOURCE_DIR) +
                                  "/tests/system/compare_results.py " + out + " " + bare);
  EXPECT_NE(same.output.find("/sweep/trace: data differ"), std::string::npos) << same.output;
  EXPECT_EQ(same.output.find("/sweep/J"), std::string::npos) << same.output;
  EXPECT_EQ(same.output.find("/sweep/controls"), std::string::npos) << same.output;
  std::filesystem::remove(out);
  std::filesystem::remove(bare);
}

// With 2 threads the polish runs as a task beside the writing of the results file (its
// controls compressed by tasks of the same team), with 1 after it: the files are the same,
// the polish included, but for timing.
TEST(CliSweep, TheResultsFileWithItsPolishDoesNotDependOnTheThreadCount) {
  const std::string spec = std::string(ATTAIN_SOURCE_DIR) + "/specs/cylindrical_robot.toml";
  const std::string one = temp_path("one_thread.h5"), two = temp_path("two_threads.h5");
  const CliRun a = run("sweep " + spec + " -o " + one + " --overwrite --threads 1");
  ASSERT_EQ(a.status, 0) << a.output;
  const CliRun b = run("sweep " + spec + " -o " + two + " --overwrite --threads 2");
  ASSERT_EQ(b.status, 0) << b.output;
  for (const CliRun* r : {&a, &b}) EXPECT_NE(r->output.find("polished: tau* = 1.1630"), std::string::npos) << r->output;
  const CliRun same = run_command("/usr/bin/python3 " + std::string(ATTAIN_SOURCE_DIR) +
                                  "/tests/system/compare_results.py " + one + " " + two);
  EXPECT_NE(same.output.find("identical"), std::string::npos) << same.output;
  H5::H5File f(two, H5F_ACC_RDONLY);
  EXPECT_TRUE(f.nameExists("/sweep/polished")) << "the polish is in the file";
  f.close();
  std::filesystem::remove(one);
  std::filesystem::remove(two);
}

TEST(CliSweep, NoPolishKeepsTheGridsTauStarAndSaysSo) {
  const std::string out = temp_path("unpolished.h5");
  std::filesystem::remove(out);
  const CliRun r = run("sweep " + std::string(ATTAIN_SOURCE_DIR) + "/specs/double_integrator.toml -o " + out +
                       " --threads 2 --no-polish");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("polish: skipped: --no-polish"), std::string::npos) << r.output;
  const CliRun shown = run("show " + out + " --json");
  ASSERT_EQ(shown.status, 0) << shown.output;
  EXPECT_NE(shown.output.find("\"status\": \"skipped: --no-polish\""), std::string::npos) << shown.output;
  std::filesystem::remove(out);
}

TEST(CliSweep, RefusesToOverwriteAndLeavesTheOldFileAlone) {
  const std::string out = temp_path("keep.h5");
  std::ofstream(out) << "precious";
  const CliRun r = run("sweep " + std::string(ATTAIN_SOURCE_DIR) + "/specs/double_integrator.toml -o " + out);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("exists; pass --overwrite"), std::string::npos) << r.output;
  std::ifstream in(out);
  std::string content;
  in >> content;
  EXPECT_EQ(content, "precious");
  std::filesystem::remove(out);
}

// A symbolic link planted where a run writes — the output, its lock, its journal or the
// journal's temporary — is refused before any work, with --overwrite too, and its target
// (here a copy of the spec) is left as it was: a sweep and an identification.
TEST(CliStore, APlantedSymbolicLinkWhereARunWritesIsRefusedAndItsTargetKept) {
  const std::string spec = std::string(ATTAIN_SOURCE_DIR) + "/specs/double_integrator.toml";
  const std::string target = temp_path("link_target.toml");
  std::filesystem::copy_file(spec, target, std::filesystem::copy_options::overwrite_existing);
  const auto content = [](const std::string& path) {
    std::ifstream in(path);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  };
  const std::string before = content(target);
  const std::string out = temp_path("linked.h5");
  for (const char* command : {"sweep", "identify"}) {
    const std::string what =
        std::string(command) == "sweep" ? spec : std::string(ATTAIN_SOURCE_DIR) + "/specs/identify_budworm_B.toml";
    for (const char* suffix : {"", ".lock", ".partial", ".partial.new"}) {
      SCOPED_TRACE(std::string(command) + " " + suffix);
      const std::string link = out + suffix;
      std::filesystem::remove(out);
      std::filesystem::remove(link);
      std::filesystem::create_symlink(target, link);
      const CliRun r = run(std::string(command) + " " + what + " -o " + out + " --overwrite");
      EXPECT_EQ(r.status, 2) << r.output;
      EXPECT_NE(r.output.find("'" + link + "' is a symbolic link"), std::string::npos) << r.output;
      EXPECT_EQ(content(target), before);
      EXPECT_TRUE(std::filesystem::is_symlink(link));
      std::filesystem::remove(link);
    }
  }
  std::filesystem::remove(target);
}

// The plain outputs — `simulate -o`, `policy --csv` and a figure of `plot` — never
// write through a planted link either: refused (exit 2, the link named), target kept.
TEST(CliStore, APlantedLinkAtAPlainOutputIsRefusedAndItsTargetKept) {
  const std::string target = temp_path("plain_link_target.txt");
  std::ofstream(target) << "precious";
  const auto content = [](const std::string& path) {
    std::ifstream in(path);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  };
  const std::string grid = temp_path("plain_link_grid.h5");
  ASSERT_EQ(run("sweep " + std::string(ATTAIN_SOURCE_DIR) + "/specs/double_integrator_x0_grid.toml -o " + grid +
                " --overwrite")
                .status,
            0);
  const std::string figures = temp_path("plain_link_figures");
  std::filesystem::create_directories(figures);
  struct Case {
    std::string link, command;
  };
  const std::string csv = temp_path("plain_link.csv");
  for (const Case& c : {Case{csv, "simulate double_integrator --tau 2 --intervals 2 --control -1 -o " + csv},
                        Case{csv, "policy " + grid + " --at x0.x1=1 --at x0.x2=0 --csv " + csv},
                        Case{figures + "/" + std::filesystem::path(grid).stem().string() + "_tau_star.png",
                             "plot " + grid + " -o " + figures}}) {
    SCOPED_TRACE(c.command);
    std::filesystem::remove(c.link);
    std::filesystem::create_symlink(target, c.link);
    const CliRun r = run(c.command);
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_NE(r.output.find(c.link), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("is a symbolic link"), std::string::npos) << r.output;
    EXPECT_EQ(content(target), "precious");
    EXPECT_TRUE(std::filesystem::is_symlink(c.link));
    std::filesystem::remove(c.link);
  }
  std::filesystem::remove_all(figures);
  for (const std::string& f : {target, grid}) std::filesystem::remove(f);
}

// The temporary of a run killed in its final write (OUT.h5.tmp.PID, its process gone)
// is removed by the next run on that output; one of a live process is not.
TEST(CliStore, AKilledRunsTemporaryIsRemovedByTheNextRun) {
  const std::string out = temp_path("stale.h5");
  std::filesystem::remove(out);
  const std::string dead = out + ".tmp.999999999", alive = out + ".tmp.1";  // pid 1 is init's
  std::ofstream(dead) << "half-written";
  std::ofstream(alive) << "another process's";
  const CliRun r = run("sweep " + std::string(ATTAIN_SOURCE_DIR) + "/specs/double_integrator.toml -o " + out);
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dead));
  EXPECT_TRUE(std::filesystem::exists(alive));
  for (const std::string& f : {out, alive}) std::filesystem::remove(f);
}

TEST(CliSweep, ABadSpecWritesNothing) {
  const std::string spec = temp_path("bad.toml");
  std::ofstream(spec) << "model = \"double_integrator\"\n[problem]\nx0 = [1.0]\ntarget = [0.0, 0.0]\n"
                         "[sweep]\ntau_min = 1\ntau_max = 2\n";
  const std::string out = temp_path("bad.h5");
  std::filesystem::remove(out);
  const CliRun r = run("sweep " + spec + " -o " + out);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find(":3: [problem] x0: has 1 values"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(out));
  for (const auto& e : std::filesystem::directory_iterator(std::filesystem::temp_directory_path()))
    EXPECT_EQ(e.path().string().find(out + ".tmp"), std::string::npos) << e.path();
  std::filesystem::remove(spec);
}

// A full disk, for the journal (written by its own thread) and for the results
// file: exit code 3 with the system's words, no results file, and --resume ends
// the run once there is room. Needs a small tmpfs (root); skipped where mount fails.
TEST(CliStore, AFullDiskIsAnIoErrorAndTheRunResumesOnceThereIsRoom) {
  const std::string dir = temp_path("small_fs");
  std::filesystem::create_directories(dir);
  auto sh = [](const std::string& cmd) { return std::system((cmd + " >/dev/null 2>&1").c_str()); };
  if (sh("mount -t tmpfs -o size=300k tmpfs " + dir) != 0) {
    std::filesystem::remove(dir);
    GTEST_SKIP() << "cannot mount a small tmpfs here (needs root)";
  }
  struct Unmount {
    std::string dir;
    ~Unmount() {
      (void)std::system(("umount " + dir + " >/dev/null 2>&1").c_str());
      std::filesystem::remove(dir);
    }
  } unmount{dir};
  struct Case {
    const char* command;
    const char* spec;
    const char* size;  // small enough to fill: the sweep's journal, the identification's results
  };
  for (const Case& c :
       {Case{"sweep", "cylindrical_robot.toml", "300k"}, Case{"identify", "identify_budworm_B.toml", "40k"}}) {
    for (const auto& e : std::filesystem::directory_iterator(dir)) std::filesystem::remove(e.path());
    ASSERT_EQ(sh("mount -o remount,size=" + std::string(c.size) + " " + dir), 0);
    const std::string out = dir + "/" + c.command + ".h5";
    const std::string args =
        std::string(c.command) + " " + ATTAIN_SOURCE_DIR + "/specs/" + c.spec + " -o " + out + " --threads 2";
    const CliRun full = run(args);
    EXPECT_EQ(full.status, 3) << c.command << ": " << full.output;
    EXPECT_NE(full.output.find("No space left on device"), std::string::npos) << c.command << ": " << full.output;
    EXPECT_FALSE(std::filesystem::exists(out)) << c.command;
    ASSERT_EQ(sh("mount -o remount,size=50M " + dir), 0);
    const CliRun resumed = run(args + " --resume");
    EXPECT_EQ(resumed.status, 0) << c.command << ": " << resumed.output;
    EXPECT_TRUE(std::filesystem::exists(out)) << c.command;
    EXPECT_FALSE(std::filesystem::exists(out + ".partial")) << c.command;
  }
}

}  // namespace
