#include "io/spec/spec_common.hpp"

#include "engine/errors.hpp"

namespace attain::spec {

SpecHeader read_spec_header(TableReader& root, const ModelRegistry& registry) {
  SpecHeader h;
  const std::string name = root.string("model");
  try {
    h.model = registry.create(name);
  } catch (const InputError& e) {
    throw InputError(root.where("model") + ": " + e.what());
  }
  (void)root.string_or("description", "");
  h.parameters = h.model->info().default_parameters();
  if (auto params = root.table("parameters")) read_parameter_overrides(*params, h.model->info(), h.parameters);
  return h;
}

std::vector<std::string> read_solver_table(TableReader& solver, OptimizerMethod& method, OptimizerOptions& o) {
  method = parse_optimizer_method(solver.choice("method", {"lm", "lbfgs", "cg"}, std::string(to_string(method))));
  o.max_iterations = solver.integer_or("max_iterations", o.max_iterations);
  o.max_evaluations = solver.integer_or("max_evaluations", o.max_evaluations);
  o.cost_change_tolerance = solver.number_or("cost_change_tolerance", o.cost_change_tolerance);
  o.projected_gradient_tolerance = solver.number_or("projected_gradient_tolerance", o.projected_gradient_tolerance);
  o.cost_floor = solver.number_or("cost_floor", o.cost_floor);
  o.lbfgs_memory = solver.integer_or("lbfgs_memory", o.lbfgs_memory);
  return {"method", "max_iterations", "max_evaluations", "cost_change_tolerance", "projected_gradient_tolerance",
          "cost_floor", "lbfgs_memory"};
}

void read_parameter_overrides(TableReader& table, const ModelInfo& info, std::vector<double>& p) {
  for (const auto& [name, value] : table.all_numbers()) {
    const int idx = info.parameter_index(name);
    if (idx < 0) {
      std::string known;
      for (const auto& q : info.parameters) known += (known.empty() ? "" : ", ") + q.name;
      throw InputError(table.where(name) + ": model '" + info.name + "' has no such parameter (its parameters: " +
                       (known.empty() ? "none" : known) + ")");
    }
    p[idx] = value;
  }
}

void require_length(TableReader& t, const std::string& key, const std::vector<double>& v,
                    int expected, const std::string& what) {
  if (static_cast<int>(v.size()) != expected)
    throw InputError(t.where(key) + ": has " + std::to_string(v.size()) + " values, but " + what +
                     " number " + std::to_string(expected));
}

}  // namespace attain::spec
