// Loading model libraries (see models/plugin.hpp) into a registry, with every
// check made before the library's model is made: that the file is a shared
// library, that it loads (every symbol resolved at once), that it exports the
// attain plugin symbols, and that it was built for this plugin interface, this
// attain (version and headers) and this compiler. (Loading runs the library's
// static initialisers, which a model library has none of worth speaking of.) Each failure is an InputError
// naming the file; nothing is registered. A loaded library stays loaded for the
// life of the process (its models' code lives in it).
#pragma once

#include <string>
#include <vector>

#include "models/registry.hpp"

namespace attain {

// What a library must have been built with to be loaded by this attain.
struct PluginBuild {
  std::string engine_build;  // this attain's version and commit
  std::string compiler;      // __VERSION__ of the compiler that built this attain
};

// Loads the library at `path` and returns its model. `expected` is this attain's build.
ModelPtr load_model_library(const std::string& path, const PluginBuild& expected);

// Loads each library and adds its model to `registry`: InputError naming the file
// when its model's name is already taken (by a built-in model or another library).
void add_model_libraries(ModelRegistry& registry, const std::vector<std::string>& paths, const PluginBuild& expected);

// The libraries a search path names: its entries separated by ':', each a library
// file or a folder whose *.so files are all taken (in name order).
std::vector<std::string> model_libraries_on_path(const std::string& search_path);

}  // namespace attain
