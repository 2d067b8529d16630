// `attain models`: what is registered, with names, units, defaults and bounds.
#include <algorithm>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>

#include "engine/validate.hpp"
#include "io/cli/commands.hpp"
#include "io/cli/model_libraries.hpp"
#include "models/registry.hpp"

namespace attain::cli {

namespace {

// What an identification integrates this model with when its spec names no integrator.
std::string default_integrator(const ModelInfo& i) {
  switch (i.stiffness) {
    case Stiffness::kNonStiff:
      return "dopri5 (non-stiff)";
    case Stiffness::kStiff:
      return "cvodes_bdf (stiff)";
    case Stiffness::kUnknown:
      break;
  }
  return "cvodes_bdf (stiffness not declared)";
}

// A unit in brackets, padded to its column and at least one space from what follows.
std::string unit_column(const std::string& unit) {
  std::string s = "[" + unit + "]";
  s.resize(std::max<std::size_t>(s.size() + 1, 18), ' ');
  return s;
}

nlohmann::json model_json(const ModelInfo& i) {
  nlohmann::json j;
  j["name"] = i.name;
  j["summary"] = i.summary;
  j["reference"] = i.reference;
  j["time_unit"] = i.time_unit;
  j["identification_integrator"] = default_integrator(i).substr(0, default_integrator(i).find(' '));
  for (const auto& s : i.states)
    j["states"].push_back({{"name", s.name}, {"unit", s.unit}, {"description", s.description}});
  for (const auto& c : i.controls)
    j["controls"].push_back(
        {{"name", c.name}, {"unit", c.unit}, {"description", c.description}, {"lower", c.lower}, {"upper", c.upper}});
  j["parameters"] = nlohmann::json::array();
  for (const auto& p : i.parameters)
    j["parameters"].push_back(
        {{"name", p.name}, {"unit", p.unit}, {"description", p.description}, {"default", p.default_value}});
  j["example"] = {
      {"x0", i.example.x0}, {"target", i.example.target}, {"tau", i.example.tau}, {"source", i.example.source}};
  return j;
}

void print_model(const ModelInfo& i, std::ostream& os) {
  os << i.name << " — " << i.summary << "  [" << i.reference << "]\n";
  os << "  time unit: " << i.time_unit << '\n';
  os << "  identification integrator: " << default_integrator(i) << '\n';
  os << "  states (" << i.num_states() << "):\n";
  for (const auto& s : i.states)
    os << "    " << std::left << std::setw(12) << s.name << unit_column(s.unit) << s.description << '\n';
  os << "  controls (" << i.num_controls() << "):\n";
  for (const auto& c : i.controls)
    os << "    " << std::left << std::setw(12) << c.name << unit_column(c.unit) << format_number(c.lower) << " ≤ "
       << c.name << " ≤ " << format_number(c.upper) << "  " << c.description << '\n';
  os << "  parameters (" << i.num_parameters() << "):\n";
  for (const auto& p : i.parameters)
    os << "    " << std::left << std::setw(12) << p.name << unit_column(p.unit) << std::setw(10)
       << format_number(p.default_value) << p.description << '\n';
  os << "  example: " << i.example.source << '\n';
}

}  // namespace

void add_models_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("models",
                                 "List the registered models: states, controls "
                                 "(with bounds), parameters (with defaults).");
  auto name = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  cmd->add_option("name", *name, "Show only this model");
  cmd->add_flag("--json", *json, "Print one JSON array instead of text");
  auto libraries = std::make_shared<std::vector<std::string>>();
  add_models_option(cmd, *libraries);
  cmd->footer(
      "Example:\n  attain models\n  attain models two_link_arm --json\n  attain models --models libpendulum.so");
  cmd->callback([name, json, libraries] {
    const ModelRegistry reg = command_registry(*libraries);
    std::vector<std::string> names = name->empty() ? reg.names() : std::vector{*name};
    nlohmann::json all = nlohmann::json::array();
    for (const auto& n : names) {
      const ModelPtr m = reg.create(n);  // throws InputError for an unknown name
      if (*json) {
        all.push_back(model_json(m->info()));
        all.back()["origin"] = reg.origin(n);
      } else {
        print_model(m->info(), std::cout);
        if (reg.origin(n) != "built-in") std::cout << "  loaded from " << reg.origin(n) << '\n';
      }
    }
    if (*json) std::cout << all.dump(2) << '\n';
  });
}

}  // namespace attain::cli
