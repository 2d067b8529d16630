// Crash safety: a sweep killed with SIGKILL at random moments and resumed each
// time ends with the same datasets, in the same order, as an uninterrupted run.
#include <gtest/gtest.h>
#include <H5Cpp.h>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <thread>
#include <vector>

#include "support/cli_run.hpp"

extern char** environ;

namespace {

namespace fs = std::filesystem;

const char* kSpec = R"(model = "cylindrical_robot"
[problem]
x0 = [0.15, 0.0, 0.0, 0.0]
target = [0.15, 0.0, 1.5707963267948966, 0.0]
[controls]
intervals = 200
[sweep]
tau_min = 0.6
tau_max = 2.0
points = 24
coarse_intervals = 20
refine_to = 1e-4
[solver]
method = "lbfgs"  # 0.6 s instead of lm's 0.1 s, mostly start-up: long enough to be killed mid-way
)";

pid_t start(const std::vector<std::string>& args, const std::string& stderr_path = "/dev/null") {
  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(ATTAIN_BINARY));
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 2, stderr_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  pid_t pid = 0;
  EXPECT_EQ(posix_spawn(&pid, ATTAIN_BINARY, &fa, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&fa);
  return pid;
}

int wait_for(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return status;
}

// Rows in a journal left by a killed run, or -1 when it does not open.
int journal_rows(const std::string& path, const char* id_column = "task_id") {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
  H5Pset_libver_bounds(fapl, H5F_LIBVER_LATEST, H5F_LIBVER_LATEST);
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY | H5F_ACC_SWMR_READ, fapl);
  H5Pclose(fapl);
  if (f < 0) return -1;
  const hid_t ds = H5Dopen2(f, id_column, H5P_DEFAULT);
  hsize_t dims[1] = {0};
  if (ds >= 0) {
    const hid_t space = H5Dget_space(ds);
    H5Sget_simple_extent_dims(space, dims, nullptr);
    H5Sclose(space);
    H5Dclose(ds);
  }
  H5Fclose(f);
  return ds >= 0 ? static_cast<int>(dims[0]) : -1;
}

// On a loaded machine every seeded moment can fall before the first task finished.
// Then one more run is killed once its journal holds a row (polled every 2 ms, up to
// 60 s): the resume is always tested from a journal with finished tasks in it. Up to 5
// such runs: the kill can catch the journal's id column mid-update, so that it does
// not open (journal_rows is -1; a resume solves every row again, see RowSchema.
// AJournalWithAColumnThatCannotBeOpenedHasEveryRowSolvedAgain), and a run can finish
// between two polls (its results are removed and it starts afresh). A local CI run
// failed once here, with -1. The rows of the journal left, or 0.
int kill_once_a_row_is_in(std::vector<std::string> args, const std::string& journal,
                          const char* id_column = "task_id") {
  const std::string output = journal.substr(0, journal.size() - std::string(".partial").size());
  for (int run = 0; run < 5; ++run) {
    const pid_t pid = start(args);
    bool finished = false;
    for (int i = 0; i < 30000; ++i) {
      int status = 0;
      if (waitpid(pid, &status, WNOHANG) == pid) {
        finished = true;
        break;
      }
      if (fs::exists(journal) && journal_rows(journal, id_column) > 0) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    if (finished) {  // the whole run fitted between two polls: again, from nothing
      std::error_code ec;
      fs::remove(output, ec);
      fs::remove(journal, ec);
      std::replace(args.begin(), args.end(), std::string("--resume"), std::string("--overwrite"));
      continue;
    }
    kill(pid, SIGKILL);
    wait_for(pid);
    const int rows = fs::exists(journal) ? journal_rows(journal, id_column) : 0;
    if (rows > 0) return rows;
  }
  return 0;
}

// Doubles of `name` in both files, element for element (NaN equal to NaN).
void expect_same_doubles(H5::H5File& fa, H5::H5File& fb, const std::string& name) {
  H5::DataSet da = fa.openDataSet(name), db = fb.openDataSet(name);
  const hssize_t n = da.getSpace().getSimpleExtentNpoints();
  ASSERT_EQ(n, db.getSpace().getSimpleExtentNpoints()) << name;
  std::vector<double> va(n), vb(n);
  da.read(va.data(), H5::PredType::NATIVE_DOUBLE);
  db.read(vb.data(), H5::PredType::NATIVE_DOUBLE);
  for (hssize_t i = 0; i < n; ++i)
    if (!(std::isnan(va[i]) && std::isnan(vb[i]))) {
      ASSERT_EQ(va[i], vb[i]) << name << "[" << i << "]";
    }
}

// A trace table (entries × fields) and its offsets in both files, element for
// element except its thread-time field, which no two runs share.
void expect_same_trace(H5::H5File& fa, H5::H5File& fb, const std::string& group) {
  expect_same_doubles(fa, fb, group + "/trace_offsets");
  H5::DataSet da = fa.openDataSet(group + "/trace"), db = fb.openDataSet(group + "/trace");
  hsize_t dims[2] = {0, 0}, dims_b[2] = {0, 0};
  da.getSpace().getSimpleExtentDims(dims);
  db.getSpace().getSimpleExtentDims(dims_b);
  ASSERT_EQ(dims[0], dims_b[0]) << group;
  ASSERT_EQ(dims[1], dims_b[1]) << group;
  ASSERT_GT(dims[0], 0u) << group << ": no trace";
  H5::Attribute fields_attr = da.openAttribute("fields");
  std::vector<char*> names(dims[1]);
  H5::StrType st(H5::PredType::C_S1, H5T_VARIABLE);
  fields_attr.read(st, names.data());
  std::vector<bool> timing(dims[1]);
  for (hsize_t k = 0; k < dims[1]; ++k) {
    timing[k] = std::string(names[k]) == "thread_seconds";
    H5free_memory(names[k]);
  }
  std::vector<double> va(dims[0] * dims[1]), vb(va.size());
  da.read(va.data(), H5::PredType::NATIVE_DOUBLE);
  db.read(vb.data(), H5::PredType::NATIVE_DOUBLE);
  for (std::size_t i = 0; i < va.size(); ++i)
    if (!timing[i % dims[1]] && !(std::isnan(va[i]) && std::isnan(vb[i]))) {
      ASSERT_EQ(va[i], vb[i]) << group << "/trace[" << i / dims[1] << ", " << i % dims[1] << "]";
    }
}

// Every dataset of /sweep (except per-task timings), element for element.
void expect_same_results(const std::string& a, const std::string& b) {
  H5::H5File fa(a, H5F_ACC_RDONLY), fb(b, H5F_ACC_RDONLY);
  for (const char* name : {"task_id", "round", "tau", "intervals", "phi", "J", "reached", "iterations", "evaluations",
                           "final_state", "controls", "optimal/u", "optimal/x", "optimal/psi"})
    expect_same_doubles(fa, fb, std::string("/sweep/") + name);
  expect_same_trace(fa, fb, "/sweep");
  for (const char* name : {"status", "best_start"}) {
    H5::DataSet da = fa.openDataSet(std::string("/sweep/") + name);
    H5::DataSet db = fb.openDataSet(std::string("/sweep/") + name);
    const hssize_t n = da.getSpace().getSimpleExtentNpoints();
    std::vector<char*> sa(n), sb(n);
    H5::StrType st(H5::PredType::C_S1, H5T_VARIABLE);
    da.read(sa.data(), st);
    db.read(sb.data(), st);
    for (hssize_t i = 0; i < n; ++i) {
      EXPECT_STREQ(sa[i], sb[i]) << name << "[" << i << "]";
      H5free_memory(sa[i]);  // variable-length strings are HDF5's allocations
      H5free_memory(sb[i]);
    }
  }
  for (const char* attr : {"tau_star", "phi_min", "tau_at_phi_min", "bracket_lo", "bracket_hi"}) {
    double x = 0, y = 0;
    fa.openGroup("/sweep").openAttribute(attr).read(H5::PredType::NATIVE_DOUBLE, &x);
    fb.openGroup("/sweep").openAttribute(attr).read(H5::PredType::NATIVE_DOUBLE, &y);
    EXPECT_EQ(x, y) << attr;
  }
  // The polish of τ* starts from the same solved tasks, so it ends at the same number.
  double x = 0, y = 0;
  fa.openGroup("/sweep/polished").openAttribute("tau_star").read(H5::PredType::NATIVE_DOUBLE, &x);
  fb.openGroup("/sweep/polished").openAttribute("tau_star").read(H5::PredType::NATIVE_DOUBLE, &y);
  EXPECT_EQ(x, y) << "/sweep/polished tau_star";
  EXPECT_TRUE(std::isfinite(x));
}

TEST(Resume, SweepKilledAtRandomMomentsAndResumedEqualsAnUninterruptedRun) {
  const fs::path dir = fs::temp_directory_path() / ("attain_resume_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string spec = (dir / "robot.toml").string();
  std::ofstream(spec) << kSpec;
  const std::string reference = (dir / "reference.h5").string();
  const std::string out = (dir / "killed.h5").string();

  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(wait_for(start({"sweep", spec, "-o", reference, "--threads", "2"})), 0);
  const double full_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();

  std::mt19937 rng(20261213);
  std::uniform_real_distribution<double> moment(0.05, 0.9);
  int kills = 0, max_rows = 0;
  for (int attempt = 0; attempt < 6; ++attempt) {
    const pid_t pid = start({"sweep", spec, "-o", out, "--threads", "2", attempt == 0 ? "--overwrite" : "--resume"});
    std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(moment(rng) * full_ms));
    if (kill(pid, SIGKILL) == 0) ++kills;
    wait_for(pid);
    if (fs::exists(out + ".partial")) {
      // What a killed run leaves opens, as HDF5, and holds the finished tasks.
      const int rows = journal_rows(out + ".partial");
      EXPECT_GE(rows, 0) << "the journal does not open after kill -9";
      max_rows = std::max(max_rows, rows);
    }
  }
  EXPECT_GT(kills, 0);
  if (max_rows == 0)
    max_rows = kill_once_a_row_is_in({"sweep", spec, "-o", out, "--threads", "2", "--resume"}, out + ".partial");
  EXPECT_GT(max_rows, 0) << "no kill happened after a task had finished: the test tested nothing";
  const int status = wait_for(start({"sweep", spec, "-o", out, "--threads", "1", "--resume"}));
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  EXPECT_FALSE(fs::exists(out + ".partial"));
  expect_same_results(reference, out);
  fs::remove_all(dir);
}

TEST(Resume, IdentificationKilledAtRandomMomentsAndResumedEqualsAnUninterruptedRun) {
  const fs::path dir = fs::temp_directory_path() / ("attain_resume_id_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ifstream in(std::string(ATTAIN_SOURCE_DIR) + "/specs/identify_cylindrical_robot.toml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  text.replace(text.find("starts = 100"), 12,
               "starts = 600");  // ~0.5 s (Dormand-Prince): killed mid-way, not at start-up
  const std::string spec = (dir / "robot_id.toml").string();
  std::ofstream(spec) << text;
  const std::string reference = (dir / "reference.h5").string();
  const std::string out = (dir / "killed.h5").string();
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(wait_for(start({"identify", spec, "-o", reference, "--threads", "2"})), 0);
  const double full_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();

  std::mt19937 rng(7);
  std::uniform_real_distribution<double> moment(0.1, 0.9);
  int max_rows = 0;
  for (int attempt = 0; attempt < 4; ++attempt) {
    const pid_t pid = start({"identify", spec, "-o", out, "--threads", "2", attempt == 0 ? "--overwrite" : "--resume"});
    std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(moment(rng) * full_ms));
    kill(pid, SIGKILL);
    wait_for(pid);
    if (fs::exists(out + ".partial")) max_rows = std::max(max_rows, journal_rows(out + ".partial", "start_id"));
  }
  if (max_rows == 0)
    max_rows = kill_once_a_row_is_in({"identify", spec, "-o", out, "--threads", "2", "--resume"}, out + ".partial",
                                     "start_id");
  EXPECT_GT(max_rows, 0) << "no kill happened after a start had finished";
  const int status = wait_for(start({"identify", spec, "-o", out, "--threads", "1", "--resume"}));
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  EXPECT_FALSE(fs::exists(out + ".partial"));
  H5::H5File fa(reference, H5F_ACC_RDONLY), fb(out, H5F_ACC_RDONLY);
  for (const char* name : {"start_id", "starts", "estimates", "cost", "iterations", "evaluations", "optimum",
                           "identifiability/singular_values", "identifiability/null_space"})
    expect_same_doubles(fa, fb, std::string("/identify/") + name);
  expect_same_trace(fa, fb, "/identify");
  fs::remove_all(dir);
}

TEST(Resume, ParameterSweepKilledAtRandomMomentsAndResumedEqualsAnUninterruptedRun) {
  const fs::path dir = fs::temp_directory_path() / ("attain_resume_grid_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string spec = (dir / "robot_load.toml").string();
  std::ofstream(spec) << kSpec << "[parameter_sweep]\nm_l = [3.0, 4.6, 6.0]\n";
  const std::string reference = (dir / "reference.h5").string();
  const std::string out = (dir / "killed.h5").string();
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(wait_for(start({"sweep", spec, "-o", reference, "--threads", "2"})), 0);
  const double full_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  std::mt19937 rng(15);
  std::uniform_real_distribution<double> moment(0.1, 0.9);
  int max_rows = 0;
  for (int attempt = 0; attempt < 4; ++attempt) {
    const pid_t pid = start({"sweep", spec, "-o", out, "--threads", "2", attempt == 0 ? "--overwrite" : "--resume"});
    std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(moment(rng) * full_ms));
    kill(pid, SIGKILL);
    wait_for(pid);
    if (fs::exists(out + ".partial")) max_rows = std::max(max_rows, journal_rows(out + ".partial"));
  }
  if (max_rows == 0)
    max_rows = kill_once_a_row_is_in({"sweep", spec, "-o", out, "--threads", "2", "--resume"}, out + ".partial");
  EXPECT_GT(max_rows, 0) << "no kill happened after a task had finished";
  const int status = wait_for(start({"sweep", spec, "-o", out, "--threads", "1", "--resume"}));
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  EXPECT_FALSE(fs::exists(out + ".partial"));
  H5::H5File fa(reference, H5F_ACC_RDONLY), fb(out, H5F_ACC_RDONLY);
  for (const char* name :
       {"values", "tau_star", "bracket_lo", "bracket_hi", "controls", "switches_F", "switches_T", "sign_agreement",
        "tasks/task_id", "tasks/point", "tasks/point_task", "tasks/tau", "tasks/J", "tasks/phi", "tasks/round"})
    expect_same_doubles(fa, fb, std::string("/policy/") + name);
  expect_same_trace(fa, fb, "/policy/tasks");
  fs::remove_all(dir);
}

// SIGINT and SIGTERM stop a run cleanly: the tasks under way finish, the journal is
// closed, the exit code is 128 + the signal, no results file appears, and --resume
// completes it into the uninterrupted run's file.
TEST(Resume, SigintAndSigtermStopCleanlyAndTheRunResumes) {
  const fs::path dir = fs::temp_directory_path() / ("attain_resume_signal_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ifstream in(std::string(ATTAIN_SOURCE_DIR) + "/specs/identify_cylindrical_robot.toml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  text.replace(text.find("starts = 100"), 12, "starts = 2000");  // about 1.5 s on 2 threads
  const std::string spec = (dir / "robot_id.toml").string();
  std::ofstream(spec) << text;
  const std::string reference = (dir / "reference.h5").string();
  ASSERT_EQ(wait_for(start({"identify", spec, "-o", reference, "--threads", "2"})), 0);
  for (const int sig : {SIGINT, SIGTERM}) {
    SCOPED_TRACE(sig == SIGINT ? "SIGINT" : "SIGTERM");
    const std::string out = (dir / ("stopped_" + std::to_string(sig) + ".h5")).string();
    const std::string said_path = out + ".stderr";
    const pid_t pid = start({"identify", spec, "-o", out, "--threads", "2", "--overwrite"}, said_path);
    // The handlers are installed when the journaled run starts, before its first row:
    // the signal goes once a row is in (a fixed delay fell before that under ASan).
    int before = 0;
    for (int i = 0; i < 12000 && before <= 0; ++i) {  // up to 60 s
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      if (fs::exists(out + ".partial")) before = journal_rows(out + ".partial", "start_id");
    }
    ASSERT_GT(before, 0) << "no start finished within 60 s";
    ASSERT_EQ(kill(pid, sig), 0);
    const int status = wait_for(pid);
    ASSERT_TRUE(WIFEXITED(status)) << "ended by the signal instead of stopping";
    EXPECT_EQ(WEXITSTATUS(status), 128 + sig);
    EXPECT_FALSE(fs::exists(out));
    ASSERT_TRUE(fs::exists(out + ".partial"));
    const int rows = journal_rows(out + ".partial", "start_id");
    EXPECT_GT(rows, 0);
    EXPECT_LT(rows, 2000) << "the run finished before the signal: the test tested nothing";
    // What it said: the signal, the journal's rows, and the command that continues
    // (as typed, --overwrite dropped, --resume added).
    std::ifstream said_file(said_path);
    const std::string said((std::istreambuf_iterator<char>(said_file)), std::istreambuf_iterator<char>());
    const std::string expected =
        std::string("attain: stopped by ") + (sig == SIGINT ? "SIGINT" : "SIGTERM") + "; the journal '" + out +
        ".partial' holds " + std::to_string(rows) +
        " finished task(s) (those under way are solved again); continue with: " + ATTAIN_BINARY + " identify " + spec +
        " -o " + out + " --threads 2 --resume\n";
    EXPECT_NE(said.find(expected), std::string::npos) << said << "\nexpected: " << expected;
    ASSERT_EQ(wait_for(start({"identify", spec, "-o", out, "--threads", "2", "--resume"})), 0);
    H5::H5File fa(reference, H5F_ACC_RDONLY), fb(out, H5F_ACC_RDONLY);
    for (const char* name : {"start_id", "estimates", "cost", "iterations", "optimum"})
      expect_same_doubles(fa, fb, std::string("/identify/") + name);
  }
  fs::remove_all(dir);
}

// Two runs on one output at once: the second, with or without --resume or
// --overwrite, would read, replace or delete the first one's journal under it.
// It is refused, naming the first; the first finishes as if alone.
TEST(Resume, ASecondRunOnTheSameOutputAtOnceIsRefused) {
  const fs::path dir = fs::temp_directory_path() / ("attain_resume_twice_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ifstream in(std::string(ATTAIN_SOURCE_DIR) + "/specs/identify_cylindrical_robot.toml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  text.replace(text.find("starts = 100"), 12, "starts = 1500");  // about 2 s on 1 thread
  const std::string spec = (dir / "robot_id.toml").string();
  std::ofstream(spec) << text;
  const std::string out = (dir / "run.h5").string();
  const pid_t first = start({"identify", spec, "-o", out, "--threads", "1"});
  for (int i = 0; i < 4000 && !fs::exists(out + ".partial"); ++i)  // up to 20 s (sanitizer builds)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_TRUE(fs::exists(out + ".lock"));
  for (const char* extra : {"", " --resume", " --overwrite"}) {
    SCOPED_TRACE(extra);
    const std::string cmd =
        std::string(ATTAIN_BINARY) + " identify " + spec + " -o " + out + " --threads 1" + extra + " 2>&1";
    FILE* p = popen(cmd.c_str(), "r");
    std::string output;
    char buf[512];
    while (std::fgets(buf, sizeof buf, p)) output += buf;
    const int st = pclose(p);
    EXPECT_EQ(WEXITSTATUS(st), 2) << output;
    EXPECT_NE(output.find("is being written by another attain run (process " + std::to_string(first) + ")"),
              std::string::npos)
        << output;
  }
  EXPECT_FALSE(fs::exists(out)) << "the first run finished before the others tried: the test tested nothing";
  ASSERT_EQ(wait_for(first), 0);
  EXPECT_TRUE(fs::exists(out));
  EXPECT_FALSE(fs::exists(out + ".partial"));
  EXPECT_FALSE(fs::exists(out + ".lock")) << "the lock file outlived its run";
  fs::remove_all(dir);
}

TEST(Resume, RefusesADifferentSpecAndSaysWhatDiffers) {
  const fs::path dir = fs::temp_directory_path() / ("attain_resume_diff_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string spec = (dir / "robot.toml").string();
  std::ofstream(spec) << kSpec;
  const std::string out = (dir / "run.h5").string();
  const pid_t pid = start({"sweep", spec, "-o", out, "--threads", "2"});
  // Wait for the journal, then kill.
  for (int i = 0; i < 400 && !fs::exists(out + ".partial"); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  kill(pid, SIGKILL);
  wait_for(pid);
  ASSERT_TRUE(fs::exists(out + ".partial"));
  std::string changed = kSpec;
  changed.replace(changed.find("points = 24"), 11, "points = 25");
  std::ofstream(spec) << changed;
  const std::string cmd = std::string(ATTAIN_BINARY) + " sweep " + spec + " -o " + out + " --resume 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string output;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p)) output += buf;
  const int st = pclose(p);
  EXPECT_EQ(WEXITSTATUS(st), 2) << output;
  EXPECT_NE(output.find("different spec"), std::string::npos) << output;
  EXPECT_NE(output.find("points = 25"), std::string::npos) << output;
  EXPECT_TRUE(fs::exists(out + ".partial"));  // the interrupted run is kept
  fs::remove_all(dir);
}

// `attain show` on the journal a killed run leaves, for each of the four kinds of
// journaled run: it names the kind and the model, counts the finished tasks, and
// prints the command that continues the run, which then completes it.
TEST(Resume, ShowNamesEachKindOfJournalAndTheCommandThatResumesIt) {
  const fs::path dir = fs::temp_directory_path() / ("attain_show_journal_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string sweep_spec = (dir / "robot.toml").string();
  std::ofstream(sweep_spec) << kSpec;
  const std::string grid_spec = (dir / "robot_load.toml").string();
  std::ofstream(grid_spec) << kSpec << "[parameter_sweep]\nm_l = [3.0, 4.6, 6.0]\n";
  const std::string shipped = std::string(ATTAIN_SOURCE_DIR) + "/specs/identify_cylindrical_robot.toml";
  std::ifstream in(shipped);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  text.replace(text.find("starts = 100"), 12, "starts = 600");  // about 0.4 s on 2 threads
  const std::string identify_spec = (dir / "robot_id.toml").string();
  std::ofstream(identify_spec) << text;
  // The profiles' identification: the shipped 100 starts (each resumed run is solved to
  // its end, which under ASan costs 20 times the Release time).
  const std::string identification = (dir / "robot_id_done.h5").string();
  ASSERT_EQ(wait_for(start({"identify", shipped, "-o", identification, "--threads", "2"})), 0);

  struct Case {
    std::vector<std::string> args;  // without -o
    const char* id_column;
    std::string words;  // the summary's first words
  };
  const std::vector<Case> cases = {
      {{"sweep", sweep_spec}, "task_id", "interrupted sweep of cylindrical_robot: "},
      {{"sweep", grid_spec}, "task_id", "interrupted parameter sweep of cylindrical_robot: "},
      {{"identify", identify_spec}, "start_id", "interrupted identification of cylindrical_robot: "},
      {{"profile", identification}, "point_id", "interrupted profile of cylindrical_robot: "},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.words);
    const std::string out = (dir / (c.args[0] + "_" + std::to_string(&c - cases.data()) + ".h5")).string();
    std::vector<std::string> args = c.args;
    for (const char* a : {"-o", "", "--threads", "2", "--overwrite"}) args.emplace_back(a);
    args[args.size() - 4] = out;
    const int rows = kill_once_a_row_is_in(args, out + ".partial", c.id_column);
    ASSERT_GT(rows, 0) << "no kill happened after a task had finished";

    const attain::test::CliRun as_text = attain::test::run_attain("show " + out + ".partial");
    EXPECT_EQ(as_text.status, 0) << as_text.output;
    EXPECT_EQ(as_text.output.rfind(c.words, 0), 0u) << as_text.output;
    const std::string command = "attain " + c.args[0] + " " + c.args[1] + " -o " + out + " --resume";
    const std::size_t at = as_text.output.find("continue with: " + command + "\n");
    EXPECT_NE(at, std::string::npos) << as_text.output;
    const attain::test::CliRun as_json = attain::test::run_attain("show --json " + out + ".partial", false);
    ASSERT_EQ(as_json.status, 0) << as_json.output;
    EXPECT_NE(as_json.output.find("\"resume_command\": \"" + command + "\""), std::string::npos) << as_json.output;
    EXPECT_NE(as_json.output.find("\"tasks_done\": "), std::string::npos) << as_json.output;

    // The printed command, run as printed, finishes the run.
    const attain::test::CliRun resumed = attain::test::run_attain(command.substr(std::string("attain ").size()));
    EXPECT_EQ(resumed.status, 0) << resumed.output;
    EXPECT_TRUE(fs::exists(out));
    EXPECT_FALSE(fs::exists(out + ".partial"));
  }
  fs::remove_all(dir);
}

}  // namespace
