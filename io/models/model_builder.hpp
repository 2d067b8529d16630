// Turning C++ model sources into loadable libraries: `attain build-model`, and the
// cache behind inline models. The compiler and flags are the ones attain itself
// was built with (their ABI must match: the model crosses the library boundary as
// a ModelPtr), the headers this attain's own.
#pragma once

#include <string>

#include "models/plugin_loader.hpp"
#include "models/registry.hpp"

namespace attain::model_build {

// This attain's version (with a hash of its engine and model headers) and compiler:
// what a library must have been built with.
PluginBuild this_build();

// The compiler refused the source (as opposed to: it could not be run).
class CompileError : public InputError {
 public:
  using InputError::InputError;
};

// Compiles `source` into the shared library `output` (through a temporary name, so
// `output` is never half-written). CompileError when the compiler fails: its first
// errors, and where the whole log is (`log`, default OUTPUT.log); InputError when
// it cannot be run.
void build_library(const std::string& source, const std::string& output, std::string log = "");

// The library built from `source_text` (the generated source of an inline model),
// from the cache when this text was built before by this attain: the cache key is a
// hash of the text, the attain build and the compiler command. `compiled` tells
// whether it had to be built now. The cache is $ATTAIN_CACHE_DIR, else
// $XDG_CACHE_HOME/attain, else ~/.cache/attain.
std::string cached_library(const std::string& source_text, const std::string& model_name, bool* compiled = nullptr);

// Where the cache is.
std::string cache_folder();

// A registry's loader (ModelRegistry::set_loader): a library loaded if this build made
// it, an inline model's source built through the cache (a line on stderr when it had to
// be compiled) and loaded; ModelDoesNotCompile when the compiler refuses the source.
ModelLoader loader();

}  // namespace attain::model_build
