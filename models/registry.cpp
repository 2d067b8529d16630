#include "models/registry.hpp"

#include <stdexcept>

#include "engine/errors.hpp"
#include "engine/compiled_model.hpp"
#include "models/budworm.hpp"
#include "models/cylindrical_robot.hpp"
#include "models/double_integrator.hpp"
#include "models/harmonic_oscillator.hpp"
#include "models/two_link_arm.hpp"

namespace attain {

void ModelRegistry::add(const std::string& name, Factory factory, std::string origin) {
  if (!factories_.emplace(name, Entry{std::move(factory), std::move(origin)}).second)
    throw InternalError("model '" + name + "' is registered twice");
}

ModelPtr ModelRegistry::create(const std::string& name) const {
  const auto it = factories_.find(name);
  if (it == factories_.end()) {
    std::string known;
    for (const auto& [n, f] : factories_) known += (known.empty() ? "" : ", ") + n;
    throw InputError("unknown model '" + name + "' (known models: " + known + ")");
  }
  return it->second.factory();
}

std::string ModelRegistry::origin(const std::string& name) const {
  const auto it = factories_.find(name);
  return it == factories_.end() ? "" : it->second.origin;
}

bool ModelRegistry::contains(const std::string& name) const { return factories_.count(name) != 0; }

std::vector<std::string> ModelRegistry::names() const {
  std::vector<std::string> v;
  for (const auto& [n, f] : factories_) v.push_back(n);
  return v;
}

ModelPtr ModelRegistry::load_library(const std::string& library_path) const {
  if (!loader_.library) throw InputError("model library '" + library_path + "': this program loads no model libraries");
  return loader_.library(library_path);
}

ModelPtr ModelRegistry::build_inline(const std::string& source, const std::string& model_name) const {
  if (!loader_.inline_source)
    throw InputError("inline model '" + model_name + "': this program builds no inline models");
  return loader_.inline_source(source, model_name);
}

namespace {
template <class M>
void add_builtin(ModelRegistry& r) {
  // One shared instance per model: models are immutable, so threads may share it.
  // make_autodiff_model<M> pairs the AD dynamics with the RK4 integrator compiled
  // for M (the fast path; see engine/compiled_model.hpp).
  static const ModelPtr instance = make_autodiff_model<M>();
  r.add(instance->name(), [] { return instance; });
}
}  // namespace

const ModelRegistry& ModelRegistry::builtin() {
  static const ModelRegistry registry = [] {
    ModelRegistry r;
    add_builtin<models::CylindricalRobot>(r);
    add_builtin<models::TwoLinkArm>(r);
    add_builtin<models::Budworm>(r);
    add_builtin<models::DoubleIntegrator>(r);
    add_builtin<models::HarmonicOscillator>(r);
    return r;
  }();
  return registry;
}

}  // namespace attain
