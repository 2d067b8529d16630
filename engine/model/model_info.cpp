#include "engine/model/model_info.hpp"

namespace attain {

std::vector<double> ModelInfo::default_parameters() const {
  std::vector<double> v;
  v.reserve(parameters.size());
  for (const auto& p : parameters) v.push_back(p.default_value);
  return v;
}

std::vector<double> ModelInfo::default_lower() const {
  std::vector<double> v;
  for (const auto& c : controls) v.push_back(c.lower);
  return v;
}

std::vector<double> ModelInfo::default_upper() const {
  std::vector<double> v;
  for (const auto& c : controls) v.push_back(c.upper);
  return v;
}

int ModelInfo::state_index(const std::string& n) const {
  for (std::size_t i = 0; i < states.size(); ++i)
    if (states[i].name == n) return static_cast<int>(i);
  return -1;
}

int ModelInfo::parameter_index(const std::string& n) const {
  for (std::size_t i = 0; i < parameters.size(); ++i)
    if (parameters[i].name == n) return static_cast<int>(i);
  return -1;
}

}  // namespace attain
