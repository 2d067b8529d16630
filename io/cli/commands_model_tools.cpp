// `attain build-model` and `attain check-model`: a model of one's own, built into
// a library, and any model's derivatives checked against finite differences.
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include "engine/errors.hpp"
#include "io/cli/commands.hpp"
#include "io/cli/model_libraries.hpp"
#include "io/store/output_file.hpp"
#include "io/models/model_builder.hpp"
#include "io/cli/petab_study.hpp"
#include "io/petab/petab_problem.hpp"
#include "io/spec/spec_common.hpp"
#include "models/model_check.hpp"
#include "models/plugin_loader.hpp"

namespace attain::cli {

namespace {

void run_build_model(const std::string& source, const std::string& output) {
  store::refuse_output_over_inputs(output, {source});
  model_build::build_library(source, output);
  // Load what was built, so that a library attain cannot use is reported now, and not
  // left behind: no run could load it.
  ModelPtr model;
  try {
    model = load_model_library(output, model_build::this_build());
    if (ModelRegistry::builtin().contains(model->name()))
      throw InputError("model library '" + output + "' defines the model '" + model->name() +
                       "', which is the name of a built-in model: no run could load it; give the model a name of "
                       "its own in its info()");
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove(output, ec);
    throw;
  }
  const ModelInfo& i = model->info();
  std::cout << "built " << output << ": model '" << i.name << "' (" << i.num_states() << " states, " << i.num_controls()
            << " controls, " << i.num_parameters() << " parameters)\n"
            << "  use it with: model = \"" << output << "\" in a spec, or --models " << output << '\n';
}

void run_check_model(const std::string& name, const std::vector<std::string>& libraries, int points) {
  const ModelRegistry registry = command_registry(libraries);
  // A spec: the model it names or defines (an inline model is compiled, or taken from the cache).
  const auto ends_with = [&](const std::string& suffix) {
    return name.size() > suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0;
  };
  const bool is_spec = ends_with(".toml");
  // An SBML model (or a PEtab problem's): turned into an inline model and compiled as `attain petab` does.
  const bool is_sbml = ends_with(".xml") || ends_with(".sbml");
  const bool is_petab = is_petab_problem(name);
  ModelPtr model;
  if (is_sbml || is_petab) {
    const petab::SbmlModel sbml = is_sbml ? petab::read_sbml(name) : petab::read_petab(name).sbml;
    model = registry.build_inline(inline_model::generate_model_source(sbml.model), sbml.model.name);
  } else {
    model = is_spec ? spec::read_spec_model(name, registry) : registry.create(name);
  }
  const std::string origin = is_spec || is_sbml || is_petab ? "from " + name : registry.origin(name);
  const ModelCheckReport report = check_model(model, points);
  std::cout << "derivatives of " << model->name() << " (" << origin << ") against central differences, at " << points
            << " random points; tolerance: 10 x (Richardson truncation estimate + rounding)\n";
  std::cout << "  " << std::left << std::setw(24) << "check" << std::right << std::setw(9) << "entries" << std::setw(13)
            << "max error" << std::setw(13) << "tolerance" << std::setw(12) << "error/tol"
            << "  result\n";
  for (const DerivativeCheck& c : report.checks) {
    std::ostringstream row;
    row << "  " << std::left << std::setw(24) << c.what << std::right << std::setw(9) << c.compared << std::setw(13)
        << std::setprecision(3) << c.max_error << std::setw(13) << c.max_allowed << std::setw(12) << c.worst_ratio
        << "  " << (c.passed ? "ok" : "FAILED");
    std::cout << row.str() << (c.passed || c.note.empty() ? "" : "  (" + c.note + ")") << '\n';
  }
  std::cout << (report.passed() ? "all derivatives agree\n" : "some derivatives disagree\n");
  if (!report.passed()) throw ExitCode{kExitNumericalError};
}

}  // namespace

void add_model_tools_commands(CLI::App& app) {
  auto source = std::make_shared<std::string>();
  auto output = std::make_shared<std::string>();
  auto* build = app.add_subcommand("build-model",
                                   "Build a model written in one C++ file (the struct form of models/*.hpp and "
                                   "ATTAIN_MODEL(Struct), see models/plugin.hpp) into a library attain loads.");
  build->add_option("source", *source, "The model's C++ file")->required();
  build->add_option("-o,--output", *output, "The library to write, e.g. libpendulum.so")->required();
  build->footer(
      "Example:\n  attain build-model examples/pendulum.cpp -o examples/libpendulum.so\n"
      "  attain sweep examples/pendulum_sweep.toml -o pendulum.h5   # model = \"libpendulum.so\", next to the spec");
  build->callback([source, output] { run_build_model(*source, *output); });

  auto name = std::make_shared<std::string>();
  auto libraries = std::make_shared<std::vector<std::string>>();
  auto points = std::make_shared<int>(5);
  auto* check = app.add_subcommand(
      "check-model", "Check a model's AD Jacobians and its RK4 adjoint gradient against finite differences.");
  check
      ->add_option("model", *name,
                   "A model's name (see 'attain models'), a spec (.toml) whose model to check, an SBML model (.xml) "
                   "or a PEtab problem (.yaml) whose SBML model to check")
      ->required();
  check->add_option("--points", *points, "Random points to check at (default 5)");
  add_models_option(check, *libraries);
  check->footer(
      "Exit code 0 when every derivative agrees, 1 otherwise.\nExample:\n  attain check-model two_link_arm\n"
      "  attain check-model damped_pendulum --models libpendulum.so\n  attain check-model examples/rayleigh.toml\n"
      "  attain check-model tests/petab/sbml_features.xml");
  check->callback([name, libraries, points] {
    // Each point differentiates the model and an RK4 adjoint by finite differences (some
    // milliseconds): 100000 points are minutes already.
    if (*points < 1 || *points > 100000)
      throw InputError("--points", std::to_string(*points) + " must be between 1 and 100000");
    run_check_model(*name, *libraries, *points);
  });
}

}  // namespace attain::cli
