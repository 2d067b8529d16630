// The models a command sees: the built-in ones, then the libraries on the
// ATTAIN_MODEL_PATH search path, then those given with --models (repeatable).
#pragma once

#include <CLI/CLI.hpp>
#include <memory>
#include <string>
#include <vector>

#include "models/registry.hpp"

namespace attain::cli {

void add_models_option(CLI::App* command, std::vector<std::string>& libraries);

// InputError naming the file for a library that cannot be loaded or whose model's
// name is taken.
ModelRegistry command_registry(const std::vector<std::string>& libraries);
// Every model library such a command loads (ATTAIN_MODEL_PATH's, then --models): inputs
// that no output of the run may be.
std::vector<std::string> command_model_libraries(const std::vector<std::string>& libraries);

}  // namespace attain::cli
