// Sweep specs: a good one parses; each bad one is refused with the key and line.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "engine/errors.hpp"
#include "io/data/observations.hpp"
#include "io/spec/identify_spec.hpp"
#include "io/spec/sweep_spec.hpp"
#include "models/inline/codegen.hpp"
#include "models/registry.hpp"

namespace attain {
namespace {

const char* kGood = R"(model = "double_integrator"
[problem]
x0 = [1.0, 0.0]
target = [0.0, 0.0]
[controls]
intervals = 50
[solver]
method = "cg"
[sweep]
tau_min = 0.5
tau_max = 3.0
points = 8
)";

std::string write_spec(const std::string& text) {
  static int counter = 0;
  const auto path = std::filesystem::temp_directory_path() /
                    ("attain_spec_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++) + ".toml");
  std::ofstream(path) << text;
  return path.string();
}

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return s.replace(pos, from.size(), to);
}

// `read` (a spec reader given the spec's path) refuses `text` with a message holding every
// fragment.
template <class Read>
void expect_read_refuses(Read read, const std::string& text, const std::vector<std::string>& fragments) {
  const std::string path = write_spec(text);
  try {
    read(path);
    ADD_FAILURE() << "accepted:\n" << text;
  } catch (const InputError& e) {
    for (const auto& f : fragments)
      EXPECT_NE(std::string(e.what()).find(f), std::string::npos) << "'" << f << "' not in: " << e.what();
  }
  std::filesystem::remove(path);
}

void expect_rejected(const std::string& text, const std::vector<std::string>& fragments) {
  expect_read_refuses([](const std::string& path) { (void)spec::read_sweep_spec(path, ModelRegistry::builtin()); },
                      text, fragments);
}

// An identification spec, read with its data as `attain identify` reads it.
void expect_study_rejected(const std::string& text, const std::vector<std::string>& fragments) {
  expect_read_refuses([](const std::string& path) { (void)data::read_identify_study(path, ModelRegistry::builtin()); },
                      text, fragments);
}

TEST(SweepSpec, ReadsAGoodSpecWithDefaults) {
  const std::string path = write_spec(kGood);
  const spec::SweepSpec s = spec::read_sweep_spec(path, ModelRegistry::builtin());
  EXPECT_EQ(s.model, "double_integrator");
  EXPECT_EQ(s.text, kGood);
  EXPECT_EQ(s.config.points, 8);
  EXPECT_EQ(s.config.problem.grid.intervals, 50);
  EXPECT_EQ(s.config.solve.method, OptimizerMethod::kThesisCg);
  EXPECT_EQ(s.config.phi_tolerance, 1e-4);
  EXPECT_EQ(s.config.problem.lower, (std::vector<double>{-1.0}));
  std::filesystem::remove(path);
}

TEST(SweepSpec, RejectsAMisspeltKeyWithItsLineAndASuggestion) {
  expect_rejected(replace(kGood, "tau_min", "tau_mim"), {"missing the key 'tau_min'", "'tau_mim' at line 10"});
  expect_rejected(replace(kGood, "[solver]", "[solver]\nmax_iteration = 5"),
                  {"max_iteration", "did you mean 'max_iterations'"});
  expect_rejected(replace(kGood, "model =", "modle = \"x\"\nmodel ="), {"modle", "did you mean 'model'"});
}

TEST(SweepSpec, RejectsAMissingKey) {
  expect_rejected(replace(kGood, "tau_max = 3.0\n", ""), {"[sweep]", "missing the key 'tau_max'"});
  expect_rejected(replace(kGood, "target = [0.0, 0.0]\n", ""), {"[problem]", "'target'"});
}

TEST(SweepSpec, RejectsAWrongVectorLength) {
  expect_rejected(replace(kGood, "x0 = [1.0, 0.0]", "x0 = [1.0, 0.0, 2.0]"),
                  {":3:", "x0", "has 3 values", "states number 2"});
  expect_rejected(replace(kGood, "intervals = 50", "intervals = 50\nlower = [-1, -2]"), {"lower", "has 2 values"});
}

TEST(SweepSpec, RejectsBadSweepRanges) {
  expect_rejected(replace(kGood, "tau_min = 0.5", "tau_min = 3.5"), {"tau_min", "must be below tau_max"});
  expect_rejected(replace(kGood, "points = 8", "points = 1"), {"points", "at least 2"});
  expect_rejected(replace(kGood, "tau_min = 0.5", "tau_min = 0"), {"tau_min", "positive"});
}

TEST(SweepSpec, LocatesTheOptionsOwnChecksAtTheirLine) {
  expect_rejected(replace(kGood, "points = 8", "points = 8\nrefine_to = -1.0"), {":13: [sweep] refine_to", "positive"});
  expect_rejected(replace(kGood, "method = \"cg\"", "method = \"cg\"\nlbfgs_memory = 0"),
                  {":9: [solver] lbfgs_memory: 0 must be at least 1"});
  expect_rejected(replace(kGood, "intervals = 50", "intervals = 50\nsteps_per_interval = 0"),
                  {":7: [controls] steps_per_interval: 0 must be at least 1"});
}

TEST(SweepSpec, RejectsNonFiniteAndMistypedNumbers) {
  expect_rejected(replace(kGood, "tau_max = 3.0", "tau_max = inf"), {":11:", "tau_max", "not a finite number"});
  expect_rejected(replace(kGood, "x0 = [1.0, 0.0]", "x0 = [1.0, nan]"), {"x0[1]", "not a finite number"});
  expect_rejected(replace(kGood, "points = 8", "points = \"eight\""), {"points", "expected an integer"});
}

TEST(SweepSpec, RejectsUnknownModelsParametersAndMethods) {
  expect_rejected(replace(kGood, "double_integrator", "double_integrater"),
                  {":1:", "unknown model 'double_integrater'"});
  expect_rejected(replace(kGood, "[problem]", "[parameters]\nomega = 2\n[problem]"),
                  {"omega", "has no such parameter"});
  expect_rejected(replace(kGood, "method = \"cg\"", "method = \"newton\""),
                  {":8: [solver] method: 'newton' is not one of \"lm\", \"lbfgs\" or \"cg\""});
  expect_rejected(replace(kGood, "[sweep]", "[sweep]\nstrategy = \"random\""), {"strategy", "'random'"});
  expect_rejected(replace(kGood, "[solver]", "[solver]\nstarts = [\"zeros\"]"),
                  {"[solver] starts: 'zeros' is not one of", "\"bang_up_down\""});
}

TEST(SweepSpec, RejectsInvertedBoundsAndBadSyntax) {
  expect_rejected(replace(kGood, "intervals = 50", "intervals = 50\nlower = [2.0]"),
                  {"lower", "control 'u' has lower bound 2 above its upper bound 1"});
  expect_rejected(replace(kGood, "points = 8", "points = = 8"), {"not valid TOML"});
  expect_rejected(replace(kGood, "intervals = 50", "intervals = 0"), {"intervals", "at least 1"});
}

// A megabyte line that is not TOML: its message quotes the line cut to a terminal's width,
// not the megabyte (twice: the line and its caret line).
TEST(SweepSpec, AHugeBadLineIsQuotedShort) {
  const std::string path = write_spec(std::string(1000000, 'x') + "\n");
  try {
    (void)spec::read_sweep_spec(path, ModelRegistry::builtin());
    ADD_FAILURE() << "a line of a million x's was read";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("is not valid TOML"), std::string::npos) << what.substr(0, 300);
    EXPECT_NE(what.find("… (1000005 characters)"), std::string::npos) << what.substr(0, 600);
    EXPECT_LT(what.size(), 2000U);
  }
  std::filesystem::remove(path);
}

// toml11 reads past its buffer on malformed UTF-8 in a literal string (found by
// tests/fuzz/fuzz_spec: a heap overflow under ASan); the bytes are checked first.
TEST(SweepSpec, RejectsBytesThatAreNotUtf8AtTheirLineAndColumn) {
  expect_rejected(replace(kGood, "points = 8",
                          "points = 8\n'\xff\xff\xff"
                          "a' = 1"),
                  {":13: byte 0xff at column 2 is not UTF-8"});
  expect_rejected(replace(kGood, "points = 8", "points = 8 # \xc3"), {"byte 0xc3", "not UTF-8"});      // cut short
  expect_rejected(replace(kGood, "points = 8", "points = 8 # \xc0\xaf"), {"byte 0xc0", "not UTF-8"});  // overlong
  expect_rejected(replace(kGood, "points = 8", "points = 8 # \xed\xa0\x80"),
                  {"byte 0xed", "not UTF-8"});  // a surrogate
  // UTF-8 itself is welcome, in comments and strings.
  const std::string path = write_spec(replace(kGood, "points = 8", "points = 8  # τ ∈ [0.5, 3] s, 🤖"));
  EXPECT_EQ(spec::read_sweep_spec(path, ModelRegistry::builtin()).config.points, 8);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace attain

namespace attain {
namespace {

const char* kIdentify = R"(model = "harmonic_oscillator"
[problem]
x0 = [1.0, 0.0]
[input]
kind = "constant"
value = [0.5]
[data]
file = "DATA"
[estimate]
names = ["omega"]
lower = [0.5]
upper = [2.0]
scale = ["log"]
[multistart]
starts = 4
)";

const char* kCsv = "t,x1,x2\n0.5,0.9,-0.4\n1.0,0.7,-0.8\n1.5,0.4,-1.0\n";

void expect_identify_rejected(std::string spec_text, const std::string& csv,
                              const std::vector<std::string>& fragments) {
  const std::string data = write_spec(csv);
  spec_text.replace(spec_text.find("DATA"), 4, data);
  SCOPED_TRACE("data:\n" + csv);
  expect_study_rejected(spec_text, fragments);
  std::filesystem::remove(data);
}

TEST(IdentifySpec, ReadsAGoodSpecWithACsvFile) {
  const std::string data = write_spec(kCsv);
  std::string text = kIdentify;
  text.replace(text.find("DATA"), 4, data);
  const std::string path = write_spec(text);
  const spec::IdentifySpec s = data::read_identify_study(path, ModelRegistry::builtin());
  EXPECT_EQ(s.config.problem.experiments[0].data.t, (std::vector<double>{0.5, 1.0, 1.5}));
  EXPECT_EQ(s.config.problem.estimated[0].scale, ParameterScale::kLog);
  EXPECT_EQ(s.config.starts, 4);
  std::filesystem::remove(path);
  std::filesystem::remove(data);
}

// Reading a spec only says where its data are: no file is opened and nothing is
// synthesised until load_data, which then names the file; an inline model is built by
// the registry's loader, and one without a loader (the built-in registry) refuses it.
TEST(IdentifySpec, ReadingTouchesNoDataAndBuildsNoModel) {
  std::string text = kIdentify;
  const std::string missing = (std::filesystem::temp_directory_path() / "attain_no_such_data.csv").string();
  text.replace(text.find("DATA"), 4, missing);
  const std::string path = write_spec(text);
  spec::IdentifySpec s = spec::read_identify_spec(path, ModelRegistry::builtin());
  EXPECT_EQ(s.data.at(0).file, missing);
  EXPECT_TRUE(s.config.problem.experiments[0].data.t.empty());
  try {
    data::load_data(s);
    ADD_FAILURE() << "loaded a missing file";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot read '" + missing + "'"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);

  // Synthesised data: the times are read, the values made by load_data.
  const std::string synth = write_spec(R"(model = "harmonic_oscillator"
[problem]
x0 = [1.0, 0.0]
[input]
kind = "constant"
value = [0.5]
[data]
t_end = 2.0
samples = 4
[estimate]
names = ["omega"]
lower = [0.5]
upper = [2.0]
)");
  spec::IdentifySpec t = spec::read_identify_spec(synth, ModelRegistry::builtin());
  EXPECT_EQ(t.config.problem.experiments[0].data.t, (std::vector<double>{0.5, 1.0, 1.5, 2.0}));
  EXPECT_TRUE(t.config.problem.experiments[0].data.y.empty());
  data::load_data(t);
  EXPECT_EQ(t.config.problem.experiments[0].data.y.size(), 8u);
  std::filesystem::remove(synth);

  const std::string inline_spec = write_spec(R"(description = "x' = -k x"
[model]
name = "decay_without_loader"
states = ["x"]
parameters = {k = 1.0}
rhs = ["-k * x"]
[problem]
x0 = [1.0]
[data]
t_end = 1.0
samples = 2
[estimate]
names = ["k"]
lower = [0.1]
upper = [2.0]
)");
  try {
    (void)spec::read_identify_spec(inline_spec, ModelRegistry::builtin());
    ADD_FAILURE() << "built an inline model without a loader";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("this program builds no inline models"), std::string::npos) << e.what();
  }
  std::filesystem::remove(inline_spec);
}

TEST(IdentifySpec, RejectsBadData) {
  expect_identify_rejected(kIdentify, "t,x1,x2\n0.5,inf,-0.4\n", {"x1", "not a finite number"});
  expect_identify_rejected(kIdentify, "t,x1,x2\nnan,0.5,-0.4\n", {" t: 'nan' is not a finite number"});
  expect_identify_rejected(kIdentify, "t,x1,x2\n0.5,,\n", {"observe nothing", "missing (NaN)"});
  expect_identify_rejected(kIdentify, "t,x1,x2\n0.5,0.9,-0.4\n0.5,0.7,-0.8\n", {"data times must increase"});
  expect_identify_rejected(kIdentify, "t,x1,velocity\n0.5,0.9,-0.4\n", {"header", "needs 't,x1,x2'"});
  expect_identify_rejected(kIdentify, "t,x1,x2\n0.5,0.9\n", {":2:", "2 columns"});
}

TEST(IdentifySpec, RejectsBadParametersAndStarts) {
  std::string s = kIdentify;
  expect_identify_rejected(replace(s, "names = [\"omega\"]", "names = [\"omgea\"]"), kCsv, {"no parameter 'omgea'"});
  expect_identify_rejected(replace(s, "lower = [0.5]", "lower = [3.0]"), kCsv,
                           {"lower bound 3 above its upper bound 2"});
  expect_identify_rejected(replace(s, "lower = [0.5]", "lower = [0.0]"), kCsv, {"log scale", "must be positive"});
  expect_identify_rejected(replace(s, "starts = 4", "starts = 0"), kCsv, {"starts", "at least 1"});
  expect_identify_rejected(replace(s, "scale = [\"log\"]", "scale = [\"logarithmic\"]"), kCsv, {"'logarithmic'"});
}

TEST(IdentifySpec, ReadsAndChecksTheIntegratorChoice) {
  const std::string data = write_spec(kCsv);
  std::string text = std::string(kIdentify) + "[cvodes]\nmethod = \"adams\"\niteration = \"fixed_point\"\n";
  text.replace(text.find("DATA"), 4, data);
  const std::string path = write_spec(text);
  const spec::IdentifySpec good = data::read_identify_study(path, ModelRegistry::builtin());
  EXPECT_FALSE(good.config.problem.cvodes.bdf);
  EXPECT_FALSE(good.config.problem.cvodes.newton);
  std::filesystem::remove(path);
  std::filesystem::remove(data);
  expect_identify_rejected(std::string(kIdentify) + "[cvodes]\niteration = \"functional\"\n", kCsv,
                           {"iteration", ":17:", "newton", "fixed_point"});
  // [integrator]: Dormand–Prince, or CVODES by name; not beside [cvodes].
  std::string d5 = std::string(kIdentify) + "[integrator]\nmethod = \"dopri5\"\nrtol = 1e-9\n";
  d5.replace(d5.find("DATA"), 4, write_spec(kCsv));
  const std::string d5_path = write_spec(d5);
  const spec::IdentifySpec fast = data::read_identify_study(d5_path, ModelRegistry::builtin());
  EXPECT_TRUE(fast.config.problem.cvodes.dopri5);
  EXPECT_EQ(fast.config.problem.cvodes.rtol, 1e-9);
  std::filesystem::remove(d5_path);
  expect_identify_rejected(
      std::string(kIdentify) + "[integrator]\nmethod = \"rk45\"\n", kCsv,
      {"[integrator] method: 'rk45' is not one of \"dopri5\", \"cvodes_bdf\" or \"cvodes_adams\""});
  expect_identify_rejected(std::string(kIdentify) + "[integrator]\nmethod = \"dopri5\"\n[cvodes]\nrtol = 1e-8\n", kCsv,
                           {"[integrator] and [cvodes] both choose the integrator"});
  expect_identify_rejected(std::string(kIdentify) + "[integrator]\nrtol = -1.0\n", kCsv, {"rtol", "must be positive"});
}

// No integrator named: the model's stiffness chooses (kIdentify's model is the
// oscillator, declared non-stiff); [cvodes] is CVODES; an inline model is BDF
// unless it says `stiff = false`.
TEST(IdentifySpec, TheModelChoosesTheIntegratorWhenTheSpecNamesNone) {
  auto read = [](std::string text) {
    text.replace(text.find("DATA"), 4, write_spec(kCsv));
    const std::string path = write_spec(text);
    spec::IdentifySpec s = data::read_identify_study(path, ModelRegistry::builtin());
    std::filesystem::remove(path);
    return s;
  };
  const spec::IdentifySpec plain = read(kIdentify);
  EXPECT_TRUE(plain.config.problem.cvodes.dopri5);
  EXPECT_TRUE(plain.integrator_from_model);
  EXPECT_EQ(spec::integrator_name(plain.config.problem.cvodes), "dopri5");
  const spec::IdentifySpec tolerance_only = read(std::string(kIdentify) + "[integrator]\nrtol = 1e-9\n");
  EXPECT_TRUE(tolerance_only.config.problem.cvodes.dopri5);
  EXPECT_FALSE(tolerance_only.integrator_from_model);
  const spec::IdentifySpec cvodes = read(std::string(kIdentify) + "[cvodes]\nrtol = 1e-9\n");
  EXPECT_EQ(spec::integrator_name(cvodes.config.problem.cvodes), "cvodes_bdf");
  EXPECT_EQ(ModelRegistry::builtin().create("budworm")->info().stiffness, Stiffness::kNonStiff);
}

TEST(InlineModelSpec, StiffChoosesTheStiffnessAndNothingElseIsAccepted) {
  inline_model::InlineModel m;
  m.name = "decay";
  m.spec_path = "decay.toml";
  m.states = {{"x", "1", ""}};
  m.rhs = {{"-x", 1, 1}};
  EXPECT_EQ(inline_model::generate_model_source(m).find("i.stiffness"), std::string::npos);
  m.stiffness = Stiffness::kStiff;
  EXPECT_NE(inline_model::generate_model_source(m).find("i.stiffness = ::attain::Stiffness::kStiff;"),
            std::string::npos);
}

// A literal beyond a double's range (toml11 reads it as ±DBL_MAX, silently) in an inline
// model's parameters or control bounds is refused at its key, as in the rest of a spec.
TEST(InlineModelSpec, NumbersBeyondADoubleAreRefusedAtTheirKey) {
  const std::string model = R"([model]
name = "decay_range"
states = ["x"]
controls = [{name = "u", lower = LOWER, upper = 1.0}]
parameters = {k = K}
rhs = ["-k * x + u"]
)";
  const auto rejected = [&](const std::string& lower, const std::string& k, const std::string& where) {
    std::string text = replace(replace(model, "LOWER", lower), "K", k) + "[sweep]\ntau_min = 0.1\ntau_max = 1.0\n";
    const std::string path = write_spec(text);
    try {
      (void)spec::read_sweep_spec(path, ModelRegistry::builtin());
      ADD_FAILURE() << "accepted " << lower << ", " << k;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(where + ": is beyond the range of a double"), std::string::npos) << e.what();
    }
    std::filesystem::remove(path);
  };
  rejected("-1.0", "1e999", "parameters.k");
  rejected("-1e999", "1.0", "controls.lower");
}

// Every range is checked by the options' own validate(), and the reader puts the
// file, line and key on it: the identification [solver] table too, which once
// was not range-checked.
TEST(IdentifySpec, RangeChecksTheSolverTableAtItsLine) {
  const std::string s = std::string(kIdentify) + "[solver]\nmethod = \"lbfgs\"\nmax_iterations = 0\n";
  expect_identify_rejected(s, kCsv, {":18: [solver] max_iterations: 0 must be at least 1"});
  const std::string t = std::string(kIdentify) + "[solver]\ncost_change_tolerance = -1.0\n";
  expect_identify_rejected(t, kCsv, {":17: [solver] cost_change_tolerance", "non-negative"});
  const std::string u = std::string(kIdentify) + "[solver]\nmethod = \"bfgs\"\n";
  expect_identify_rejected(u, kCsv, {":17: [solver] method: 'bfgs' is not one of \"lm\", \"lbfgs\" or \"cg\""});
}

TEST(IdentifySpec, RejectsEveryMisspeltEnumeratedValueListingTheAllowedOnes) {
  std::string s = kIdentify;
  // `form = "intgral"` once silently meant "sum".
  expect_identify_rejected(replace(s, "file = \"DATA\"", "file = \"DATA\"\nform = \"intgral\""), kCsv,
                           {"[data] form: 'intgral' is not one of \"sum\" or \"integral\""});
  expect_identify_rejected(replace(s, "starts = 4", "starts = 4\nsampler = \"halton\""), kCsv,
                           {"[multistart] sampler: 'halton' is not one of \"sobol\", \"lhs\" or \"uniform\""});
  expect_identify_rejected(replace(s, "kind = \"constant\"", "kind = \"step\""), kCsv,
                           {"[input] kind: 'step' is not one of"});
  expect_identify_rejected(std::string(kIdentify) + "[cvodes]\nmethod = \"rk45\"\n", kCsv,
                           {"[cvodes] method: 'rk45' is not one of \"bdf\" or \"adams\""});
}

TEST(IdentifySpec, RejectsAParameterNamedTwiceAndBadTolerances) {
  std::string s = kIdentify;
  s = replace(s, "names = [\"omega\"]", "names = [\"omega\", \"omega\"]");
  s = replace(s, "lower = [0.5]", "lower = [0.5, 0.5]");
  s = replace(s, "upper = [2.0]", "upper = [2.0, 2.0]");
  s = replace(s, "scale = [\"log\"]", "scale = [\"log\", \"log\"]");
  expect_identify_rejected(s, kCsv, {"[estimate] names", "'omega' is named twice"});
  expect_identify_rejected(std::string(kIdentify) + "[cvodes]\nrtol = 0.0\n", kCsv, {":17: [cvodes] rtol", "positive"});
  expect_identify_rejected(replace(kIdentify, "starts = 4", "starts = 4\ndistance_tolerance = -0.5"), kCsv,
                           {"[multistart] distance_tolerance", "non-negative"});
}

const char* kStudy = R"(model = "harmonic_oscillator"
[[experiment]]
name = "slow"
x0 = [1.0, 0.0]
[experiment.input]
kind = "constant"
value = [0.0]
[experiment.data]
t_end = 2.0
samples = 4
[[experiment]]
name = "pushed"
x0 = [0.0, 0.5]
[experiment.parameters]
omega = 1.5
[experiment.input]
kind = "constant"
value = [0.5]
[experiment.data]
t_end = 3.0
samples = 6
weights = [1.0, 0.0]
[noise]
model = "gaussian"
sigma = [0.1, 0.1]
[estimate]
names = ["omega@slow", "x0.x1@pushed", "sigma.x1"]
lower = [0.5, -1.0, 0.01]
upper = [2.0, 1.0, 1.0]
scale = ["log", "linear", "log"]
)";

TEST(IdentifySpec, ReadsAStudyOfExperiments) {
  const std::string path = write_spec(kStudy);
  const spec::IdentifySpec s = data::read_identify_study(path, ModelRegistry::builtin());
  std::filesystem::remove(path);
  const IdentificationProblemData& d = s.config.problem;
  ASSERT_EQ(d.experiments.size(), 2u);
  EXPECT_EQ(d.experiments[1].name, "pushed");
  EXPECT_EQ(d.experiments[1].x0, (std::vector<double>{0.0, 0.5}));
  EXPECT_EQ(d.experiments[1].parameters[0], 1.5);  // its own omega
  EXPECT_EQ(d.experiments[0].parameters[0], d.parameters[0]);
  EXPECT_EQ(d.experiments[1].data.t.size(), 6u);
  EXPECT_EQ(d.experiments[1].data.y.size(), 12u);
  EXPECT_EQ(d.experiments[1].data.weights, (std::vector<double>{1.0, 0.0}));
  EXPECT_EQ(d.experiments[1].data.noise.kind, NoiseKind::kGaussian);
  ASSERT_EQ(d.estimated.size(), 3u);
  EXPECT_EQ(d.estimated[0].experiment, 0);
  EXPECT_EQ(d.estimated[0].quantity, EstimatedQuantity::kParameter);
  EXPECT_EQ(d.estimated[1].quantity, EstimatedQuantity::kInitialState);
  EXPECT_EQ(d.estimated[1].experiment, 1);
  EXPECT_EQ(d.estimated[2].quantity, EstimatedQuantity::kNoiseSigma);
  EXPECT_EQ(d.estimated[2].experiment, -1);
  // The pushed experiment's x(t) under its own omega = 1.5 from its own x0: x1 = 0.5/1.5 sin(1.5 t) + 0.5/1.5² (1 −
  // cos 1.5 t).
  const double t = 3.0, w = 1.5;
  EXPECT_NEAR(d.experiments[1].data.y[5 * 2], 0.5 / w * std::sin(w * t) + 0.5 / (w * w) * (1 - std::cos(w * t)), 1e-9);
  EXPECT_NE(s.data_source.find("slow: synthesized"), std::string::npos) << s.data_source;
}

TEST(IdentifySpec, RefusesABadStudyNamingTheKey) {
  expect_study_rejected(replace(kStudy, "\"omega@slow\"", "\"omega@fast\""),
                        {"[estimate] names", "'omega@fast': the study has no experiment 'fast'", "slow, pushed"});
  expect_study_rejected(replace(kStudy, "\"x0.x1@pushed\"", "\"x0.x9@pushed\""),
                        {"model 'harmonic_oscillator' has no state 'x9'", "its states: x1, x2"});
  expect_study_rejected(replace(kStudy, "name = \"pushed\"", "name = \"slow\""), {"two experiments are named 'slow'"});
  expect_study_rejected(replace(kStudy, "name = \"pushed\"", "name = \"pushed on\""), {"'pushed on' is not a name"});
  expect_study_rejected(replace(kStudy, "name = \"pushed\"", "name = \"attributes\""),
                        {"'attributes' is the results file's own name"});
  expect_study_rejected(replace(kStudy, "[noise]", "[problem]\nx0 = [1.0, 0.0]\n[noise]"),
                        {"a study of [[experiment]] tables gives each experiment its own x0"});
  expect_study_rejected(
      replace(replace(kStudy, "model = \"gaussian\"", "model = \"least_squares\""), "sigma = [0.1, 0.1]", ""),
      {"'sigma.x1' estimates a noise level", "[noise] model = \"gaussian\""});
  // Found by the problem after reading, located at the experiment's own line.
  expect_study_rejected(replace(kStudy, "x0 = [0.0, 0.5]", "x0 = [0.0, 0.5, 1.0]"), {":13:", "[experiment[1]] x0"});
  expect_study_rejected(replace(kStudy, "samples = 6", "samples = 6\nsample = 7"),
                        {"[experiment[1].data]", "did you mean 'samples'"});
  // A shared estimate would replace the pushed experiment's own omega.
  expect_study_rejected(replace(kStudy, "\"omega@slow\"", "\"omega\""),
                        {"'omega' is estimated for every experiment, but experiment 'pushed' sets its own value",
                         "estimate 'omega@pushed'"});
  // A one-experiment spec has no experiment to name.
  const std::string data = write_spec(kCsv);
  std::string single = replace(kIdentify, "DATA", data);
  expect_study_rejected(replace(single, "names = [\"omega\"]", "names = [\"omega@a\"]"),
                        {"names an experiment, but the spec has one ([problem])"});
  std::filesystem::remove(data);
}

// "a+b" is one unknown in several places: the first is where it acts, the others `also`.
TEST(IdentifySpec, ReadsAnUnknownOfSeveralPlaces) {
  const std::string path =
      write_spec(replace(kStudy, "names = [\"omega@slow\", \"x0.x1@pushed\", \"sigma.x1\"]",
                         "names = [\"omega@slow\", \"x0.x1@pushed+x0.x2@slow\", \"sigma.x1+sigma.x2\"]"));
  const spec::IdentifySpec s = data::read_identify_study(path, ModelRegistry::builtin());
  std::filesystem::remove(path);
  const IdentificationProblemData& d = s.config.problem;
  ASSERT_EQ(d.estimated.size(), 3u);
  EXPECT_EQ(d.estimated[1].name, "x0.x1@pushed+x0.x2@slow");
  EXPECT_EQ(d.estimated[1].experiment, 1);
  ASSERT_EQ(d.estimated[1].also.size(), 1u);
  EXPECT_EQ(d.estimated[1].also[0].quantity, EstimatedQuantity::kInitialState);
  EXPECT_EQ(d.estimated[1].also[0].index, 1);
  EXPECT_EQ(d.estimated[1].also[0].experiment, 0);
  ASSERT_EQ(d.estimated[2].also.size(), 1u);
  EXPECT_EQ(d.estimated[2].also[0].quantity, EstimatedQuantity::kNoiseSigma);
  EXPECT_EQ(d.estimated[2].also[0].index, 1);
  // A noise level and a state are not one unknown; "a+" names nothing after the '+'.
  expect_study_rejected(replace(kStudy, "\"sigma.x1\"]", "\"sigma.x1+x0.x2\"]"),
                        {"'sigma.x1+x0.x2' joins a noise level with a parameter or state"});
  expect_study_rejected(replace(kStudy, "\"sigma.x1\"]", "\"sigma.x1+\"]"), {"an empty name around '+'"});
  expect_study_rejected(replace(kStudy, "\"sigma.x1\"]", "\"sigma.x1+sigma.x1\"]"),
                        {"'sigma.x1+sigma.x1' names the same unknown twice in one experiment"});
}

// Missing values in a CSV (an empty cell, NA, nan) are NaN, and no residual; a state compared
// on a log scale is named by [noise] transformation.
TEST(IdentifySpec, ReadsMissingValuesAndTransformations) {
  const std::string data = write_spec("t,x1,x2\n0.5,0.9,\r\n1.0,NA,-0.8\n1.5,0.4,nan\n2.0,0.3,-0.9\n");
  std::string text = replace(kIdentify, "DATA", data);
  const std::string path = write_spec(text);
  const spec::IdentifySpec s = data::read_identify_study(path, ModelRegistry::builtin());
  const Observations& o = s.config.problem.experiments[0].data;
  ASSERT_EQ(o.y.size(), 8u);
  EXPECT_TRUE(std::isnan(o.y[1]) && std::isnan(o.y[2]) && std::isnan(o.y[5]));
  EXPECT_EQ(o.y[6], 0.3);
  EXPECT_EQ(IdentificationProblem(s.config.problem).num_residuals(), 5);
  std::filesystem::remove(path);
  // Written back, a missing value is an empty cell.
  const std::string written = write_spec("");
  data::write_observations_csv(written, o, s.config.problem.model->info());
  std::ifstream in(written);
  const std::string back((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(back.find("0.5,0.9,\n1,,-0.8\n"), std::string::npos) << back;
  std::filesystem::remove(written);

  const std::string gauss = replace(text, "[multistart]",
                                    "[noise]\nmodel = \"gaussian\"\nsigma = [0.1, 0.1]\n"
                                    "transformation = [\"log10\", \"lin\"]\n[multistart]");
  const std::string gpath = write_spec(gauss);
  const spec::IdentifySpec g = data::read_identify_study(gpath, ModelRegistry::builtin());
  std::filesystem::remove(gpath);
  EXPECT_EQ(g.config.problem.experiments[0].data.noise.transformation,
            (std::vector<Transformation>{Transformation::kLog10, Transformation::kLinear}));
  expect_study_rejected(replace(gauss, "[\"log10\", \"lin\"]", "[\"log10\"]"),
                        {"[noise] transformation", "has 1 values; model 'harmonic_oscillator' has 2 states"});
  expect_study_rejected(replace(gauss, "[\"log10\", \"lin\"]", "[\"log2\", \"lin\"]"), {"transformation", "log10"});
  // x2 is negative: no log of it.
  expect_study_rejected(replace(gauss, "[\"log10\", \"lin\"]", "[\"lin\", \"log\"]"),
                        {"is not positive, so it has no log (noise.transformation)"});
  std::filesystem::remove(data);
}

}  // namespace
}  // namespace attain
