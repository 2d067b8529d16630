// What the identification tests share: a shipped spec read with its data, and J (with
// ∇J = Sᵀr) at θ from the problem itself.
#pragma once

#include <string>
#include <vector>

#include "engine/problems/identification_problem.hpp"
#include "io/data/observations.hpp"
#include "io/spec/identify_spec.hpp"
#include "models/registry.hpp"

namespace attain {

// specs/NAME read as `attain identify` reads it (needs ATTAIN_SOURCE_DIR).
inline spec::IdentifySpec load(const std::string& name) {
  return data::read_identify_study(std::string(ATTAIN_SOURCE_DIR) + "/specs/" + name, ModelRegistry::builtin());
}

// J, and ∇J = Sᵀr, at θ, from the problem itself.
inline double cost_at(const IdentificationProblem& p, const std::vector<double>& theta,
                      std::vector<double>* grad = nullptr) {
  auto integrator = p.make_workspace();
  const int R = p.num_residuals(), q = p.num_parameters();
  std::vector<double> r(R), S(static_cast<std::size_t>(R) * q);
  const double J = p.residuals(theta.data(), r.data(), grad ? S.data() : nullptr, *integrator);
  if (grad != nullptr) {
    grad->assign(q, 0.0);
    for (int i = 0; i < R; ++i)
      for (int j = 0; j < q; ++j) (*grad)[j] += S[static_cast<std::size_t>(i) * q + j] * r[i];
  }
  return J;
}

}  // namespace attain
