#include "io/spec/spec_common.hpp"

#include "engine/errors.hpp"

namespace attain::spec {

ModelPtr read_model(TableReader& root, const ModelRegistry& registry) {
  const std::string name = root.string("model");
  try {
    return registry.create(name);
  } catch (const InputError& e) {
    throw InputError(root.where("model") + ": " + e.what());
  }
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
