#include "io/spec/inline_model_spec.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>

#include "engine/errors.hpp"
#include "models/inline/codegen.hpp"
#include "models/inline/expression.hpp"

namespace attain::spec {

namespace {

[[noreturn]] void fail_at(const std::string& file, const toml::value& v, const std::string& what,
                          const std::string& message) {
  throw InputError(file + ":" + std::to_string(v.location().line()) + ": [model] " + what + ": " + message);
}

std::string string_field(const std::string& file, const toml::value& t, const char* key, const std::string& what,
                         const std::string& fallback = "") {
  if (!t.contains(key)) return fallback;
  const toml::value& v = t.at(key);
  if (!v.is_string()) fail_at(file, v, what + "." + key, "expected a string");
  return v.as_string().str;
}

double number_field(const std::string& file, const toml::value& t, const char* key, const std::string& what) {
  if (!t.contains(key)) fail_at(file, t, what, std::string("is missing '") + key + "'");
  const toml::value& v = t.at(key);
  double d = 0.0;
  if (v.is_floating())
    d = v.as_floating();
  else if (v.is_integer())
    d = static_cast<double>(v.as_integer());
  else
    fail_at(file, v, what + "." + key, "expected a number");
  if (!std::isfinite(d)) fail_at(file, v, what + "." + key, "is not a finite number");
  // toml11 reads a literal beyond a double's range (1e999) as ±DBL_MAX, silently.
  if (std::abs(d) == std::numeric_limits<double>::max())
    fail_at(file, v, what + "." + key, "is beyond the range of a double (|x| < 1.8e308)");
  return d;
}

void reject_other_keys(const std::string& file, const toml::value& t, const std::vector<std::string>& known,
                       const std::string& what) {
  for (const auto& [k, v] : t.as_table())
    if (std::find(known.begin(), known.end(), k) == known.end()) {
      std::string list;
      for (const auto& n : known) list += (list.empty() ? "" : ", ") + n;
      fail_at(file, v, what, "unknown key '" + k + "' (known: " + list + ")");
    }
}

// states = ["x1", ...] or [{name = "x1", unit = "m", description = "..."}, ...]
std::vector<NamedQuantity> read_states(TableReader& t) {
  const toml::value& v = t.value("states");
  if (!v.is_array() || v.as_array().empty()) fail_at(t.file(), v, "states", "expected a non-empty array of names");
  std::vector<NamedQuantity> out;
  for (const auto& e : v.as_array()) {
    if (e.is_string()) {
      out.push_back({e.as_string().str, "1", ""});
    } else if (e.is_table()) {
      reject_other_keys(t.file(), e, {"name", "unit", "description"}, "states");
      out.push_back({string_field(t.file(), e, "name", "states"), string_field(t.file(), e, "unit", "states", "1"),
                     string_field(t.file(), e, "description", "states")});
      if (out.back().name.empty()) fail_at(t.file(), e, "states", "a state needs a name");
    } else {
      fail_at(t.file(), e, "states", "expected a name or {name = ..., unit = ...}");
    }
  }
  return out;
}

// controls = [{name = "u", lower = -1, upper = 1, unit = "N"}, ...]
std::vector<Control> read_controls(TableReader& t) {
  if (!t.has("controls")) return {};
  const toml::value& v = t.value("controls");
  if (!v.is_array()) fail_at(t.file(), v, "controls", "expected an array of {name, lower, upper}");
  std::vector<Control> out;
  for (const auto& e : v.as_array()) {
    if (!e.is_table()) fail_at(t.file(), e, "controls", "expected {name = ..., lower = ..., upper = ...}");
    reject_other_keys(t.file(), e, {"name", "lower", "upper", "unit", "description"}, "controls");
    Control c;
    c.name = string_field(t.file(), e, "name", "controls");
    c.unit = string_field(t.file(), e, "unit", "controls", "1");
    c.description = string_field(t.file(), e, "description", "controls");
    c.lower = number_field(t.file(), e, "lower", "controls");
    c.upper = number_field(t.file(), e, "upper", "controls");
    if (c.lower > c.upper) fail_at(t.file(), e, "controls", "control '" + c.name + "' has lower above upper");
    out.push_back(c);
  }
  return out;
}

// parameters = {a = 1.4, b = 0.14}, in the order written.
std::vector<Parameter> read_parameters(TableReader& t) {
  if (!t.has("parameters")) return {};
  const toml::value& v = t.value("parameters");
  if (!v.is_table()) fail_at(t.file(), v, "parameters", "expected a table of name = default value");
  std::vector<std::pair<std::pair<std::uint_least32_t, std::uint_least32_t>, std::string>> order;
  for (const auto& [k, e] : v.as_table()) order.push_back({{e.location().line(), e.location().column()}, k});
  std::sort(order.begin(), order.end());
  std::vector<Parameter> out;
  for (const auto& [where, k] : order) {
    Parameter p;
    p.name = k;
    p.unit = "1";
    const toml::value& e = v.at(k);
    if (e.is_floating())
      p.default_value = e.as_floating();
    else if (e.is_integer())
      p.default_value = static_cast<double>(e.as_integer());
    else
      fail_at(t.file(), e, "parameters." + k, "expected a number");
    if (!std::isfinite(p.default_value)) fail_at(t.file(), e, "parameters." + k, "is not a finite number");
    if (std::abs(p.default_value) == std::numeric_limits<double>::max())
      fail_at(t.file(), e, "parameters." + k, "is beyond the range of a double (|x| < 1.8e308)");
    out.push_back(p);
  }
  return out;
}

}  // namespace

ModelPtr read_inline_model(TableReader& t, const ModelRegistry& registry) {
  inline_model::InlineModel m;
  m.spec_path = t.file();
  m.name = t.string("name");
  // The name is a registry key and part of the cache's file names: an identifier.
  const bool identifier = !m.name.empty() && m.name.size() <= 64 &&
                          std::isalpha(static_cast<unsigned char>(m.name[0])) &&
                          std::all_of(m.name.begin(), m.name.end(),
                                      [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; });
  if (!identifier)
    throw InputError(t.where("name") + ": '" + m.name +
                     "' is not a model name: a letter, then letters, digits or '_' (at most 64)");
  if (registry.contains(m.name))
    throw InputError(t.where("name") + ": '" + m.name + "' is the name of a " +
                     (registry.origin(m.name) == "built-in" ? std::string("built-in model") : "loaded model") +
                     ": give the inline model a name of its own");
  m.time_unit = t.string_or("time_unit", "s");
  // Chooses the identification's integrator when the spec names none.
  if (t.has("stiff")) m.stiffness = t.boolean("stiff") ? Stiffness::kStiff : Stiffness::kNonStiff;
  m.states = read_states(t);
  m.controls = read_controls(t);
  m.parameters = read_parameters(t);
  const toml::value& rhs = t.value("rhs");
  if (!rhs.is_array()) fail_at(t.file(), rhs, "rhs", "expected an array of expressions, one per state");
  for (const auto& e : rhs.as_array()) {
    if (!e.is_string()) fail_at(t.file(), e, "rhs", "expected an expression in quotes");
    // The column of the text after the opening quote.
    m.rhs.push_back(
        {e.as_string().str, static_cast<int>(e.location().line()), static_cast<int>(e.location().column())});
  }
  if (m.rhs.size() != m.states.size())
    fail_at(t.file(), rhs, "rhs",
            "has " + std::to_string(m.rhs.size()) + " expressions for " + std::to_string(m.states.size()) + " states");
  t.reject_unknown_keys({"name", "states", "controls", "parameters", "time_unit", "stiff", "rhs"});

  std::string source;
  try {
    source = inline_model::generate_model_source(m);
  } catch (const inline_model::InlineModelError&) {
    throw;  // located already: file, line and column of the offending token
  } catch (const inline_model::DeclarationError& e) {
    // At the list that declares the name.
    std::string key = "states";
    for (const auto& c : m.controls)
      if (c.name == e.name()) key = "controls";
    for (const auto& p : m.parameters)
      if (p.name == e.name()) key = "parameters";
    throw InputError(t.where(key) + ": " + e.what());
  }
  // Built by the registry's loader (the CLI's: through the model cache), not here.
  try {
    return registry.build_inline(source, m.name);
  } catch (const ModelDoesNotCompile& e) {
    throw InputError(t.where("rhs") + ": the model's equations do not compile: " + e.what());
  }
}

}  // namespace attain::spec
