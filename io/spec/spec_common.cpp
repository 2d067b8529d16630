#include "io/spec/spec_common.hpp"

#include "engine/errors.hpp"
#include "io/spec/inline_model_spec.hpp"

namespace attain::spec {

namespace {

// `model = "libpendulum.so"` or a path: a model library rather than a model's name.
bool names_a_library(const std::string& model) {
  return model.find('/') != std::string::npos || (model.size() > 3 && model.compare(model.size() - 3, 3, ".so") == 0);
}

// A library named by a spec, relative to the spec's folder.
std::string library_path(const std::string& path, const std::string& spec_path) {
  const auto slash = spec_path.find_last_of('/');
  return path.front() != '/' && slash != std::string::npos ? spec_path.substr(0, slash + 1) + path : path;
}

ModelPtr load_library_model(const std::string& full, const ModelRegistry& registry) {
  ModelPtr model = registry.load_library(full);
  if (registry.contains(model->name()) && registry.origin(model->name()) == "built-in")
    throw InputError("the library '" + full + "' defines '" + model->name() +
                     "', which is the name of a built-in model: rename it");
  return model;
}

}  // namespace

SpecHeader read_spec_header(TableReader& root, const ModelRegistry& registry) {
  SpecHeader h;
  if (root.is_table("model")) {
    auto table = root.table("model");
    h.model = read_inline_model(*table, registry);
  } else {
    const std::string name = root.string("model");
    try {
      if (names_a_library(name)) {
        h.model_library = library_path(name, root.file());
        h.model = load_library_model(h.model_library, registry);
      } else {
        h.model = registry.create(name);
      }
    } catch (const InputError& e) {
      throw InputError(root.where("model") + ": " + e.what());
    }
  }
  (void)root.string_or("description", "");
  h.parameters = h.model->info().default_parameters();
  if (auto params = root.table("parameters")) read_parameter_overrides(*params, h.model->info(), h.parameters);
  return h;
}

ModelPtr read_spec_model(const std::string& path, const ModelRegistry& registry) {
  SpecFile file(path);
  TableReader root = file.root();
  return read_spec_header(root, registry).model;
}

std::vector<std::string> read_solver_table(TableReader& solver, OptimizerMethod& method, OptimizerOptions& o) {
  method = parse_optimizer_method(solver.choice("method", {"lm", "lbfgs", "cg"}, std::string(to_string(method))));
  o.max_iterations = solver.integer_or("max_iterations", o.max_iterations);
  o.max_evaluations = solver.integer_or("max_evaluations", o.max_evaluations);
  o.cost_change_tolerance = solver.number_or("cost_change_tolerance", o.cost_change_tolerance);
  o.projected_gradient_tolerance = solver.number_or("projected_gradient_tolerance", o.projected_gradient_tolerance);
  o.cost_floor = solver.number_or("cost_floor", o.cost_floor);
  o.lbfgs_memory = solver.integer_or("lbfgs_memory", o.lbfgs_memory);
  return {"method",     "max_iterations", "max_evaluations", "cost_change_tolerance", "projected_gradient_tolerance",
          "cost_floor", "lbfgs_memory"};
}

void read_parameter_overrides(TableReader& table, const ModelInfo& info, std::vector<double>& p,
                              const ObservationFunction* h, std::vector<double>* q) {
  for (const auto& [name, value] : table.all_numbers()) {
    const int own = h != nullptr && q != nullptr ? h->parameter_index(name) : -1;
    if (own >= 0) {
      (*q)[static_cast<std::size_t>(own)] = value;
      continue;
    }
    const int idx = info.parameter_index(name);
    if (idx < 0) {
      std::string known;
      for (const auto& k : info.parameters) known += (known.empty() ? "" : ", ") + k.name;
      if (h != nullptr)
        for (const auto& k : h->parameters()) known += (known.empty() ? "" : ", ") + k.name;
      throw InputError(table.where(name) + ": model '" + info.name + "' has no such parameter (its parameters" +
                       (h != nullptr ? " and the observables'" : "") + ": " + (known.empty() ? "none" : known) + ")");
    }
    p[static_cast<std::size_t>(idx)] = value;
  }
}

void require_length(TableReader& t, const std::string& key, const std::vector<double>& v, int expected,
                    const std::string& what) {
  if (static_cast<int>(v.size()) != expected)
    throw InputError(t.where(key) + ": has " + std::to_string(v.size()) + " values, but " + what + " number " +
                     std::to_string(expected));
}

}  // namespace attain::spec
