// `attain profile` as a user runs it: the intervals on the noisy budworm, `attain
// show` of the profiles file, a stopped run resumed to the same points, and the
// bad inputs: each a clear error with exit code 2, nothing written.
#include <gtest/gtest.h>
#include <H5Cpp.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "support/cli_run.hpp"

namespace {

namespace fs = std::filesystem;

using attain::test::CliRun;
CliRun run(const std::string& args) { return attain::test::run_attain(args); }
std::string temp_path(const std::string& name) { return attain::test::temp_path("attain_profile", name); }

std::vector<double> doubles(const std::string& file, const std::string& dataset) {
  H5::H5File f(file, H5F_ACC_RDONLY);
  H5::DataSet ds = f.openDataSet(dataset);
  std::vector<double> v(ds.getSpace().getSimpleExtentNpoints());
  ds.read(v.data(), H5::PredType::NATIVE_DOUBLE);
  return v;
}

TEST(ProfileCli, IntervalsOfTheNoisyBudwormShowAndBadInput) {
  const std::string id = temp_path("bud.h5"), prof = temp_path("bud_prof.h5");
  ASSERT_EQ(run("identify " + std::string(ATTAIN_SOURCE_DIR) + "/specs/identify_budworm_B_noise.toml -o " + id +
                " --threads 2")
                .status,
            0);
  const CliRun r = run("profile " + id + " -o " + prof + " --threads 2");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("95% intervals where J rises by 1.92"), std::string::npos) << r.output;
  // Each interval holds the truth (a = 0.5, beta = 1e-3, gamma = 1).
  const std::vector<double> lo = doubles(prof, "/profile/intervals/lower"),
                            hi = doubles(prof, "/profile/intervals/upper");
  const std::vector<double> truth{0.5, 1e-3, 1.0};
  ASSERT_EQ(lo.size(), 3u);
  for (int j = 0; j < 3; ++j) {
    EXPECT_LT(lo[j], truth[j]) << j;
    EXPECT_GT(hi[j], truth[j]) << j;
  }
  // A combination, beside the parameters: its interval holds the truth too (2a − γ = 0).
  const std::string comb = temp_path("bud_comb.h5");
  const CliRun rc = run("profile " + id + " -o " + comb + " --threads 2 --combination '2*a - gamma' --parameters a");
  ASSERT_EQ(rc.status, 0) << rc.output;
  EXPECT_NE(rc.output.find("2*a-gamma estimate "), std::string::npos) << rc.output;
  const std::vector<double> clo = doubles(comb, "/profile/intervals/lower"),
                            chi = doubles(comb, "/profile/intervals/upper");
  ASSERT_EQ(clo.size(), 2u);
  EXPECT_LT(clo[1], 0.0);
  EXPECT_GT(chi[1], 0.0);
  fs::remove(comb);
  const CliRun shown = run("show " + prof);
  EXPECT_EQ(shown.status, 0) << shown.output;
  EXPECT_NE(shown.output.find("Hessian's: ["), std::string::npos) << shown.output;
  EXPECT_EQ(run("show " + prof + " --json").status, 0);

  struct Case {
    std::string args, message;
  };
  const std::string out = temp_path("never.h5");
  for (const Case& c : {
           Case{"profile " + id + " -o " + out + " --level 1", "--level: 1 must lie in (0, 1)"},
           Case{"profile " + id + " -o " + out + " --level 0", "--level: 0 must lie in (0, 1)"},
           Case{"profile " + id + " -o " + out + " --step 0", "--step: 0 must lie in [1e-6, 0.5]"},
           Case{"profile " + id + " -o " + out + " --step 1e-17", "--step: 1e-17 must lie in [1e-6, 0.5]"},
           Case{"profile " + id + " -o " + out + " --max-steps 0", "--max-steps: 0 must be between 1"},
           Case{"profile " + id + " -o " + out + " --parameters delta", "--parameters: 'delta' is not estimated"},
           Case{"profile " + id + " -o " + out + " --combination a+delta",
                "--combination: 'a+delta': 'delta' is not an estimated parameter"},
           Case{"profile " + id + " -o " + out + " --combination 'a*beta'",
                "--combination: 'a*beta': no term of a linear combination (a number times a parameter) at '*beta'"},
           Case{"profile " + id + " -o " + out + " --combination a-a", "'a-a' has no parameter with a non-zero weight"},
           Case{"profile " + id + " -o " + out + " --combination 0*a", "the weight of 'a' must be a non-zero number"},
           Case{"profile " + id + " -o " + out + " --combination '1e999*a'",
                "the weight 1e999 of 'a' is beyond the range of a double"},
           Case{"profile " + prof + " -o " + out, "is not an identification's results file (kind 'profile'"},
           Case{"profile " + std::string(ATTAIN_SOURCE_DIR) + "/specs/double_integrator.toml -o " + out, "cannot open"},
       }) {
    const CliRun b = run(c.args);
    EXPECT_EQ(b.status, 2) << c.args << "\n" << b.output;
    EXPECT_NE(b.output.find(c.message), std::string::npos) << c.args << "\n" << b.output;
    EXPECT_FALSE(fs::exists(out)) << c.args;
    EXPECT_FALSE(fs::exists(out + ".partial")) << c.args;
  }
  // An existing output is kept unless asked.
  const CliRun again = run("profile " + id + " -o " + prof);
  EXPECT_EQ(again.status, 2) << again.output;
  fs::remove(id);
  fs::remove(prof);
}

// A study's file: its experiments' data come back from the file, and the names of a
// study's unknowns (x0.<state>, sigma.<state>, name@experiment) profile like any parameter.
TEST(ProfileCli, AStudysUnknownsAndCombinationsProfileFromItsFile) {
  const std::string id = temp_path("two.h5"), prof = temp_path("two_prof.h5");
  ASSERT_EQ(run("identify " + std::string(ATTAIN_SOURCE_DIR) + "/specs/identify_robot_two_experiments.toml -o " + id +
                " --threads 2")
                .status,
            0);
  const CliRun r = run("profile " + id + " -o " + prof + " --threads 2 --parameters m_k --combination m_k+m_l");
  ASSERT_EQ(r.status, 0) << r.output;
  const std::vector<double> lo = doubles(prof, "/profile/intervals/lower"),
                            hi = doubles(prof, "/profile/intervals/upper");
  ASSERT_EQ(lo.size(), 2u);
  EXPECT_LT(lo[1], 8.3);  // m_k + m_l = 3.7 + 4.6, which the design determines
  EXPECT_GT(hi[1], 8.3);
  EXPECT_LT(hi[1] - lo[1], 1e-3);
  EXPECT_FALSE(hi[0] - lo[0] < 1.0) << lo[0] << ", " << hi[0];  // m_k alone is not determined: open (NaN) or wide
  fs::remove(id);
  fs::remove(prof);

  // Estimated noise levels and an initial state: each interval holds the truth.
  ASSERT_EQ(run("identify " + std::string(ATTAIN_SOURCE_DIR) + "/specs/identify_budworm_sigma_x0.toml -o " + id +
                " --threads 2")
                .status,
            0);
  const CliRun s = run("profile " + id + " -o " + prof + " --threads 2 --parameters x0.E,sigma.B --combination " +
                       "'sigma.S - 300*x0.E'");
  ASSERT_EQ(s.status, 0) << s.output;
  const std::vector<double> slo = doubles(prof, "/profile/intervals/lower"),
                            shi = doubles(prof, "/profile/intervals/upper");
  ASSERT_EQ(slo.size(), 3u);
  const std::vector<double> truth{0.2, 100.0, 30.0 - 300 * 0.2};
  for (int j = 0; j < 3; ++j) {
    EXPECT_LT(slo[j], truth[j]) << j;
    EXPECT_GT(shi[j], truth[j]) << j;
  }
  fs::remove(id);
  fs::remove(prof);
}

// The identification's integrator as its file names it: by its code through the file's
// /enumerations/integrator (here reversed, and the word beside it wrong), or, in a file
// without the codes, by the word, which must then be one attain knows.
TEST(ProfileCli, TheIntegratorIsReadByItsCodeThroughTheFilesNames) {
  const std::string id = temp_path("integ.h5"), a = temp_path("integ_a.h5"), b = temp_path("integ_b.h5");
  ASSERT_EQ(run("identify " + std::string(ATTAIN_SOURCE_DIR) + "/specs/identify_budworm_B_noise.toml -o " + id +
                " --threads 2")
                .status,
            0);
  const std::string args = " --parameters a --max-steps 3 --threads 2 --ignore-checksum";
  const CliRun ra = run("profile " + id + " -o " + a + args);
  ASSERT_EQ(ra.status, 0) << ra.output;
  const auto rewrite = [&](bool keep_codes) {
    H5::H5File f(id, H5F_ACC_RDWR);
    H5::Group g = f.openGroup("/identify");
    int code = -1;
    g.openAttribute("integrator_code").read(H5::PredType::NATIVE_INT, &code);
    const H5::StrType str(H5::PredType::C_S1, H5T_VARIABLE);
    g.removeAttr("integrator");
    const std::string word = "no_such_integrator";
    g.createAttribute("integrator", str, H5::DataSpace(H5S_SCALAR)).write(str, word);
    H5::Group e = f.openGroup("/enumerations");
    e.unlink("integrator");
    if (!keep_codes) return;
    const std::vector<std::string> reversed{"cvodes_adams", "cvodes_bdf", "dopri5"};  // attain's, backwards
    std::vector<const char*> names;
    for (const std::string& n : reversed) names.push_back(n.c_str());
    const hsize_t n = names.size();
    e.createDataSet("integrator", str, H5::DataSpace(1, &n)).write(names.data(), str);
    const int reversed_code = 2 - code;
    g.openAttribute("integrator_code").write(H5::PredType::NATIVE_INT, &reversed_code);
  };
  rewrite(true);
  const CliRun rb = run("profile " + id + " -o " + b + args);
  ASSERT_EQ(rb.status, 0) << rb.output;
  EXPECT_EQ(doubles(a, "/profile/cost"), doubles(b, "/profile/cost"));
  rewrite(false);
  const CliRun rc = run("profile " + id + " -o " + temp_path("integ_c.h5") + args);
  EXPECT_EQ(rc.status, 2) << rc.output;
  EXPECT_NE(rc.output.find("names the integrator 'no_such_integrator', which this attain does not know (dopri5, "
                           "cvodes_bdf, cvodes_adams)"),
            std::string::npos)
      << rc.output;
  for (const std::string& p : {id, a, b}) fs::remove(p);
}

// A parameter held fixed has no profile.
TEST(ProfileCli, AFixedParameterHasNoProfile) {
  std::ifstream in(std::string(ATTAIN_SOURCE_DIR) + "/specs/identify_budworm_B_noise.toml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  text.replace(text.find("lower = [0.05, 1e-4, 0.1]"), 25, "lower = [0.05, 1e-4, 1.0]");
  text.replace(text.find("upper = [5.0, 1e-2, 10.0]"), 25, "upper = [5.0, 1e-2, 1.0]");
  const std::string spec = temp_path("fixed.toml"), id = temp_path("fixed.h5");
  std::ofstream(spec) << text;
  ASSERT_EQ(run("identify " + spec + " -o " + id + " --threads 2").status, 0);
  const CliRun r = run("profile " + id + " -o " + temp_path("fixed_prof.h5") + " --parameters gamma");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("'gamma' is held fixed (equal bounds): it has no profile"), std::string::npos) << r.output;
  fs::remove(spec);
  fs::remove(id);
}

}  // namespace
