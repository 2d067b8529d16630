#include "io/cli/model_libraries.hpp"

#include <cstdlib>

#include "io/models/model_builder.hpp"
#include "models/plugin_loader.hpp"

namespace attain::cli {

void add_models_option(CLI::App* command, std::vector<std::string>& libraries) {
  // One file per --models (repeatable), so that a positional argument may follow it.
  command
      ->add_option_function<std::string>(
          "--models", [&libraries](const std::string& path) { libraries.push_back(path); },
          "Model library to load (built with 'attain build-model'); repeatable. "
          "ATTAIN_MODEL_PATH (libraries or folders, ':'-separated) adds more")
      ->trigger_on_parse()
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
}

std::vector<std::string> command_model_libraries(const std::vector<std::string>& libraries) {
  std::vector<std::string> all;
  if (const char* path = std::getenv("ATTAIN_MODEL_PATH"); path != nullptr) all = model_libraries_on_path(path);
  all.insert(all.end(), libraries.begin(), libraries.end());
  return all;
}

ModelRegistry command_registry(const std::vector<std::string>& libraries) {
  ModelRegistry registry = ModelRegistry::builtin();
  add_model_libraries(registry, command_model_libraries(libraries), model_build::this_build());
  registry.set_loader(model_build::loader());  // the libraries and inline models specs name
  return registry;
}

}  // namespace attain::cli
